//! Symbolic recursive Newton–Euler on compact expressions: the customised Newton–Euler of
//! Khalil and Kleinfinger (`MATH.md`, "Methods"). Run on expressions with numbers folded and
//! every shared subexpression interned once, it gives inverse dynamics in far fewer operations
//! than the expanded closed forms; it is what the code generator emits for `tau`, `C·qd` and
//! `g`. It is checked, like everything else, against the numeric [`crate::rnea`].
//!
//! Every vector of joint `j` is in joint frame `J_j` (see [`crate::kinematics`]); `X_j = (R, t)`
//! maps `J_{j−1}` to `J_j` (`x_{j−1} = R x_j + t`). Per link, the inertial data are the mass `m`,
//! the first moment `h = m c` and the inertia `K` about `J_j`'s origin, so that
//!
//! ```text
//! F = m a + ω̇ × h + ω × (ω × h)              (force on the link)
//! N = K ω̇ + ω × (K ω) + h × a                  (moment about the origin)
//! ```
//!
//! with `a` the acceleration of the origin, gravity entering as the base acceleration `−g⃗`.

use crate::expr::{ExprId, Pool};
use crate::kinematics::{
    Algebra, Lowered, M3, V3, compose, cross, dot, mat_mul, mat_t_vec, mat_vec, transpose, vadd,
    vscale,
};
use crate::robot::JointKind;
use crate::spatial::vadd_kept;

const C: Algebra = Algebra::Compact;

/// The constant data of the recursion: joint transforms and inertial data in joint frames.
#[derive(Clone, Debug)]
pub struct Chain {
    /// `X_j = (R_j, t_j)`, joint frame `j−1` (the base for `j = 0`) to joint frame `j`.
    pub transforms: Vec<(M3, V3)>,
    /// The joint axes in their joint frames.
    pub axes: Vec<V3>,
    /// `(R, t)` from joint frame `j` to link frame `j` (constant: the lowered joint's `post`).
    pub links: Vec<(M3, V3)>,
    /// Revolute or prismatic.
    pub kinds: Vec<JointKind>,
    /// Link masses.
    pub mass: Vec<ExprId>,
    /// First moments `m c` about the joint frame origins.
    pub moment: Vec<V3>,
    /// Inertias about the joint frame origins, in joint frame axes.
    pub inertia: Vec<M3>,
    /// Gravity in the base frame.
    pub gravity: V3,
    /// Per joint its armature (rotor inertia), where the description gives one: part of `D`'s
    /// diagonal, so of every function here that involves `D` (inverse dynamics, the mass
    /// matrix, forward dynamics, the kinetic energy).
    pub armature: Vec<Option<ExprId>>,
}

/// The inertia about the origin of a body of mass `m` whose centre of mass is at `c` and whose
/// inertia about it is `i_c` (the parallel-axis theorem, `I_c + m (|c|² 1 − c cᵀ)`), expanded.
pub(crate) fn about_origin(pool: &mut Pool, m: ExprId, c: &V3, i_c: &M3) -> M3 {
    let e = Algebra::Expanded;
    let cc = dot(pool, e, c, c);
    std::array::from_fn(|r| {
        std::array::from_fn(|s| {
            let ccrs = pool.mul_expanded(c[r], c[s]);
            let mut pt = pool.neg(ccrs);
            if r == s {
                pt = pool.add(pt, cc);
            }
            let mpt = pool.mul_expanded(m, pt);
            pool.add(i_c[r][s], mpt)
        })
    })
}

impl Chain {
    /// The chain of a lowered robot, as compact expressions.
    pub fn new(pool: &mut Pool, low: &Lowered) -> Chain {
        let n = low.dof;
        let mut transforms = Vec::with_capacity(n);
        let (mut mass, mut moment, mut inertia) = (Vec::new(), Vec::new(), Vec::new());
        let mut links = Vec::with_capacity(n);
        for j in 0..n {
            transforms.push(low.joint_transform(pool, C, j));
            // The link's inertial data, moved from the link frame into the joint frame. These
            // are constants (or parameter expressions): expand them so they fold to numbers.
            let e = Algebra::Expanded;
            let (rp, tp) = compose(pool, e, &low.joints[j].post);
            let c = mat_vec(pool, e, &rp, &low.com[j]);
            let c = vadd(pool, &c, &tp);
            let ri = mat_mul(pool, e, &rp, &low.inertia[j]);
            let i_c = mat_mul(pool, e, &ri, &transpose(&rp));
            let m = low.mass[j];
            let k = about_origin(pool, m, &c, &i_c).map(|r| r.map(|x| pool.simplify_trig(x)));
            links.push((rp, tp));
            mass.push(m);
            moment.push(vscale(pool, e, m, &c).map(|x| pool.simplify_trig(x)));
            inertia.push(k);
        }
        Chain {
            transforms,
            axes: low.joints.iter().map(|j| j.axis).collect(),
            links,
            kinds: low.joints.iter().map(|j| j.kind).collect(),
            mass,
            moment,
            inertia,
            gravity: low.gravity,
            armature: low.joint_terms.iter().map(|t| t[0]).collect(),
        }
    }

