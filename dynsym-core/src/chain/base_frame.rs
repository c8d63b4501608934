//! The joints' spatial axes and the links' inertias in the base frame at the base origin
//! ([`Chain::world_link`]), and the base-frame quantities that the Coriolis matrix and the
//! derivatives of the inverse dynamics share ([`Chain::base_dynamics`]: velocities, inertias,
//! their rates and momenta and their suffix sums).

use super::Chain;
use crate::expr::{ExprId, Number, Pool};
use crate::linalg::spatial::{Rigid, S6, fcross, mcross, sadd_kept, smul};
use crate::linalg::{
    Algebra, M3, V3, congruence, cross, dot, identity, mat_mul, mat_vec, skew_mul, symmetric,
    times, vadd, vadd_kept, vmul, zero3,
};
use crate::robot::JointKind;

const C: Algebra = Algebra::Compact;

/// What [`Chain::base_dynamics`] computes, per joint.
#[derive(Default)]
pub(super) struct BaseDynamics {
    pub(super) axes: Vec<S6>,
    pub(super) rates: Vec<S6>,
    pub(super) vel: Vec<S6>,
    pub(super) links: Vec<Rigid>,
    pub(super) mu: Vec<S6>,
    pub(super) ic: Vec<Rigid>,
    pub(super) rc: Vec<Rigid>,
    pub(super) muc: Vec<S6>,
    pub(super) y: Vec<S6>,
    pub(super) rs: Vec<S6>,
    pub(super) sm: Vec<S6>,
}

impl Chain {
    /// Joint `j`'s spatial axis and link `j`'s inertia in the base frame at the base origin,
    /// from the rotation and origin of its parent's joint frame (`frames[λ(j)]`, the base's for
    /// a body on it), whose own it appends to `frames` (called for the bodies in order).
    pub(super) fn world_link(
        &self,
        pool: &mut Pool,
        j: usize,
        frames: &mut Vec<(M3, V3)>,
    ) -> (S6, Rigid) {
        debug_assert_eq!(frames.len(), j, "the bodies in order");
        let (e, o) = match self.parent[j] {
            Some(p) => frames[p],
            None => (identity(pool), zero3(pool)),
        };
        let (r, t) = &self.transforms[j];
        let et = mat_vec(pool, C, &e, t);
        let o = vadd_kept(pool, &et, &o);
        let e = mat_mul(pool, C, &e, r);
        frames.push((e, o));
        let e = &e;
        let u = mat_vec(pool, C, e, &self.axes[j]);
        let s: S6 = match self.kinds[j] {
            JointKind::Revolute => {
                let ou = cross(pool, C, &o, &u);
                (u, ou)
            }
            JointKind::Prismatic => (zero3(pool), u),
        };
        // The link's inertia about the base origin: h' = E h, K' = E K Eᵀ about o, then
        // h_O = h' + m o, K_O = K' + (o·(h_O + h')) 1 − o h_Oᵀ − h' oᵀ.
        let m = self.mass[j];
        let hp = mat_vec(pool, C, e, &self.moment[j]);
        let kp = congruence(pool, e, &self.inertia[j]);
        let mo = vmul(pool, m, &o);
        let h = vadd(pool, &hp, &mo);
        let hh = vadd(pool, &h, &hp);
        let ohh = dot(pool, C, &o, &hh);
        let k = symmetric(pool, |pool, a, b| {
            let x = pool.mul(o[a], h[b]);
            let y = pool.mul(hp[a], o[b]);
            let mut s = pool.sub(kp[a][b], x);
            s = pool.sub(s, y);
            if a == b {
                s = pool.add(s, ohh);
            }
            s
        });
        (s, Rigid { m, h, k })
    }

