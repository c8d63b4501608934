//! The derivatives of the inverse dynamics `(∂tau/∂q, ∂tau/∂qd)` on compact expressions, as
//! methods of [`Chain`]: `∂tau/∂q` by forward-mode tangents of the Newton–Euler recursion
//! (`Chain::inverse_dynamics_dq`), and both in `O(n²)` nodes from the base-frame quantities
//! ([`Chain::inverse_dynamics_derivatives`]).
//!
//! **Derivatives of the inverse dynamics** (the same suffix sums; derived in `MATH.md`). With
//! the accelerations `a_k = a_{k−1} + s_k q̈_k + ṡ_k q̇_k` (`a_{−1} = (0, −g⃗)`), the links'
//! forces' suffix sums `f^C_k = Σ_{b≥k} (I_b a_b + v_b ×* μ_b)`, `y_m = I^C_m s_m`,
//! `γ_m = İ^C_m s_m − s_m ×* μ^C_m` and `β_j = s_j × a_{j−1} + ṡ_j × v_{j−1}`:
//!
//! ```text
//! ∂τ_m/∂q_j  = γ_m · ṡ_j − y_m · β_j                    (m ≥ j)
//! ∂τ_m/∂q_j  = s_m · (s_j ×* f^C_j − I^C_j β_j + İ^C_j ṡ_j + ṡ_j ×* μ^C_j)   (m < j)
//! ∂τ_m/∂q̇_j = 2 ṡ_j · y_m + s_j · γ_m                  (m ≥ j)
//! ∂τ_m/∂q̇_j = s_m · (2 I^C_j ṡ_j + İ^C_j s_j + s_j ×* μ^C_j)                (m < j)
//! ```
//!
//! (`∂τ/∂q̇ = 2 C`): moving `q_j` moves links `j…` rigidly about `s_j`, under which every
//! pairing is invariant, so only what comes from before joint `j` (`v_{j−1}`, `a_{j−1}`)
//! contributes. Every entry is `O(1)`: a fixed-base arm's zero column (a vertical first axis
//! under gravity along it) folds away.

use super::Chain;
use super::base_frame::BaseDynamics;
use super::rnea::vadd3;
use crate::expr::{ExprId, Number, Pool};
use crate::linalg::spatial::{S6, fcross, mcross, sadd, sadd_kept, sdot, smul, ssub};
use crate::linalg::{
    Algebra, V3, cross, dot, mat_t_vec, mat_vec, times, vadd, vneg, vscale, zero3,
};
use crate::robot::JointKind;

const C: Algebra = Algebra::Compact;