    /// Inverse dynamics `ID(q, qd, qdd, g⃗)` as expressions. Pass [`Pool::zero`] entries for
    /// velocities, accelerations or gravity that are zero, so their terms fold away.
    pub fn inverse_dynamics(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        qdd: &[ExprId],
        gravity: &V3,
    ) -> Vec<ExprId> {
        self.recursion(pool, qd, qdd, gravity, false)
    }

    /// [`Chain::inverse_dynamics`] with the recursion's running sums (angular velocity,
    /// accelerations, forces and moments) kept as one term of the next rather than flattened.
    /// The pool flattens sums, so where a row of a joint rotation is a unit vector (every
    /// planar chain) a running sum grows by a term per joint and the plain form costs `O(n²)`
    /// operations; this one stays `O(n)` (planar 100: 43.5 k → 4.1 k). On short spatial chains
    /// either may be the cheaper by a few percent: build both, keep the cheaper.
    pub fn inverse_dynamics_kept_sums(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        qdd: &[ExprId],
        gravity: &V3,
    ) -> Vec<ExprId> {
        self.recursion(pool, qd, qdd, gravity, true)
    }

    fn recursion(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        qdd: &[ExprId],
        gravity: &V3,
        keep: bool,
    ) -> Vec<ExprId> {
        self.passes(pool, qd, qdd, gravity, keep).tau
    }

    /// The recursion out and back, every intermediate kept (for the tangents of
    /// [`Chain::inverse_dynamics_dq`]).
    fn passes(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        qdd: &[ExprId],
        gravity: &V3,
        keep: bool,
    ) -> Passes {
        // `old + a (+ b)`: with `keep`, `old` kept as one term; otherwise in the plain form's
        // order of operations (its pool, and so its generated code, unchanged).
        let join = |pool: &mut Pool, old: &V3, a: &V3, b: Option<&V3>| {
            if keep {
                let fresh = match b {
                    Some(b) => vadd(pool, a, b),
                    None => *a,
                };
                vadd_kept(pool, &fresh, old)
            } else {
                let x = vadd(pool, old, a);
                match b {
                    Some(b) => vadd(pool, &x, b),
                    None => x,
                }
            }
        };
        let n = self.axes.len();
        let z = pool.zero();
        let zero3 = [z, z, z];
        let mut omega = zero3;
        let mut alpha = zero3;
        let mut accel = gravity.map(|g| pool.neg(g));
        let mut p = Passes::default();
        let mut wrenches = Vec::with_capacity(n);
        for j in 0..n {
            let (r, t) = &self.transforms[j];
            let a = self.axes[j];
            p.prev.push((omega, alpha));
            // Acceleration of J_j's origin, from the previous frame's motion.
            let wt = cross(pool, C, &omega, t);
            let wwt = cross(pool, C, &omega, &wt);
            let at = cross(pool, C, &alpha, t);
            let acc = join(pool, &accel, &at, Some(&wwt));
            accel = mat_t_vec(pool, C, r, &acc);
            let w = mat_t_vec(pool, C, r, &omega);
            let wd = mat_t_vec(pool, C, r, &alpha);
            p.rotated.push((w, wd, accel));
            match self.kinds[j] {
                JointKind::Revolute => {
                    let aqd = vscale(pool, C, qd[j], &a);
                    let aqdd = vscale(pool, C, qdd[j], &a);
                    omega = join(pool, &w, &aqd, None);
                    let wa = cross(pool, C, &w, &aqd);
                    alpha = join(pool, &wd, &aqdd, Some(&wa));
                }
                JointKind::Prismatic => {
                    omega = w;
                    alpha = wd;
                    let aqd = vscale(pool, C, qd[j], &a);
                    let aqdd = vscale(pool, C, qdd[j], &a);
                    let coriolis = cross(pool, C, &omega, &aqd);
                    let coriolis = vadd(pool, &coriolis, &coriolis);
                    accel = join(pool, &accel, &coriolis, Some(&aqdd));
                }
            }
            p.motion.push((omega, alpha, accel));
            // Each body's wrench as it comes (the order of the pool's nodes, so of the code).
            p.f.push(zero3);
            p.m.push(zero3);
            wrenches.push(self.body_wrench(pool, &omega, &alpha, &accel, j));
        }
        p.tau = vec![z; n];
        for j in (0..n).rev() {
            let (mut f, mut m) = wrenches[j];
            if j + 1 < n {
                let (r, t) = &self.transforms[j + 1];
                let rf = mat_vec(pool, C, r, &p.f[j + 1]);
                let rn = mat_vec(pool, C, r, &p.m[j + 1]);
                let trf = cross(pool, C, t, &rf);
                f = join(pool, &rf, &f, None);
                m = join(pool, &rn, &m, None);
                m = vadd(pool, &m, &trf);
            }
            p.tau[j] = match self.kinds[j] {
                JointKind::Revolute => dot(pool, C, &m, &self.axes[j]),
                JointKind::Prismatic => dot(pool, C, &f, &self.axes[j]),
            };
            if let Some(ia) = self.armature[j] {
                let rotor = pool.mul(ia, qdd[j]);
                p.tau[j] = pool.add(p.tau[j], rotor);
            }
            p.f[j] = f;
            p.m[j] = m;
        }
        p
    }
}

