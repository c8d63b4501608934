//! Forward kinematics on compact expressions, as methods of [`Chain`]: the joint frames in the
//! base frame and the poses of the link frames. What code generation emits beside the dynamics;
//! checked against the numeric [`crate::rnea`], which shares none of this.
//!
//! Joint frame `j` has rotation `E_j` and origin `o_j` in the base frame
//! (`E_j = E_λ(j) R_j`, `o_j = o_λ(j) + E_λ(j) t_j` for the chain's `X_j = (R_j, t_j)`); its
//! axis `u_j = E_j a_j` passes through `o_j`; link frame `j` is joint frame `j` moved by the
//! constant `(R'_j, t'_j)` of [`Chain::links`]. For a point `P` moving with link `k`, the
//! constant `(R'_j, t'_j)` of [`Chain::links`].

use super::Chain;
use crate::expr::{ExprId, Number, Pool};
use crate::linalg::{Algebra, M3, V3, identity, mat_mul, mat_vec, vadd, vadd_kept, zero3};

const C: Algebra = Algebra::Compact;

/// The joint frames in the base frame.
pub(super) struct World {
    /// `E_j`.
    pub(super) rotation: Vec<M3>,
    /// `o_j`.
    pub(super) origin: Vec<V3>,
    /// `r_j = o_j − o_λ(j) = E_λ(j) t_j`.
    pub(super) step: Vec<V3>,
    /// `u_j = E_j a_j`.
    pub(super) axis: Vec<V3>,
}

/// A point's coordinates as pool numbers (read exactly, as the loaders read decimals).
pub(crate) fn point_expr(pool: &mut Pool, point: &[f64; 3]) -> V3 {
    point.map(|x| pool.num(Number::from_decimal(x)))
}

impl Chain {
    /// The first `count` joint frames in the base frame, each from its parent's, positions'
    /// running sums kept.
    pub(super) fn world(&self, pool: &mut Pool, count: usize) -> World {
        let mut w = World {
            rotation: Vec::new(),
            origin: Vec::new(),
            step: Vec::new(),
            axis: Vec::new(),
        };
        for (j, (r, t)) in self.transforms.iter().enumerate().take(count) {
            let (e, o) = match self.parent[j] {
                Some(p) => (w.rotation[p], w.origin[p]),
                None => (identity(pool), zero3(pool)),
            };
            let step = mat_vec(pool, C, &e, t);
            let o = vadd_kept(pool, &step, &o);
            let e = mat_mul(pool, C, &e, r);
            w.axis.push(mat_vec(pool, C, &e, &self.axes[j]));
            w.rotation.push(e);
            w.origin.push(o);
            w.step.push(step);
        }
        w
    }

    /// Link frame `j`'s rotation in the base frame and the vector from `o_j` to its origin.
    pub(super) fn link_frame(&self, pool: &mut Pool, w: &World, j: usize) -> (M3, V3) {
        let (rp, tp) = &self.links[j];
        let rot = mat_mul(pool, C, &w.rotation[j], rp);
        let offset = mat_vec(pool, C, &w.rotation[j], tp);
        (rot, offset)
    }

    /// `P − o_k` for the point `point` of link frame `k`, in base axes, and the link frame's
    /// rotation.
    pub(super) fn point_offset(
        &self,
        pool: &mut Pool,
        w: &World,
        k: usize,
        point: &V3,
    ) -> (M3, V3) {
        let (rot, offset) = self.link_frame(pool, w, k);
        let rp = mat_vec(pool, C, &rot, point);
        (rot, vadd(pool, &offset, &rp))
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
