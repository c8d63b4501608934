//! The kinetic energy `Σ_b ½ m v·v + v·(ω × h) + ½ ω·K ω` by the velocity recursion in the joint
//! frames and the potential energy `−g⃗ · Σ_b m_b c_b`, as methods of [`Chain`], `O(n)` nodes each.

use super::Chain;
use crate::expr::{ExprId, Number, Pool};
use crate::linalg::{Algebra, V3, cross, dot, mat_vec, vadd_kept, zero3};

const C: Algebra = Algebra::Compact;

impl Chain {
    /// The potential energy `−g⃗ · Σ_b m_b c_b` (`c_b` the centre of mass in the base frame),
    /// with the positions' running sums kept: `O(n)` nodes.
    pub fn potential_energy(&self, pool: &mut Pool, gravity: &V3) -> ExprId {
        let n = self.axes.len();
        let mut frames = Vec::with_capacity(n);
        let mut moment = zero3(pool);
        for j in 0..n {
            let (_, inertia) = self.world_link(pool, j, &mut frames);
            moment = vadd_kept(pool, &inertia.h, &moment);
        }
        let gh = dot(pool, C, gravity, &moment);
        pool.neg(gh)
    }

    /// The kinetic energy `½ qdᵀ D qd = Σ_b ½ m v·v + v·(ω × h) + ½ ω·K ω`, by the velocity
    /// recursion in the joint frames: `O(n)` nodes.
    ///
    /// # Panics
    ///
    /// If `qd` does not have one entry per joint.
    pub fn kinetic_energy(&self, pool: &mut Pool, qd: &[ExprId]) -> ExprId {
        let n = self.axes.len();
        assert_eq!(qd.len(), n, "one velocity per joint");
        let mut terms = Vec::with_capacity(3 * n);
        self.velocities(
            pool,
            qd,
            |_, _, _, _| {},
            |pool, j, vel| {
                let (w, v) = *vel;
                // ½ (m v·v + ω·K ω) + v·(ω × h)
                let vv = dot(pool, C, &v, &v);
                let mvv = pool.mul(self.mass[j], vv);
                let kw = mat_vec(pool, C, &self.inertia[j], &w);
                let wkw = dot(pool, C, &w, &kw);
                let quad = pool.add(mvv, wkw);
                terms.push(pool.scale(quad, Number::rational(1, 2)));
                let wh = cross(pool, C, &w, &self.moment[j]);
                terms.push(dot(pool, C, &v, &wh));
                if let Some(ia) = self.armature[j] {
                    // The rotor's ½ Ia qd².
                    let t = pool.mul_all(&[ia, qd[j], qd[j]]);
                    terms.push(pool.scale(t, Number::rational(1, 2)));
                }
            },
        );
        pool.add_all(&terms)
    }
}
