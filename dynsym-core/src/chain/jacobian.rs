//! Jacobians on compact expressions, as methods of [`Chain`]: the position Jacobians of the link
//! frames' origins, and the geometric Jacobian of one frame and its acceleration bias `J̇ q̇`.
//! In the notation of [`super::kinematics`]: for a point `P` moving with link `k`, the
//! `LOCAL_WORLD_ALIGNED`) has, for `j` on the path from the base to `k`, the columns
//!
//! ```text
//! revolute:  (u_j × (P − o_j), u_j)          prismatic:  (u_j, 0)
//! ```
//!
//! and zeros for the other joints (after `k`, or on other branches), with `P − o_j` accumulated
//! from the tip (`P − o_λ(c) = (P − o_c) + r_c` along the path): no difference of two far
//! positions. `J̇ q̇ = (P̈, ω̇)` at `q̈ = 0` follows from
//! the velocity recursion along the path from the base to `k` (every vector in base axes,
//! `r_j = E_λ(j) t_j`, each body's state its parent's):
//!
//! ```text
//! a_j = a_λ + α_λ × r_j + ω_λ × (ω_λ × r_j)   (+ 2 ω_λ × u_j q̇_j, prismatic)
//! ω_j = ω_λ + u_j q̇_j,  α_j = α_λ + ω_λ × u_j q̇_j  (revolute; unchanged, prismatic)
//! P̈ = a_k + α_k × d + ω_k × (ω_k × d),  d = P − o_k
//! ```
//!
//! or, in the joint frames (the form of the Newton–Euler's forward pass, cheaper where the axes
//! are coordinate axes), rotated into base axes at the end.

use super::Chain;
use super::kinematics::World;
use crate::expr::{ExprId, Pool};
use crate::linalg::{
    Algebra, V3, cross, identity, mat_mul, mat_t_vec, mat_vec, vadd, vadd_kept, vscale, zero3,
};
use crate::robot::JointKind;

const C: Algebra = Algebra::Compact;

impl Chain {
    /// The nonzero columns of the Jacobian of a point `P` of link `k`, given `d = P − o_k`:
    /// `(joint, linear, angular)` for `k` and its ancestors, from the base out.
    fn columns(&self, pool: &mut Pool, w: &World, k: usize, d: &V3) -> Vec<(usize, V3, V3)> {
        let mut cols = Vec::with_capacity(k + 1);
        let mut d = *d;
        for j in self.ancestors(k).into_iter().rev() {
            let u = w.axis[j];
            cols.push(match self.kinds[j] {
                JointKind::Revolute => (j, cross(pool, C, &u, &d), u),
                JointKind::Prismatic => (j, u, zero3(pool)),
            });
            if self.parent[j].is_some() {
                // P − o_λ(j) = (P − o_j) + r_j.
                d = vadd_kept(pool, &w.step[j], &d);
            }
        }
        cols.reverse();
        cols
    }

    /// The geometric Jacobian of the point `point` of link `k`'s frame, `6 × n` row-major:
    /// rows 0–2 its linear velocity, rows 3–5 the angular velocity, base axes.
    pub fn jacobian(&self, pool: &mut Pool, k: usize, point: &V3) -> Vec<ExprId> {
        let n = self.axes.len();
        let w = self.world(pool, k + 1);
        let (_, d) = self.point_offset(pool, &w, k, point);
        let cols = self.columns(pool, &w, k, &d);
        let z = pool.zero();
        let mut out = vec![z; 6 * n];
        for (j, lin, ang) in &cols {
            for r in 0..3 {
                out[r * n + j] = lin[r];
                out[(r + 3) * n + j] = ang[r];
            }
        }
        out
    }

    /// The position Jacobian of every link frame's origin, `3 × n` each, row-major, link by
    /// link: `3 n²` expressions.
    pub fn link_origin_jacobians(&self, pool: &mut Pool) -> Vec<ExprId> {
        let n = self.axes.len();
        let w = self.world(pool, n);
        let z = pool.zero();
        let mut out = vec![z; 3 * n * n];
        for i in 0..n {
            let (_, d) = self.link_frame(pool, &w, i);
            let cols = self.columns(pool, &w, i, &d);
            for (j, lin, _) in &cols {
                for r in 0..3 {
                    out[(i * 3 + r) * n + j] = lin[r];
                }
            }
        }
        out
    }

