//! Spatial vectors on compact expressions, as pairs of [`V3`]: motions, forces, rigid and
//! articulated inertias, and their changes of frame along a joint transform `(R, t)`.
//!
//! A spatial motion is `(ω, v)` (angular part, linear part at a reference point), a spatial
//! force `(n, f)` (moment about the point, force), both as pairs of [`V3`]; the pairing of a
//! motion and a force is the plain dot product of the six coordinates. With `Ω = [ω]×`,
//!
//! ```text
//! (ω, v) × (ω', v')  = (ω × ω', ω × v' + v × ω')          (motion cross product)
//! (ω, v) ×* (n, f)   = (ω × n + v × f, ω × f)              (force cross product)
//! I (ω, v)           = (K ω + h × v, m v − h × ω)          (rigid inertia m, h = m c, K)
//! ```

use super::{
    Algebra, M3, V3, congruence, cross, madd, madd_kept, mat_mul, mat_t_vec, mat_vec, mtranspose,
    skew_mul, sym_part, symadd_kept, symmetric, vadd, vadd_kept, vhalf, vmul, vsub,
};
use crate::expr::{ExprId, Pool};

const C: Algebra = Algebra::Compact;

/// A spatial vector: angular part, linear part.
pub(crate) type S6 = (V3, V3);

/// [`add_kept`] of spatial vectors.
pub(crate) fn sadd_kept(pool: &mut Pool, fresh: &S6, old: &S6) -> S6 {
    (
        vadd_kept(pool, &fresh.0, &old.0),
        vadd_kept(pool, &fresh.1, &old.1),
    )
}

pub(crate) fn sadd(pool: &mut Pool, a: &S6, b: &S6) -> S6 {
    (vadd(pool, &a.0, &b.0), vadd(pool, &a.1, &b.1))
}

pub(crate) fn ssub(pool: &mut Pool, a: &S6, b: &S6) -> S6 {
    (vsub(pool, &a.0, &b.0), vsub(pool, &a.1, &b.1))
}

pub(crate) fn shalf(pool: &mut Pool, a: &S6) -> S6 {
    (vhalf(pool, &a.0), vhalf(pool, &a.1))
}

pub(crate) fn smul(pool: &mut Pool, s: ExprId, a: &S6) -> S6 {
    (vmul(pool, s, &a.0), vmul(pool, s, &a.1))
}

/// The pairing `a · b` of six coordinates.
pub(crate) fn sdot(pool: &mut Pool, a: &S6, b: &S6) -> ExprId {
    let terms: Vec<ExprId> = (0..3)
        .flat_map(|i| [(a.0[i], b.0[i]), (a.1[i], b.1[i])])
        .map(|(x, y)| pool.mul(x, y))
        .collect();
    pool.add_all(&terms)
}

/// `v × m` of two motions.
pub(crate) fn mcross(pool: &mut Pool, v: &S6, m: &S6) -> S6 {
    let a = cross(pool, C, &v.0, &m.0);
    let b = cross(pool, C, &v.0, &m.1);
    let c = cross(pool, C, &v.1, &m.0);
    (a, vadd(pool, &b, &c))
}

/// `v ×* f` of a motion and a force.
pub(crate) fn fcross(pool: &mut Pool, v: &S6, f: &S6) -> S6 {
    let a = cross(pool, C, &v.0, &f.0);
    let b = cross(pool, C, &v.1, &f.1);
    let c = cross(pool, C, &v.0, &f.1);
    (vadd(pool, &a, &b), c)
}

/// A rigid-inertia form `(m, h, K)`: `(ω, v) ↦ (K ω + h × v, m v − h × ω)`.
#[derive(Clone, Copy)]
pub(crate) struct Rigid {
    pub(crate) m: ExprId,
    pub(crate) h: V3,
    pub(crate) k: M3,
}

impl Rigid {
    pub(crate) fn apply(&self, pool: &mut Pool, x: &S6) -> S6 {
        let kw = mat_vec(pool, C, &self.k, &x.0);
        let hv = cross(pool, C, &self.h, &x.1);
        let mv = vmul(pool, self.m, &x.1);
        let hw = cross(pool, C, &self.h, &x.0);
        (vadd(pool, &kw, &hv), vsub(pool, &mv, &hw))
    }

    /// `fresh + self`, `self` a running sum ([`add_kept`]).
    pub(crate) fn add_to(&self, pool: &mut Pool, fresh: &Rigid) -> Rigid {
        Rigid {
            m: pool.add(self.m, fresh.m),
            h: vadd_kept(pool, &fresh.h, &self.h),
            k: symadd_kept(pool, &fresh.k, &self.k),
        }
    }
}