impl Chain {
    /// `∂tau/∂q`, row-major `n × n` (row `i` the torque, column `j` the joint), by forward-mode
    /// tangents of the recursion: joint `j`'s coordinate enters only its own transform, where
    /// `R_j = R_j⁰ Rot(u, q_j)` gives `d(R_jᵀ v)/dq_j = −u × R_jᵀ v` and `d(R_j v)/dq_j =
    /// R_j (u × v)` (revolute), and `dt_j/dq_j = R_j u` (prismatic). The tangents of the links
    /// before `j` are zero and fold away, so column `j` costs the links from `j` on going out
    /// and every link coming back.
    pub(crate) fn inverse_dynamics_dq(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        qdd: &[ExprId],
        gravity: &V3,
    ) -> Vec<ExprId> {
        let n = self.axes.len();
        let z = pool.zero();
        let zero3 = [z, z, z];
        let p = self.passes(pool, qd, qdd, gravity, false);
        let mut out = vec![z; n * n];
        let children = crate::kinematics::children(&self.parent);
        for col in 0..n {
            // The bodies whose motion q_col moves (its subtree), and those whose wrench it
            // changes (those and col's ancestors): the others' tangents are zero.
            let moved = crate::kinematics::in_subtree(&self.parent, col);
            let mut on_path = vec![false; n];
            for a in self.ancestors(col) {
                on_path[a] = true;
            }
            // Forward tangents, each from its parent's (zero for col itself).
            let (mut t_om, mut t_al, mut t_ac) = (vec![zero3; n], vec![zero3; n], vec![zero3; n]);
            for j in (col..n).filter(|&j| moved[j]) {
                let (mut d_om, mut d_al, mut d_ac) = match self.parent[j] {
                    Some(p) if j != col => (t_om[p], t_al[p], t_ac[p]),
                    _ => (zero3, zero3, zero3),
                };
                let (r, t) = &self.transforms[j];
                let a = self.axes[j];
                let here = j == col;
                let revolute = self.kinds[j] == JointKind::Revolute;
                let (po, pa) = p.prev[j];
                let dwt = cross(pool, C, &d_om, t);
                let w_t = cross(pool, C, &po, t);
                let x1 = cross(pool, C, &d_om, &w_t);
                let x2 = cross(pool, C, &po, &dwt);
                let dat = cross(pool, C, &d_al, t);
                let mut dacc = vadd3(pool, &d_ac, &dat, &x1);
                dacc = vadd(pool, &dacc, &x2);
                if here && !revolute {
                    // dt/dq = R u.
                    let dt = mat_vec(pool, C, r, &a);
                    let adt = cross(pool, C, &pa, &dt);
                    let wdt = cross(pool, C, &po, &dt);
                    let wwdt = cross(pool, C, &po, &wdt);
                    dacc = vadd3(pool, &dacc, &adt, &wwdt);
                }
                let mut dar = mat_t_vec(pool, C, r, &dacc);
                let mut dw = mat_t_vec(pool, C, r, &d_om);
                let mut dwd = mat_t_vec(pool, C, r, &d_al);
                if here && revolute {
                    // d(Rᵀ v)/dq = −u × Rᵀ v.
                    let (w, wd, ar) = p.rotated[j];
                    let x = cross(pool, C, &ar, &a);
                    dar = vadd(pool, &dar, &x);
                    let x = cross(pool, C, &w, &a);
                    dw = vadd(pool, &dw, &x);
                    let x = cross(pool, C, &wd, &a);
                    dwd = vadd(pool, &dwd, &x);
                }
                if revolute {
                    let aqd = vscale(pool, C, qd[j], &a);
                    d_om = dw;
                    let x = cross(pool, C, &dw, &aqd);
                    d_al = vadd(pool, &dwd, &x);
                    d_ac = dar;
                } else {
                    d_om = dw;
                    d_al = dwd;
                    let aqd = vscale(pool, C, qd[j], &a);
                    let co = cross(pool, C, &d_om, &aqd);
                    let co = vadd(pool, &co, &co);
                    d_ac = vadd(pool, &dar, &co);
                }
                t_om[j] = d_om;
                t_al[j] = d_al;
                t_ac[j] = d_ac;
            }
            // Backward tangents: each body's own, plus its children's moved into its frame
            // (in a chain, the next body's), over the bodies they are not zero on.
            let mut wrench = vec![(zero3, zero3); n];
            for j in (0..n).rev().filter(|&j| moved[j] || on_path[j]) {
                let (df, dn) = if moved[j] {
                    self.body_wrench_tangent(
                        pool,
                        j,
                        (&p.motion[j].0, &t_om[j]),
                        &t_al[j],
                        &t_ac[j],
                    )
                } else {
                    (zero3, zero3)
                };
                let (mut fs, mut ns) = (df, dn);
                for &c in children[j].iter().filter(|&&c| moved[c] || on_path[c]) {
                    let (df_next, dn_next) = wrench[c];
                    let (r, t) = &self.transforms[c];
                    let mut rdf = mat_vec(pool, C, r, &df_next);
                    let mut rdn = mat_vec(pool, C, r, &dn_next);
                    let mut dt = zero3;
                    if c == col {
                        let a = self.axes[c];
                        if self.kinds[c] == JointKind::Revolute {
                            // d(R v)/dq = R (u × v).
                            let x = cross(pool, C, &a, &p.f[c]);
                            let x = mat_vec(pool, C, r, &x);
                            rdf = vadd(pool, &rdf, &x);
                            let x = cross(pool, C, &a, &p.m[c]);
                            let x = mat_vec(pool, C, r, &x);
                            rdn = vadd(pool, &rdn, &x);
                        } else {
                            dt = mat_vec(pool, C, r, &a);
                        }
                    }
                    let rf = mat_vec(pool, C, r, &p.f[c]);
                    let x = cross(pool, C, t, &rdf);
                    let y = cross(pool, C, &dt, &rf);
                    fs = vadd(pool, &fs, &rdf);
                    ns = vadd3(pool, &ns, &rdn, &x);
                    ns = vadd(pool, &ns, &y);
                }
                out[j * n + col] = match self.kinds[j] {
                    JointKind::Revolute => dot(pool, C, &ns, &self.axes[j]),
                    JointKind::Prismatic => dot(pool, C, &fs, &self.axes[j]),
                };
                wrench[j] = (fs, ns);
            }
        }
        out
    }

