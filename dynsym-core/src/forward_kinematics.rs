//! Forward kinematics on compact expressions, as methods of [`Chain`]: the poses of the link
//! frames, the position Jacobians of their origins, and the geometric Jacobian of one frame and
//! its acceleration bias `J̇ q̇`. What code generation emits beside the dynamics; checked against
//! the numeric [`crate::rnea`], which shares none of this.
//!
//! Joint frame `j` has rotation `E_j` and origin `o_j` in the base frame
//! (`E_j = E_{j−1} R_j`, `o_j = o_{j−1} + E_{j−1} t_j` for the chain's `X_j = (R_j, t_j)`); its
//! axis `u_j = E_j a_j` passes through `o_j`; link frame `j` is joint frame `j` moved by the
//! constant `(R'_j, t'_j)` of [`Chain::links`]. For a point `P` moving with link `k`, the
//! geometric Jacobian (linear velocity of `P`, angular velocity, base axes — Pinocchio's
//! `LOCAL_WORLD_ALIGNED`) has, for `j ≤ k`, the columns
//!
//! ```text
//! revolute:  (u_j × (P − o_j), u_j)          prismatic:  (u_j, 0)
//! ```
//!
//! and zeros for `j > k`, with `P − o_j` accumulated from the tip (`P − o_j = (P − o_{j+1}) +
//! E_j t_{j+1}`): no difference of two far positions. `J̇ q̇ = (P̈, ω̇)` at `q̈ = 0` follows from
//! the velocity recursion (every vector in base axes, `r_j = E_{j−1} t_j`):
//!
//! ```text
//! a_j = a_{j−1} + α_{j−1} × r_j + ω_{j−1} × (ω_{j−1} × r_j)   (+ 2 ω_{j−1} × u_j q̇_j, prismatic)
//! ω_j = ω_{j−1} + u_j q̇_j,  α_j = α_{j−1} + ω_{j−1} × u_j q̇_j  (revolute; unchanged, prismatic)
//! P̈ = a_k + α_k × d + ω_k × (ω_k × d),  d = P − o_k
//! ```
//!
//! or, in the joint frames (the form of the Newton–Euler's forward pass, cheaper where the axes
//! are coordinate axes), rotated into base axes at the end.

use crate::expr::{ExprId, Number, Pool};
use crate::kinematics::{
    Algebra, M3, V3, cross, identity, mat_mul, mat_t_vec, mat_vec, vadd, vscale,
};
use crate::newton_euler::Chain;
use crate::robot::JointKind;
use crate::spatial::vadd_kept;

const C: Algebra = Algebra::Compact;

/// The joint frames in the base frame.
struct World {
    /// `E_j`.
    rotation: Vec<M3>,
    /// `o_j`.
    origin: Vec<V3>,
    /// `r_j = o_j − o_{j−1} = E_{j−1} t_j`.
    step: Vec<V3>,
    /// `u_j = E_j a_j`.
    axis: Vec<V3>,
}

fn zero3(pool: &Pool) -> V3 {
    let z = pool.zero();
    [z, z, z]
}

/// A point's coordinates as pool numbers (read exactly, as the loaders read decimals).
pub fn point_expr(pool: &mut Pool, point: &[f64; 3]) -> V3 {
    point.map(|x| pool.num(Number::from_decimal(x)))
}

impl Chain {
    /// The first `count` joint frames in the base frame, positions' running sums kept.
    fn world(&self, pool: &mut Pool, count: usize) -> World {
        let mut e = identity(pool);
        let mut o = zero3(pool);
        let mut w = World {
            rotation: Vec::new(),
            origin: Vec::new(),
            step: Vec::new(),
            axis: Vec::new(),
        };
        for (j, (r, t)) in self.transforms.iter().enumerate().take(count) {
            let step = mat_vec(pool, C, &e, t);
            o = vadd_kept(pool, &step, &o);
            e = mat_mul(pool, C, &e, r);
            w.axis.push(mat_vec(pool, C, &e, &self.axes[j]));
            w.rotation.push(e);
            w.origin.push(o);
            w.step.push(step);
        }
        w
    }

    /// Link frame `j`'s rotation in the base frame and the vector from `o_j` to its origin.
    fn link_frame(&self, pool: &mut Pool, w: &World, j: usize) -> (M3, V3) {
        let (rp, tp) = &self.links[j];
        let rot = mat_mul(pool, C, &w.rotation[j], rp);
        let offset = mat_vec(pool, C, &w.rotation[j], tp);
        (rot, offset)
    }

    /// `P − o_k` for the point `point` of link frame `k`, in base axes, and the link frame's
    /// rotation.
    fn point_offset(&self, pool: &mut Pool, w: &World, k: usize, point: &V3) -> (M3, V3) {
        let (rot, offset) = self.link_frame(pool, w, k);
        let rp = mat_vec(pool, C, &rot, point);
        (rot, vadd(pool, &offset, &rp))
    }

    /// The columns `0..=k` of the Jacobian of a point `P` of link `k`, given `d = P − o_k`:
    /// `(linear, angular)` per column.
    fn columns(&self, pool: &mut Pool, w: &World, k: usize, d: &V3) -> Vec<(V3, V3)> {
        let mut cols = Vec::with_capacity(k + 1);
        let mut d = *d;
        for j in (0..=k).rev() {
            let u = w.axis[j];
            cols.push(match self.kinds[j] {
                JointKind::Revolute => (cross(pool, C, &u, &d), u),
                JointKind::Prismatic => (u, zero3(pool)),
            });
            if j > 0 {
                // P − o_{j−1} = (P − o_j) + r_j.
                d = vadd_kept(pool, &w.step[j], &d);
            }
        }
        cols.reverse();
        cols
    }

    /// The pose of every link frame in the base frame, homogeneous and row-major: `16 n`
    /// expressions, link by link.
    pub fn link_poses(&self, pool: &mut Pool) -> Vec<ExprId> {
        let n = self.axes.len();
        let w = self.world(pool, n);
        let mut out = Vec::with_capacity(16 * n);
        for j in 0..n {
            let (rot, offset) = self.link_frame(pool, &w, j);
            let p = vadd_kept(pool, &offset, &w.origin[j]);
            push_pose(pool, &mut out, &rot, &p);
        }
        out
    }

    /// The pose of the frame at `point` of link `k`'s frame with axes `axes` there (rows),
    /// homogeneous and row-major: 16 expressions.
    pub fn frame_pose(&self, pool: &mut Pool, k: usize, point: &V3, axes: &M3) -> Vec<ExprId> {
        let w = self.world(pool, k + 1);
        let (rot, d) = self.point_offset(pool, &w, k, point);
        let rot = mat_mul(pool, C, &rot, axes);
        let p = vadd_kept(pool, &d, &w.origin[k]);
        let mut out = Vec::with_capacity(16);
        push_pose(pool, &mut out, &rot, &p);
        out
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
        for (j, (lin, ang)) in cols.iter().enumerate() {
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
            for (j, (lin, _)) in cols.iter().enumerate() {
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
        for (j, &qd) in qd.iter().enumerate().take(k + 1) {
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
    pub fn jacobian_dot_qd_local(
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
        for (j, &qd) in qd.iter().enumerate().take(k + 1) {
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

/// The rows of `[R p; 0 0 0 1]`.
fn push_pose(pool: &mut Pool, out: &mut Vec<ExprId>, rot: &M3, p: &V3) {
    for r in 0..3 {
        out.extend_from_slice(&rot[r]);
        out.push(p[r]);
    }
    let (z, one) = (pool.zero(), pool.int(1));
    out.extend_from_slice(&[z, z, z, one]);
}