/// The Newton–Euler recursion's intermediates, per link: the previous link's `(ω, ω̇)`, those
/// and the origin's acceleration rotated into this joint frame `(Rᵀω, Rᵀω̇, Rᵀa)`, the link's
/// own `(ω, ω̇, a)`, the force and moment it receives from the link before, and the torques.
#[derive(Default)]
struct Passes {
    prev: Vec<(V3, V3)>,
    rotated: Vec<(V3, V3, V3)>,
    motion: Vec<(V3, V3, V3)>,
    f: Vec<V3>,
    m: Vec<V3>,
    tau: Vec<ExprId>,
}

/// `a + b + c`.
fn vadd3(pool: &mut Pool, a: &V3, b: &V3, c: &V3) -> V3 {
    let x = vadd(pool, a, b);
    vadd(pool, &x, c)
}

impl Chain {
    /// `∂tau/∂q`, row-major `n × n` (row `i` the torque, column `j` the joint), by forward-mode
    /// tangents of the recursion: joint `j`'s coordinate enters only its own transform, where
    /// `R_j = R_j⁰ Rot(u, q_j)` gives `d(R_jᵀ v)/dq_j = −u × R_jᵀ v` and `d(R_j v)/dq_j =
    /// R_j (u × v)` (revolute), and `dt_j/dq_j = R_j u` (prismatic). The tangents of the links
    /// before `j` are zero and fold away, so column `j` costs the links from `j` on going out
    /// and every link coming back.
    pub fn inverse_dynamics_dq(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        qdd: &[ExprId],
        gravity: &V3,
    ) -> Vec<ExprId> {
        let n = self.axes.len();
        let z = pool.zero();
        let zero3 = [z, z, z];
        let p = self.passes(pool, qd, qdd, gravity, false);
        let mut out = vec![z; n * n];
        for col in 0..n {
            // Forward tangents.
            let (mut d_om, mut d_al, mut d_ac) = (zero3, zero3, zero3);
            let (mut t_om, mut t_al, mut t_ac) = (vec![zero3; n], vec![zero3; n], vec![zero3; n]);
            for j in col..n {
                let (r, t) = &self.transforms[j];
                let a = self.axes[j];
                let here = j == col;
                let revolute = self.kinds[j] == JointKind::Revolute;
                let (po, pa) = p.prev[j];
                let dwt = cross(pool, C, &d_om, t);
                let w_t = cross(pool, C, &po, t);
                let x1 = cross(pool, C, &d_om, &w_t);
                let x2 = cross(pool, C, &po, &dwt);
                let dat = cross(pool, C, &d_al, t);
                let mut dacc = vadd3(pool, &d_ac, &dat, &x1);
                dacc = vadd(pool, &dacc, &x2);
                if here && !revolute {
                    // dt/dq = R u.
                    let dt = mat_vec(pool, C, r, &a);
                    let adt = cross(pool, C, &pa, &dt);
                    let wdt = cross(pool, C, &po, &dt);
                    let wwdt = cross(pool, C, &po, &wdt);
                    dacc = vadd3(pool, &dacc, &adt, &wwdt);
                }
                let mut dar = mat_t_vec(pool, C, r, &dacc);
                let mut dw = mat_t_vec(pool, C, r, &d_om);
                let mut dwd = mat_t_vec(pool, C, r, &d_al);
                if here && revolute {
                    // d(Rᵀ v)/dq = −u × Rᵀ v.
                    let (w, wd, ar) = p.rotated[j];
                    let x = cross(pool, C, &ar, &a);
                    dar = vadd(pool, &dar, &x);
                    let x = cross(pool, C, &w, &a);
                    dw = vadd(pool, &dw, &x);
                    let x = cross(pool, C, &wd, &a);
                    dwd = vadd(pool, &dwd, &x);
                }
                if revolute {
                    let aqd = vscale(pool, C, qd[j], &a);
                    d_om = dw;
                    let x = cross(pool, C, &dw, &aqd);
                    d_al = vadd(pool, &dwd, &x);
                    d_ac = dar;
                } else {
                    d_om = dw;
                    d_al = dwd;
                    let aqd = vscale(pool, C, qd[j], &a);
                    let co = cross(pool, C, &d_om, &aqd);
                    let co = vadd(pool, &co, &co);
                    d_ac = vadd(pool, &dar, &co);
                }
                t_om[j] = d_om;
                t_al[j] = d_al;
                t_ac[j] = d_ac;
            }
            // Backward tangents.
            let (mut df_next, mut dn_next) = (zero3, zero3);
            for j in (0..n).rev() {
                let (df, dn) = if j >= col {
                    self.body_wrench_tangent(
                        pool,
                        j,
                        (&p.motion[j].0, &t_om[j]),
                        &t_al[j],
                        &t_ac[j],
                    )
                } else {
                    (zero3, zero3)
                };
                let (mut fs, mut ns) = (df, dn);
                if j + 1 < n {
                    let (r, t) = &self.transforms[j + 1];
                    let mut rdf = mat_vec(pool, C, r, &df_next);
                    let mut rdn = mat_vec(pool, C, r, &dn_next);
                    let mut dt = zero3;
                    if j + 1 == col {
                        let a = self.axes[j + 1];
                        if self.kinds[j + 1] == JointKind::Revolute {
                            // d(R v)/dq = R (u × v).
                            let x = cross(pool, C, &a, &p.f[j + 1]);
                            let x = mat_vec(pool, C, r, &x);
                            rdf = vadd(pool, &rdf, &x);
                            let x = cross(pool, C, &a, &p.m[j + 1]);
                            let x = mat_vec(pool, C, r, &x);
                            rdn = vadd(pool, &rdn, &x);
                        } else {
                            dt = mat_vec(pool, C, r, &a);
                        }
                    }
                    let rf = mat_vec(pool, C, r, &p.f[j + 1]);
                    let x = cross(pool, C, t, &rdf);
                    let y = cross(pool, C, &dt, &rf);
                    fs = vadd(pool, &fs, &rdf);
                    ns = vadd3(pool, &ns, &rdn, &x);
                    ns = vadd(pool, &ns, &y);
                }
                out[j * n + col] = match self.kinds[j] {
                    JointKind::Revolute => dot(pool, C, &ns, &self.axes[j]),
                    JointKind::Prismatic => dot(pool, C, &fs, &self.axes[j]),
                };
                df_next = fs;
                dn_next = ns;
            }
        }
        out
    }

