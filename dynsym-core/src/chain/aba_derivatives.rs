//! The derivatives of the inverse dynamics at the forward dynamics' accelerations, as a method
//! of [`Chain`] (`Chain::forward_dynamics_and_derivatives`): the bias torques, a caller's solve
//! for `qdd`, then [`Chain::inverse_dynamics_derivatives`]'s formulas, on one set of base-frame
//! quantities.

use super::Chain;
use crate::expr::{ExprId, Pool};
use crate::linalg::spatial::{S6, fcross, sadd, sadd_kept, sdot, smul};
use crate::linalg::{V3, vneg, zero3};

impl Chain {
    /// The derivatives of the inverse dynamics at the forward dynamics' accelerations, on one set of
    /// base-frame quantities: the bias torques `h = C qd + g` (no friction) as
    /// `s_m · f⁰^C_m` with `f⁰` the links' forces at `qdd = 0`, then `qdd = solve(h)`, then the
    /// forces `f = f⁰ + I_k Σ_{i≤k} s_i qdd_i` and [`Chain::inverse_dynamics_derivatives`]'s
    /// formulas at that `qdd`: `(∂tau/∂q, ∂tau/∂qd)`, each row-major `n × n`.
    pub(crate) fn forward_dynamics_and_derivatives(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        gravity: &V3,
        solve: impl FnOnce(&mut Pool, &[ExprId]) -> Vec<ExprId>,
    ) -> Vec<ExprId> {
        let n = self.axes.len();
        let w = self.base_dynamics(pool, qd);
        let base: S6 = (zero3(pool), vneg(pool, gravity));
        let mut bias: Vec<S6> = Vec::with_capacity(n);
        let mut bias_before = Vec::with_capacity(n);
        let mut rest = Vec::with_capacity(n); // f⁰_k
        for (k, &rate) in qd.iter().enumerate() {
            let from = self.parent[k].map_or(base, |p| bias[p]);
            bias_before.push(from);
            let sdq = smul(pool, rate, &w.rates[k]);
            let acc = sadd_kept(pool, &sdq, &from);
            bias.push(acc);
            let ia = w.links[k].apply(pool, &acc);
            let vm = fcross(pool, &w.vel[k], &w.mu[k]);
            rest.push(sadd(pool, &ia, &vm));
        }
        let mut rest_sums = rest.clone();
        self.subtree_sums(pool, &mut rest_sums);
        let h: Vec<ExprId> = (0..n)
            .map(|m| sdot(pool, &w.axes[m], &rest_sums[m]))
            .collect();
        let qdd = solve(pool, &h);
        assert_eq!(qdd.len(), n, "one acceleration per joint");
        // α_k = Σ s_i qdd_i over k's path (in a chain, i ≤ k); a_k = a⁰_k + α_k.
        let zero: S6 = (zero3(pool), zero3(pool));
        let mut alphas: Vec<S6> = Vec::with_capacity(n);
        let mut before = Vec::with_capacity(n);
        let mut force = Vec::with_capacity(n);
        for k in 0..n {
            let alpha = self.parent[k].map_or(zero, |p| alphas[p]);
            before.push(sadd(pool, &bias_before[k], &alpha));
            let sq = smul(pool, qdd[k], &w.axes[k]);
            let alpha = sadd_kept(pool, &sq, &alpha);
            alphas.push(alpha);
            let ia = w.links[k].apply(pool, &alpha);
            force.push(sadd_kept(pool, &ia, &rest[k]));
        }
        self.subtree_sums(pool, &mut force);
        self.derivatives_from(pool, &w, &before, &force)
    }
}
