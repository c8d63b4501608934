//! The mass matrix by the composite-rigid-body algorithm in the base frame, as a method of
//! [`Chain`] ([`Chain::mass_matrix`]).

use super::Chain;
use crate::expr::{ExprId, Pool};
use crate::linalg::spatial::sdot;

impl Chain {
    /// The mass matrix by the composite-rigid-body algorithm in the base frame:
    /// `D_jk = s_j · (I^C_k s_k)` for `j ≤ k`, with `I^C_k` the suffix sum of the links' inertias
    /// about the base origin (plain sums there), row-major `n × n`, `O(n²)` nodes.
    pub fn mass_matrix(&self, pool: &mut Pool) -> Vec<ExprId> {
        let n = self.axes.len();
        let mut frames = Vec::with_capacity(n);
        let mut axes = Vec::with_capacity(n);
        let mut links = Vec::with_capacity(n);
        for j in 0..n {
            let (s, inertia) = self.world_link(pool, j, &mut frames);
            axes.push(s);
            links.push(inertia);
        }
        let z = pool.zero();
        let mut d = vec![z; n * n];
        // Coming back, each body's composite inertia is complete when it is reached (its
        // children's added); it then adds it to its parent's.
        let mut composite = links;
        for k in self.backward() {
            let y = composite[k].apply(pool, &axes[k]);
            for j in self.ancestors(k) {
                let x = sdot(pool, &axes[j], &y);
                d[j * n + k] = x;
                d[k * n + j] = x;
            }
            if let Some(p) = self.parent[k] {
                composite[p] = composite[k].add_to(pool, &composite[p]);
            }
        }
        for (k, ia) in self.armature.iter().enumerate() {
            if let Some(ia) = ia {
                d[k * n + k] = pool.add(d[k * n + k], *ia);
            }
        }
        d
    }
}