    /// `(F, N)` of link `j` moving with `ω`, `ω̇`, `a` (see the module's formulas).
    fn body_wrench(&self, pool: &mut Pool, w: &V3, wd: &V3, a: &V3, j: usize) -> (V3, V3) {
        let h = &self.moment[j];
        let k = &self.inertia[j];
        let ma = vscale(pool, C, self.mass[j], a);
        let ah = cross(pool, C, wd, h);
        let wh = cross(pool, C, w, h);
        let wwh = cross(pool, C, w, &wh);
        let f = vadd3(pool, &ma, &ah, &wwh);
        let ka = mat_vec(pool, C, k, wd);
        let kw = mat_vec(pool, C, k, w);
        let wkw = cross(pool, C, w, &kw);
        let ha = cross(pool, C, h, a);
        (f, vadd3(pool, &ka, &wkw, &ha))
    }

    /// The tangent of [`Chain::body_wrench`] for tangents `dω`, `dω̇`, `da` at `ω`.
    fn body_wrench_tangent(
        &self,
        pool: &mut Pool,
        j: usize,
        (w, dw): (&V3, &V3),
        dwd: &V3,
        da: &V3,
    ) -> (V3, V3) {
        let h = &self.moment[j];
        let k = &self.inertia[j];
        let mda = vscale(pool, C, self.mass[j], da);
        let dah = cross(pool, C, dwd, h);
        let wh = cross(pool, C, w, h);
        let dwh = cross(pool, C, dw, h);
        let x1 = cross(pool, C, dw, &wh);
        let x2 = cross(pool, C, w, &dwh);
        let f = vadd3(pool, &mda, &dah, &x1);
        let f = vadd(pool, &f, &x2);
        let kda = mat_vec(pool, C, k, dwd);
        let kw = mat_vec(pool, C, k, w);
        let kdw = mat_vec(pool, C, k, dw);
        let y1 = cross(pool, C, dw, &kw);
        let y2 = cross(pool, C, w, &kdw);
        let hda = cross(pool, C, h, da);
        let nn = vadd3(pool, &kda, &y1, &y2);
        (f, vadd(pool, &nn, &hda))
    }
}
