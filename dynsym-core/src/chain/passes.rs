//! The passes the algorithms share: the bodies' order out and back ([`Chain::forward`],
//! [`Chain::backward`]), a body's path to the base ([`Chain::ancestors`]), the sums over
//! subtrees ([`Chain::subtree_sums`]), and the velocity pass
//! in the joint frames ([`Chain::velocities`]) that forward dynamics and the kinetic energy run.
//!
//! Every pass reads `λ(j)` (a chain is `λ(j) = j − 1`); the sums over a body's subtree are
//! [`Chain::subtree_sums`]'s (a chain's suffix sums).
//!
//! Each pass calls its caller back at fixed points of every body, so that the nodes come into the
//! pool in the order the caller's own loop would have created them (the pool's ids, and so the
//! generated code, depend on that order).

use super::Chain;
use crate::expr::{ExprId, Pool};
use crate::linalg::spatial::{S6, motion_to_child, sadd_kept, smul};
use crate::linalg::zero3;

impl Chain {
    /// The number of bodies.
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// Whether the chain has no bodies.
    pub fn is_empty(&self) -> bool {
        self.parent.is_empty()
    }

    /// The bodies going out: every parent before its children.
    pub fn forward(&self) -> std::ops::Range<usize> {
        0..self.len()
    }

    /// The bodies coming back: every child before its parent.
    pub fn backward(&self) -> std::iter::Rev<std::ops::Range<usize>> {
        self.forward().rev()
    }

    /// Each body's value plus its subtree's, coming back: `x_k + Σ_c X_c` over its children `c`
    /// in index order (in a chain, `x_k + X_{k+1}`, the suffix sums), sums kept as one term.
    pub(super) fn subtree_sums(&self, pool: &mut Pool, x: &mut [S6]) {
        let children = crate::kinematics::children(&self.parent);
        for k in self.backward() {
            let mut children = children[k].iter().copied();
            let Some(first) = children.next() else {
                continue;
            };
            let mut sum = x[first];
            for c in children {
                sum = sadd_kept(pool, &sum, &x[c]);
            }
            x[k] = sadd_kept(pool, &x[k], &sum);
        }
    }

    /// Body `j` and its ancestors, from the base out to `j`.
    pub(crate) fn ancestors(&self, j: usize) -> Vec<usize> {
        let mut path = vec![j];
        while let Some(p) = self.parent[*path.last().expect("non-empty")] {
            path.push(p);
        }
        path.reverse();
        path
    }

    /// The spatial velocity pass in the joint frames: per body `j` going out, the parent's
    /// velocity `v_λ` in frame `j` (`X_j v_λ`) and the joint's `s_j q̇_j`, then its own
    /// `v_j = s_j q̇_j + X_j v_λ` (the parent's kept as one term). `joint(pool, j, X_j v_λ,
    /// s_j q̇_j)` runs between the two, `body(pool, j, v_j)` after. Returns every `v_j`.
    ///
    /// # Panics
    ///
    /// If `qd` does not have one entry per body.
    pub(super) fn velocities(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        mut joint: impl FnMut(&mut Pool, usize, &S6, &S6),
        mut body: impl FnMut(&mut Pool, usize, &S6),
    ) -> Vec<S6> {
        assert_eq!(qd.len(), self.len(), "one velocity per joint");
        let base: S6 = (zero3(pool), zero3(pool));
        let mut vel: Vec<S6> = Vec::with_capacity(self.len());
        for j in self.forward() {
            let (r, t) = &self.transforms[j];
            let from = self.parent[j].map_or(base, |p| vel[p]);
            let v = motion_to_child(pool, r, t, &from);
            let s = self.local_axis(pool, j);
            let sq = smul(pool, qd[j], &s);
            joint(pool, j, &v, &sq);
            let here = sadd_kept(pool, &sq, &v);
            vel.push(here);
            body(pool, j, &here);
        }
        vel
    }
}