    /// The tangent of [`Chain::body_wrench`] for tangents `dω`, `dω̇`, `da` at `ω`.
    fn body_wrench_tangent(
        &self,
        pool: &mut Pool,
        j: usize,
        (w, dw): (&V3, &V3),
        dwd: &V3,
        da: &V3,
    ) -> (V3, V3) {
        let h = &self.moment[j];
        let k = &self.inertia[j];
        let mda = vscale(pool, C, self.mass[j], da);
        let dah = cross(pool, C, dwd, h);
        let wh = cross(pool, C, w, h);
        let dwh = cross(pool, C, dw, h);
        let x1 = cross(pool, C, dw, &wh);
        let x2 = cross(pool, C, w, &dwh);
        let f = vadd3(pool, &mda, &dah, &x1);
        let f = vadd(pool, &f, &x2);
        let kda = mat_vec(pool, C, k, dwd);
        let kw = mat_vec(pool, C, k, w);
        let kdw = mat_vec(pool, C, k, dw);
        let y1 = cross(pool, C, dw, &kw);
        let y2 = cross(pool, C, w, &kdw);
        let hda = cross(pool, C, h, da);
        let nn = vadd3(pool, &kda, &y1, &y2);
        (f, vadd(pool, &nn, &hda))
    }
}

impl Chain {
    /// `(∂tau/∂q, ∂tau/∂qd)` of the rigid bodies' inverse dynamics, each row-major `n × n`, in
    /// `O(n²)` nodes by the base-frame formulas of the module documentation (no friction: add
    /// the viscous diagonal to `∂tau/∂qd`). `qdd` may be expressions (a forward dynamics'): the
    /// accelerations keep them as single terms.
    ///
    /// # Panics
    ///
    /// If `qd` or `qdd` does not have one entry per joint.
    pub fn inverse_dynamics_derivatives(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        qdd: &[ExprId],
        gravity: &V3,
    ) -> Vec<ExprId> {
        let n = self.axes.len();
        assert_eq!(qdd.len(), n, "one acceleration per joint");
        let w = self.base_dynamics(pool, qd);
        // Accelerations a_k (gravity as the base's −g⃗), the links' forces f_k = I a + v ×* μ
        // and their suffix sums.
        let base: S6 = (zero3(pool), vneg(pool, gravity));
        let mut accel: Vec<S6> = Vec::with_capacity(n);
        let mut before = Vec::with_capacity(n); // a_λ(k)
        let mut force = Vec::with_capacity(n);
        for k in 0..n {
            let from = self.parent[k].map_or(base, |p| accel[p]);
            before.push(from);
            let sdq = smul(pool, qd[k], &w.rates[k]);
            let a = sadd_kept(pool, &sdq, &from);
            let sq = smul(pool, qdd[k], &w.axes[k]);
            let acc = sadd_kept(pool, &a, &sq);
            accel.push(acc);
            let ia = w.links[k].apply(pool, &acc);
            let vm = fcross(pool, &w.vel[k], &w.mu[k]);
            force.push(sadd(pool, &ia, &vm));
        }
        self.subtree_sums(pool, &mut force);
        self.derivatives_from(pool, &w, &before, &force)
    }

