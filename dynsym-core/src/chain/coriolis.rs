//! The Coriolis matrix of the Christoffel symbols of `D` in `O(n²)` nodes, as a method of
//! [`Chain`] ([`Chain::coriolis_matrix`]).
//!
//! **Coriolis matrix** (Echeandia & Wensing 2021, the form of Pinocchio's
//! `computeCoriolisMatrix`). In the base frame at the base origin `C = Σ_b J_bᵀ (I_b J̇_b +
//! B_b J_b)` with `B(I, v) = ½ (v ×* I − I v× + (I v) ×̄*)`, `(f ×̄*) s = s ×* f`, is the matrix of
//! the Christoffel symbols of `D`. With joint `k`'s axis `s_k`, `ṡ_k = v_λ(k) × s_k`, and the
//! sums over the links `b` of `k`'s subtree of the inertias `I^C_k`, their time derivatives
//! `İ^C_k = Σ (v_b ×* I_b − I_b v_b×)` (a rigid-inertia form with mass 0, first moment `ḣ` the
//! linear momentum, inertia `K̇ = 2 (h·v) 1 − v hᵀ − h vᵀ + Ω K − K Ω`) and the momenta
//! `μ_k = Σ I_b v_b`:
//!
//! ```text
//! C_jk = s_j · F_k                  (j on k's path),   F_k = I^C_k ṡ_k + ½ İ^C_k s_k + ½ s_k ×* μ_k
//! C_jk = ṡ_k · (I^C_j s_j) + s_k · G_j   (k on j's path, k ≠ j),   G_j = ½ İ^C_j s_j − ½ s_j ×* μ_j
//! C_jk = 0                          (j and k on different branches)
//! ```
//!
//! (`İ^C` is symmetric, and `s_j · (s_k ×* μ) = −s_k · (s_j ×* μ)`), so every entry is `O(1)`.

use super::Chain;
use crate::expr::{ExprId, Pool};
use crate::linalg::spatial::{sadd, sdot, shalf, ssub};

impl Chain {
    /// The Coriolis matrix `C(q, qd)` of the Christoffel symbols of `D`
    /// (`C_kj = Σ_i c_ijk qd_i`, `MATH.md`), row-major `n × n`, in `O(n²)` nodes (see the
    /// module documentation). Pass [`Pool::zero`] for velocities that are zero.
    ///
    /// # Panics
    ///
    /// If `qd` does not have one entry per joint.
    pub fn coriolis_matrix(&self, pool: &mut Pool, qd: &[ExprId]) -> Vec<ExprId> {
        let n = self.axes.len();
        let w = self.base_dynamics(pool, qd);
        // Per joint F_k = I^C ṡ + ½ (İ^C s + s ×* μ), G_k = ½ (İ^C s − s ×* μ).
        let mut f = Vec::with_capacity(n);
        let mut g = Vec::with_capacity(n);
        for k in 0..n {
            let isd = w.ic[k].apply(pool, &w.rates[k]);
            let plus = sadd(pool, &w.rs[k], &w.sm[k]);
            let plus = shalf(pool, &plus);
            f.push(sadd(pool, &isd, &plus));
            let minus = ssub(pool, &w.rs[k], &w.sm[k]);
            g.push(shalf(pool, &minus));
        }
        let mut c = Vec::with_capacity(n * n);
        for (j, gj) in g.iter().enumerate() {
            // k on j's subtree (j on k's path), and j's path.
            let below = crate::kinematics::in_subtree(&self.parent, j);
            let mut path = vec![false; n];
            for a in self.ancestors(j) {
                path[a] = true;
            }
            for (k, fk) in f.iter().enumerate() {
                c.push(if j <= k && below[k] {
                    sdot(pool, &w.axes[j], fk)
                } else if j > k && path[k] {
                    let a = sdot(pool, &w.rates[k], &w.y[j]);
                    let b = sdot(pool, &w.axes[k], gj);
                    pool.add(a, b)
                } else {
                    // Joints on different branches: `d_jk`, `d_ij` and `d_ik` do not depend on
                    // each other's coordinates, so every Christoffel symbol of the pair is 0.
                    pool.zero()
                });
            }
        }
        c
    }
}
