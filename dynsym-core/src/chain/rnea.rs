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

use super::Chain;
use crate::expr::{ExprId, Pool};
use crate::linalg::{Algebra, V3, cross, dot, mat_t_vec, mat_vec, vadd, vadd_kept, vscale};
use crate::robot::JointKind;

const C: Algebra = Algebra::Compact;

impl Chain {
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
    /// operations; this one stays `O(n)`. On short spatial chains either may be the cheaper:
    /// build both, keep the cheaper.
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
    pub(super) fn passes(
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
        // The base's (ω, ω̇, a): at rest, accelerating at −g⃗.
        let base = (zero3, zero3, gravity.map(|g| pool.neg(g)));
        let mut p = Passes::default();
        let mut wrenches = Vec::with_capacity(n);
        for j in self.forward() {
            let (r, t) = &self.transforms[j];
            let a = self.axes[j];
            let (mut omega, mut alpha, mut accel) = self.parent[j].map_or(base, |i| p.motion[i]);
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
        // Coming back, each body's force and moment are complete (its children's added) when
        // it is reached; it then adds them, moved into its parent's frame, to the parent's.
        p.tau = vec![z; n];
        for (j, (f, m)) in wrenches.into_iter().enumerate() {
            p.f[j] = f;
            p.m[j] = m;
        }
        for j in self.backward() {
            let (f, m) = (p.f[j], p.m[j]);
            p.tau[j] = match self.kinds[j] {
                JointKind::Revolute => dot(pool, C, &m, &self.axes[j]),
                JointKind::Prismatic => dot(pool, C, &f, &self.axes[j]),
            };
            if let Some(ia) = self.armature[j] {
                let rotor = pool.mul(ia, qdd[j]);
                p.tau[j] = pool.add(p.tau[j], rotor);
            }
            if let Some(i) = self.parent[j] {
                let (r, t) = &self.transforms[j];
                let rf = mat_vec(pool, C, r, &f);
                let rn = mat_vec(pool, C, r, &m);
                let trf = cross(pool, C, t, &rf);
                p.f[i] = join(pool, &rf, &p.f[i], None);
                let mi = join(pool, &rn, &p.m[i], None);
                p.m[i] = vadd(pool, &mi, &trf);
            }
        }
        p
    }
}

/// The Newton–Euler recursion's intermediates, per link: the previous link's `(ω, ω̇)`, those
/// and the origin's acceleration rotated into this joint frame `(Rᵀω, Rᵀω̇, Rᵀa)`, the link's
/// own `(ω, ω̇, a)`, the force and moment it receives from the link before, and the torques.
#[derive(Default)]
pub(super) struct Passes {
    pub(super) prev: Vec<(V3, V3)>,
    pub(super) rotated: Vec<(V3, V3, V3)>,
    pub(super) motion: Vec<(V3, V3, V3)>,
    pub(super) f: Vec<V3>,
    pub(super) m: Vec<V3>,
    pub(super) tau: Vec<ExprId>,
}

/// `a + b + c`.
pub(super) fn vadd3(pool: &mut Pool, a: &V3, b: &V3, c: &V3) -> V3 {
    let x = vadd(pool, a, b);
    vadd(pool, &x, c)
}

impl Chain {
    /// `(F, N)` of link `j` moving with `ω`, `ω̇`, `a` (see the module's formulas).
    pub(super) fn body_wrench(
        &self,
        pool: &mut Pool,
        w: &V3,
        wd: &V3,
        a: &V3,
        j: usize,
    ) -> (V3, V3) {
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
}