/// A general symmetric spatial matrix `[[A, B], [Bᵀ, D]]` (an articulated inertia).
#[derive(Clone, Copy)]
pub(crate) struct Sym6 {
    pub(crate) a: M3,
    pub(crate) b: M3,
    pub(crate) d: M3,
}

impl Sym6 {
    pub(crate) fn of_rigid(pool: &mut Pool, r: &Rigid) -> Sym6 {
        let z = pool.zero();
        let [x, y, w] = r.h;
        let (nx, ny, nw) = (pool.neg(x), pool.neg(y), pool.neg(w));
        Sym6 {
            a: r.k,
            b: [[z, nw, y], [w, z, nx], [ny, x, z]],
            d: [[r.m, z, z], [z, r.m, z], [z, z, r.m]],
        }
    }

    pub(crate) fn apply(&self, pool: &mut Pool, x: &S6) -> S6 {
        let ax = mat_vec(pool, C, &self.a, &x.0);
        let bx = mat_vec(pool, C, &self.b, &x.1);
        let btx = mat_t_vec(pool, C, &self.b, &x.0);
        let dx = mat_vec(pool, C, &self.d, &x.1);
        (vadd(pool, &ax, &bx), vadd(pool, &btx, &dx))
    }

    /// `self − u wᵀ` for `u wᵀ` symmetric (`w` a multiple of `u`).
    pub(crate) fn minus_outer(&self, pool: &mut Pool, u: &S6, w: &S6) -> Sym6 {
        let (u0, u1, w0, w1) = (u.0, u.1, w.0, w.1);
        let a = symmetric(pool, |pool, i, j| {
            let p = pool.mul(u0[i], w0[j]);
            pool.sub(self.a[i][j], p)
        });
        let d = symmetric(pool, |pool, i, j| {
            let p = pool.mul(u1[i], w1[j]);
            pool.sub(self.d[i][j], p)
        });
        let b = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let p = pool.mul(u0[i], w1[j]);
                pool.sub(self.b[i][j], p)
            })
        });
        Sym6 { a, b, d }
    }

    /// `self + kept`, `kept` a running sum ([`add_kept`]).
    pub(crate) fn add_kept(&self, pool: &mut Pool, kept: &Sym6) -> Sym6 {
        Sym6 {
            a: symadd_kept(pool, &self.a, &kept.a),
            b: madd_kept(pool, &self.b, &kept.b),
            d: symadd_kept(pool, &self.d, &kept.d),
        }
    }

    /// `Xᵀ S X` for the motion transform `X` of `(R, t)` (parent to child): the matrix in the
    /// parent frame at the parent's origin.
    pub(crate) fn in_parent(&self, pool: &mut Pool, r: &M3, t: &V3) -> Sym6 {
        let a = congruence(pool, r, &self.a);
        let d = congruence(pool, r, &self.d);
        let rb = mat_mul(pool, C, r, &self.b);
        let b = mat_mul(pool, C, &rb, &mtranspose(r));
        // Shift from the child's origin by T = [t]×: A + T Bᵀ − B T − T D T, B + T D, D.
        let w = skew_mul(pool, t, &mtranspose(&b)); // T Bᵀ
        let q = skew_mul(pool, t, &d); // T D
        // (T D T)_ij = −(t × (row j of Q))_i, symmetric.
        let qt = skew_mul(pool, t, &mtranspose(&q)); // T Qᵀ = −(Q T)ᵀ
        let wsym = sym_part(pool, &w);
        let a = symmetric(pool, |pool, i, j| {
            let s = pool.add(a[i][j], wsym[i][j]);
            pool.add(s, qt[j][i])
        });
        let b = madd(pool, &b, &q);
        Sym6 { a, b, d }
    }
}

/// A motion of the parent frame in the child frame of `(R, t)`.
pub(crate) fn motion_to_child(pool: &mut Pool, r: &M3, t: &V3, m: &S6) -> S6 {
    let wt = cross(pool, C, &m.0, t);
    let v = vadd(pool, &m.1, &wt);
    (mat_t_vec(pool, C, r, &m.0), mat_t_vec(pool, C, r, &v))
}

/// A force of the child frame in the parent frame of `(R, t)`.
pub(crate) fn force_to_parent(pool: &mut Pool, r: &M3, t: &V3, f: &S6) -> S6 {
    let rn = mat_vec(pool, C, r, &f.0);
    let rf = mat_vec(pool, C, r, &f.1);
    let tf = cross(pool, C, t, &rf);
    (vadd(pool, &rn, &tf), rf)
}