    /// The formulas of [`Chain::inverse_dynamics_derivatives`] from the base-frame quantities,
    /// the accelerations before each joint `a_{k−1}` and the forces' suffix sums `f^C_k`.
    pub(super) fn derivatives_from(
        &self,
        pool: &mut Pool,
        w: &BaseDynamics,
        before: &[S6],
        force: &[S6],
    ) -> Vec<ExprId> {
        let n = self.axes.len();
        let z = pool.zero();
        let zero: S6 = (zero3(pool), zero3(pool));
        let mut dq = vec![z; n * n];
        let mut dqd = vec![z; n * n];
        // Per row m: İ^C s − s ×* μ^C, paired with ṡ_j (by q) and s_j (by qd).
        let g2: Vec<S6> = (0..n).map(|m| ssub(pool, &w.rs[m], &w.sm[m])).collect();
        for j in 0..n {
            let (s, sd) = (w.axes[j], w.rates[j]);
            let v_before = self.parent[j].map_or(zero, |p| w.vel[p]);
            // β_j = s_j × a_{j−1} + ṡ_j × v_{j−1}.
            let sa = mcross(pool, &s, &before[j]);
            let sv = mcross(pool, &sd, &v_before);
            let beta = sadd(pool, &sa, &sv);
            let two_sd = (
                sd.0.map(|x| times(pool, Number::int(2), x)),
                sd.1.map(|x| times(pool, Number::int(2), x)),
            );
            // Rows of j's subtree (in a chain, m ≥ j); of its ancestors below; 0 elsewhere.
            let below = crate::kinematics::in_subtree(&self.parent, j);
            for m in (j..n).filter(|&m| below[m]) {
                // ∂tau_m/∂q_j = −y_m·β_j + (İ^C s − s ×* μ^C)_m·ṡ_j,
                // ∂tau_m/∂qd_j = 2 ṡ_j·y_m + s_j·(İ^C s − s ×* μ^C)_m.
                let a = sdot(pool, &w.y[m], &beta);
                let b = sdot(pool, &g2[m], &sd);
                dq[m * n + j] = pool.sub(b, a);
                let a = sdot(pool, &two_sd, &w.y[m]);
                let b = sdot(pool, &s, &g2[m]);
                dqd[m * n + j] = pool.add(a, b);
            }
            if self.parent[j].is_some() {
                // Rows m < j on j's path: s_m·Φ_j with Φ_j = s_j ×* f^C_j − I^C_j β_j + İ^C_j ṡ_j
                // + ṡ_j ×* μ^C_j, and s_m·(2 I^C_j ṡ_j + İ^C_j s_j + s_j ×* μ^C_j).
                let sf = fcross(pool, &s, &force[j]);
                let ib = w.ic[j].apply(pool, &beta);
                let rsd = w.rc[j].apply(pool, &sd);
                let sdm = fcross(pool, &sd, &w.muc[j]);
                let phi = ssub(pool, &sf, &ib);
                let phi = sadd(pool, &phi, &rsd);
                let phi = sadd(pool, &phi, &sdm);
                let isd = w.ic[j].apply(pool, &two_sd);
                let psi = sadd(pool, &isd, &w.rs[j]);
                let psi = sadd(pool, &psi, &w.sm[j]);
                let path = self.ancestors(j);
                for &m in &path[..path.len() - 1] {
                    dq[m * n + j] = sdot(pool, &w.axes[m], &phi);
                    dqd[m * n + j] = sdot(pool, &w.axes[m], &psi);
                }
            }
        }
        dq.extend(dqd);
        dq
    }
}
