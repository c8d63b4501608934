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
        let mut forces = Vec::with_capacity(n);
        let mut moments = Vec::with_capacity(n);
        for j in 0..n {
            let (r, t) = &self.transforms[j];
            let a = self.axes[j];
            // Acceleration of J_j's origin, from the previous frame's motion.
            let wt = cross(pool, C, &omega, t);
            let wwt = cross(pool, C, &omega, &wt);
            let at = cross(pool, C, &alpha, t);
            let acc = join(pool, &accel, &at, Some(&wwt));
            accel = mat_t_vec(pool, C, r, &acc);
            let w = mat_t_vec(pool, C, r, &omega);
            let wd = mat_t_vec(pool, C, r, &alpha);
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
            let h = &self.moment[j];
            let k = &self.inertia[j];
            // F = m a + ω̇ × h + ω × (ω × h)
            let ma = vscale(pool, C, self.mass[j], &accel);
            let ah = cross(pool, C, &alpha, h);
            let wh = cross(pool, C, &omega, h);
            let wwh = cross(pool, C, &omega, &wh);
            let f = vadd(pool, &ma, &ah);
            forces.push(vadd(pool, &f, &wwh));
            // N = K ω̇ + ω × (K ω) + h × a
            let ka = mat_vec(pool, C, k, &alpha);
            let kw = mat_vec(pool, C, k, &omega);
            let wkw = cross(pool, C, &omega, &kw);
            let ha = cross(pool, C, h, &accel);
            let m = vadd(pool, &ka, &wkw);
            moments.push(vadd(pool, &m, &ha));
        }
        let mut tau = vec![z; n];
        let (mut f_next, mut n_next) = (zero3, zero3);
        for j in (0..n).rev() {
            let mut f = forces[j];
            let mut m = moments[j];
            if j + 1 < n {
                let (r, t) = &self.transforms[j + 1];
                let rf = mat_vec(pool, C, r, &f_next);
                let rn = mat_vec(pool, C, r, &n_next);
                let trf = cross(pool, C, t, &rf);
                f = join(pool, &rf, &f, None);
                m = join(pool, &rn, &m, None);
                m = vadd(pool, &m, &trf);
            }
            tau[j] = match self.kinds[j] {
                JointKind::Revolute => dot(pool, C, &m, &self.axes[j]),
                JointKind::Prismatic => dot(pool, C, &f, &self.axes[j]),
            };
            if let Some(ia) = self.armature[j] {
                let rotor = pool.mul(ia, qdd[j]);
                tau[j] = pool.add(tau[j], rotor);
            }
            f_next = f;
            n_next = m;
        }
        tau
    }
}