    /// `J̇ q̇` of the point `point` of link `k`'s frame, `(P̈, ω̇)` at `q̈ = 0` in base axes, by
    /// the velocity recursion in base axes.
    pub fn jacobian_dot_qd(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        k: usize,
        point: &V3,
    ) -> Vec<ExprId> {
        let w = self.world(pool, k + 1);
        let mut omega = zero3(pool);
        let mut alpha = zero3(pool);
        let mut accel = zero3(pool);
        // Along the path from the base to k: each body's state is its parent's.
        for j in self.ancestors(k) {
            let qd = qd[j];
            let r = w.step[j];
            accel = bias_step(pool, &accel, &alpha, &omega, &r);
            let uqd = vscale(pool, C, qd, &w.axis[j]);
            let wu = cross(pool, C, &omega, &uqd);
            match self.kinds[j] {
                JointKind::Revolute => {
                    omega = vadd_kept(pool, &uqd, &omega);
                    alpha = vadd_kept(pool, &wu, &alpha);
                }
                JointKind::Prismatic => {
                    let twice = vadd(pool, &wu, &wu);
                    accel = vadd_kept(pool, &twice, &accel);
                }
            }
        }
        let (_, d) = self.point_offset(pool, &w, k, point);
        let a = bias_step(pool, &accel, &alpha, &omega, &d);
        a.into_iter().chain(alpha).collect()
    }

    /// [`Chain::jacobian_dot_qd`] by the recursion in the joint frames (the Newton–Euler's
    /// forward pass at `q̈ = 0` without gravity), the result rotated into base axes by `E_k`.
    pub(crate) fn jacobian_dot_qd_local(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        k: usize,
        point: &V3,
    ) -> Vec<ExprId> {
        let mut omega = zero3(pool);
        let mut alpha = zero3(pool);
        let mut accel = zero3(pool);
        let mut e = identity(pool);
        for j in self.ancestors(k) {
            let qd = qd[j];
            let (r, t) = &self.transforms[j];
            let a = bias_step(pool, &accel, &alpha, &omega, t);
            accel = mat_t_vec(pool, C, r, &a);
            let w = mat_t_vec(pool, C, r, &omega);
            let wd = mat_t_vec(pool, C, r, &alpha);
            let aqd = vscale(pool, C, qd, &self.axes[j]);
            let wa = cross(pool, C, &w, &aqd);
            match self.kinds[j] {
                JointKind::Revolute => {
                    omega = vadd_kept(pool, &aqd, &w);
                    alpha = vadd_kept(pool, &wa, &wd);
                }
                JointKind::Prismatic => {
                    omega = w;
                    alpha = wd;
                    let twice = vadd(pool, &wa, &wa);
                    accel = vadd_kept(pool, &twice, &accel);
                }
            }
            e = mat_mul(pool, C, &e, r);
        }
        // The point in joint frame k: t' + R' point.
        let (rp, tp) = &self.links[k];
        let rpp = mat_vec(pool, C, rp, point);
        let d = vadd(pool, tp, &rpp);
        let a = bias_step(pool, &accel, &alpha, &omega, &d);
        let a = mat_vec(pool, C, &e, &a);
        let alpha = mat_vec(pool, C, &e, &alpha);
        a.into_iter().chain(alpha).collect()
    }
}

/// `a + α × r + ω × (ω × r)`: the acceleration of a point at `r` from one whose acceleration is
/// `a`, on a body of angular velocity `ω` and acceleration `α`.
fn bias_step(pool: &mut Pool, a: &V3, alpha: &V3, omega: &V3, r: &V3) -> V3 {
    let ar = cross(pool, C, alpha, r);
    let wr = cross(pool, C, omega, r);
    let wwr = cross(pool, C, omega, &wr);
    let fresh = vadd(pool, &ar, &wwr);
    vadd_kept(pool, &fresh, a)
}
