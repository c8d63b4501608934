//! The mass matrix by the composite-rigid-body algorithm in the base frame, as a method of
//! [`Chain`] ([`Chain::mass_matrix`]).

use super::Chain;
use crate::expr::{ExprId, Pool};
use crate::linalg::spatial::{Rigid, sdot};
use crate::linalg::{identity, zero3};

impl Chain {
    /// The mass matrix by the composite-rigid-body algorithm in the base frame:
    /// `D_jk = s_j · (I^C_k s_k)` for `j ≤ k`, with `I^C_k` the suffix sum of the links' inertias
    /// about the base origin (plain sums there), row-major `n × n`, `O(n²)` nodes.
    pub fn mass_matrix(&self, pool: &mut Pool) -> Vec<ExprId> {
        let n = self.axes.len();
        let mut e = identity(pool);
        let mut o = zero3(pool);
        let mut axes = Vec::with_capacity(n);
        let mut links = Vec::with_capacity(n);
        for j in 0..n {
            let (s, inertia) = self.world_link(pool, j, &mut e, &mut o);
            axes.push(s);
            links.push(inertia);
        }
        let z = pool.zero();
        let mut d = vec![z; n * n];
        let mut acc: Option<Rigid> = None;
        for k in (0..n).rev() {
            let sum = match &acc {
                None => links[k],
                Some(a) => a.add_to(pool, &links[k]),
            };
            let y = sum.apply(pool, &axes[k]);
            for j in 0..=k {
                let x = sdot(pool, &axes[j], &y);
                d[j * n + k] = x;
                d[k * n + j] = x;
            }
            acc = Some(sum);
        }
        for (k, ia) in self.armature.iter().enumerate() {
            if let Some(ia) = ia {
                d[k * n + k] = pool.add(d[k * n + k], *ia);
            }
        }
        d
    }
}
