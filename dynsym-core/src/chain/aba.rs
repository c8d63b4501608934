//! Forward dynamics by Featherstone's articulated-body algorithm in the joint frames, gravity as
//! the base acceleration `−g⃗`, as a method of [`Chain`] ([`Chain::forward_dynamics`]): `O(n)`
//! nodes, one division per joint.

use super::Chain;
use crate::expr::{ExprId, Pool};
use crate::linalg::spatial::{
    S6, Sym6, fcross, force_to_parent, mcross, motion_to_child, sadd, sadd_kept, sdot, smul,
};
use crate::linalg::{V3, vneg, zero3};

impl Chain {
    /// Forward dynamics `qdd = D⁻¹ (tau − C qd − g)` by the articulated-body algorithm, in
    /// `O(n)` nodes with one division per joint. Pass [`Pool::zero`] for velocities, torques
    /// or gravity that are zero.
    ///
    /// # Panics
    ///
    /// If `qd` or `tau` does not have one entry per joint.
    pub fn forward_dynamics(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        tau: &[ExprId],
        gravity: &V3,
    ) -> Vec<ExprId> {
        let n = self.axes.len();
        assert_eq!(qd.len(), n, "one velocity per joint");
        assert_eq!(tau.len(), n, "one torque per joint");
        let zero: S6 = (zero3(pool), zero3(pool));
        // Velocities, bias accelerations c = v × s qd, articulated inertias and bias forces.
        let mut bias_acc = Vec::with_capacity(n);
        let mut inertia = Vec::with_capacity(n);
        let mut bias = Vec::with_capacity(n);
        self.velocities(
            pool,
            qd,
            |pool, _, v, sq| bias_acc.push(mcross(pool, v, sq)),
            |pool, j, vel| {
                let rigid = self.local_inertia(j);
                let iv = rigid.apply(pool, vel);
                bias.push(fcross(pool, vel, &iv));
                inertia.push(Sym6::of_rigid(pool, &rigid));
            },
        );
        let mut us = vec![zero; n];
        let mut inv_d = vec![pool.zero(); n];
        let mut u = vec![pool.zero(); n];
        for j in self.backward() {
            let s = self.local_axis(pool, j);
            let uj = inertia[j].apply(pool, &s);
            let mut d = sdot(pool, &s, &uj);
            if let Some(ia) = self.armature[j] {
                d = pool.add(d, ia);
            }
            let sp = sdot(pool, &s, &bias[j]);
            u[j] = pool.sub(tau[j], sp);
            inv_d[j] = pool.pow(d, -1);
            us[j] = uj;
            if let Some(p) = self.parent[j] {
                let w = smul(pool, inv_d[j], &uj);
                let ia = inertia[j].minus_outer(pool, &uj, &w);
                let ic = ia.apply(pool, &bias_acc[j]);
                let uu = smul(pool, u[j], &w);
                let pa = sadd(pool, &bias[j], &ic);
                let pa = sadd(pool, &pa, &uu);
                let (r, t) = &self.transforms[j];
                let ip = ia.in_parent(pool, r, t);
                inertia[p] = inertia[p].add_kept(pool, &ip);
                let pp = force_to_parent(pool, r, t, &pa);
                bias[p] = sadd_kept(pool, &bias[p], &pp);
            }
        }
        let base: S6 = (zero3(pool), vneg(pool, gravity));
        let mut acc: Vec<S6> = Vec::with_capacity(n);
        let mut qdd = Vec::with_capacity(n);
        for j in self.forward() {
            let (r, t) = &self.transforms[j];
            let from = self.parent[j].map_or(base, |p| acc[p]);
            let a = motion_to_child(pool, r, t, &from);
            let a = sadd_kept(pool, &bias_acc[j], &a);
            let ua = sdot(pool, &us[j], &a);
            let x = pool.sub(u[j], ua);
            let x = pool.mul(x, inv_d[j]);
            let s = self.local_axis(pool, j);
            let sx = smul(pool, x, &s);
            acc.push(sadd_kept(pool, &sx, &a));
            qdd.push(x);
        }
        qdd
    }
}