    /// The base-frame quantities that the Coriolis matrix and the derivatives of the inverse
    /// dynamics share (see the module documentation): per joint its axis `s_k`, `ṡ_k = v_λ(k) ×
    /// s_k`, the link's velocity `v_k`, inertia `I_k` and momentum `μ_k`, the sums over its
    /// subtree `I^C_k`, `İ^C_k`, `μ^C_k`, and `I^C_k s_k`, `İ^C_k s_k`, `s_k ×* μ^C_k`.
    pub(super) fn base_dynamics(&self, pool: &mut Pool, qd: &[ExprId]) -> BaseDynamics {
        let n = self.axes.len();
        assert_eq!(qd.len(), n, "one velocity per joint");
        let z = pool.zero();
        let mut frames = Vec::with_capacity(n);
        let rest: S6 = (zero3(pool), zero3(pool));
        let mut w = BaseDynamics::default();
        let mut inertia_rates = Vec::with_capacity(n);
        for (j, &rate) in qd.iter().enumerate() {
            let (s, inertia) = self.world_link(pool, j, &mut frames);
            let k = inertia.k;
            let h = inertia.h;
            // The parent's velocity (the base's: at rest).
            let parent = self.parent[j].map_or(rest, |p| w.vel[p]);
            w.rates.push(mcross(pool, &parent, &s));
            let sq = smul(pool, rate, &s);
            let vel = sadd_kept(pool, &sq, &parent);
            w.axes.push(s);
            w.vel.push(vel);
            // The momentum I v, and İ = v ×* I − I v×: mass 0, first moment the linear
            // momentum, K̇ = 2 (h·v) 1 − v hᵀ − h vᵀ + Ω K + (Ω K)ᵀ.
            let mu = inertia.apply(pool, &vel);
            let (om, v) = vel;
            let wk = skew_mul(pool, &om, &k);
            let hv = dot(pool, C, &h, &v);
            let hv2 = times(pool, Number::int(2), hv);
            let kd = symmetric(pool, |pool, a, b| {
                let x = pool.mul(v[a], h[b]);
                let y = pool.mul(h[a], v[b]);
                let mut s = pool.add(wk[a][b], wk[b][a]);
                s = pool.sub(s, x);
                s = pool.sub(s, y);
                if a == b {
                    s = pool.add(s, hv2);
                }
                s
            });
            inertia_rates.push(Rigid {
                m: z,
                h: mu.1,
                k: kd,
            });
            w.links.push(inertia);
            w.mu.push(mu);
        }
        let zero = (zero3(pool), zero3(pool));
        w.ic = vec![w.links[0]; n];
        w.rc = inertia_rates.clone();
        w.muc = vec![zero; n];
        w.y = vec![zero; n];
        w.rs = vec![zero; n];
        w.sm = vec![zero; n];
        // The subtree sums, coming back: the children's (in index order; in a chain the one
        // after), then the body's own.
        let children_of = crate::kinematics::children(&self.parent);
        for k in self.backward() {
            let children = &children_of[k];
            let sum = |pool: &mut Pool, w: &BaseDynamics| -> Option<(Rigid, Rigid, S6)> {
                let mut acc: Option<(Rigid, Rigid, S6)> = None;
                for &c in children {
                    acc = Some(match acc {
                        None => (w.ic[c], w.rc[c], w.muc[c]),
                        Some((i, r, m)) => (
                            i.add_to(pool, &w.ic[c]),
                            r.add_to(pool, &w.rc[c]),
                            sadd_kept(pool, &m, &w.muc[c]),
                        ),
                    });
                }
                acc
            };
            match sum(pool, &w) {
                Some((i, r, m)) => {
                    w.ic[k] = i.add_to(pool, &w.links[k]);
                    w.rc[k] = r.add_to(pool, &inertia_rates[k]);
                    w.muc[k] = sadd_kept(pool, &w.mu[k], &m);
                }
                None => {
                    w.ic[k] = w.links[k];
                    w.muc[k] = w.mu[k];
                }
            }
            let s = &w.axes[k];
            w.y[k] = w.ic[k].apply(pool, s);
            w.rs[k] = w.rc[k].apply(pool, s);
            w.sm[k] = fcross(pool, s, &w.muc[k]);
        }
        w
    }
}
