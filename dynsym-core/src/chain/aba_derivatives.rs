//! The derivatives of the inverse dynamics at the forward dynamics' accelerations, as a method
//! of [`Chain`] (`Chain::forward_dynamics_and_derivatives`): the bias torques, a caller's solve
//! for `qdd`, then [`Chain::inverse_dynamics_derivatives`]'s formulas, on one set of base-frame
//! quantities.

use super::Chain;
use crate::expr::{ExprId, Pool};
use crate::linalg::spatial::{S6, fcross, sadd, sadd_kept, sdot, smul, suffix_sums};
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
        let mut acc: S6 = (zero3(pool), vneg(pool, gravity));
        let mut bias_before = Vec::with_capacity(n);
        let mut rest = Vec::with_capacity(n); // f⁰_k
        for (k, &rate) in qd.iter().enumerate() {
            bias_before.push(acc);
            let sdq = smul(pool, rate, &w.rates[k]);
            acc = sadd_kept(pool, &sdq, &acc);
            let ia = w.links[k].apply(pool, &acc);
            let vm = fcross(pool, &w.vel[k], &w.mu[k]);
            rest.push(sadd(pool, &ia, &vm));
        }
        let mut rest_sums = rest.clone();
        suffix_sums(pool, &mut rest_sums);
        let h: Vec<ExprId> = (0..n)
            .map(|m| sdot(pool, &w.axes[m], &rest_sums[m]))
            .collect();
        let qdd = solve(pool, &h);
        assert_eq!(qdd.len(), n, "one acceleration per joint");
        // α_k = Σ_{i≤k} s_i qdd_i; a_k = a⁰_k + α_k.
        let zero: S6 = (zero3(pool), zero3(pool));
        let mut alpha = zero;
        let mut before = Vec::with_capacity(n);
        let mut force = Vec::with_capacity(n);
        for k in 0..n {
            before.push(sadd(pool, &bias_before[k], &alpha));
            let sq = smul(pool, qdd[k], &w.axes[k]);
            alpha = sadd_kept(pool, &sq, &alpha);
            let ia = w.links[k].apply(pool, &alpha);
            force.push(sadd_kept(pool, &ia, &rest[k]));
        }
        suffix_sums(pool, &mut force);
        self.derivatives_from(pool, &w, &before, &force)
    }
}
