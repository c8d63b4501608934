//! The dynamics are linear in the inertial parameters: `tau = Y(q, qd, qdd) π`. Per link `j`
//! the ten *standard parameters*, in Pinocchio's order, are
//!
//! ```text
//! π_j = (m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz)
//! ```
//!
//! the mass, the first moment and the inertia tensor about the link frame's origin, all in the
//! link frame's axes (`Ixy` the tensor's entry, `−∫xy dm`). The regressor `Y` is `∂tau/∂π` of
//! the symbolic Newton–Euler ([`Chain::inverse_dynamics`]) run with the standard parameters as
//! symbols, moved into the joint frames linearly (so `tau` stays linear in them and each
//! derivative is free of them); [`standard_values`] gives the description's `π`.

use crate::expr::{ExprId, Pool, Symbol};
use crate::kinematics::{Algebra, Lowered, M3, V3, dot, mat_mul, mat_vec, transpose, vadd};
use crate::newton_euler::Chain;

/// The names of a link's standard parameters, in order (suffixed with the 1-based link index
/// in the generated documentation: `m1`, `mx1`, …).
pub const STANDARD_NAMES: [&str; 10] = [
    "m", "mx", "my", "mz", "ixx", "ixy", "iyy", "ixz", "iyz", "izz",
];

/// The standard parameters of one link in [`STANDARD_NAMES`]' order, from its mass `m`, first
/// moment `h` and inertia `k` about the link frame's origin.
fn ordered(m: ExprId, h: &V3, k: &M3) -> [ExprId; 10] {
    [
        m, h[0], h[1], h[2], k[0][0], k[0][1], k[1][1], k[0][2], k[1][2], k[2][2],
    ]
}

/// The description's standard parameters, link by link ([`STANDARD_NAMES`]' order): `m`,
/// `m c` and `I_c + m (|c|² 1 − c cᵀ)` in the link frame.
pub fn standard_values(pool: &mut Pool, low: &Lowered) -> Vec<ExprId> {
    let e = Algebra::Expanded;
    let mut out = Vec::with_capacity(10 * low.dof);
    for j in 0..low.dof {
        let m = low.mass[j];
        let c = low.com[j];
        let h: V3 = std::array::from_fn(|r| pool.mul_expanded(m, c[r]));
        let cc = dot(pool, e, &c, &c);
        let k: M3 = std::array::from_fn(|r| {
            std::array::from_fn(|s| {
                let ccrs = pool.mul_expanded(c[r], c[s]);
                let mut pt = pool.neg(ccrs);
                if r == s {
                    pt = pool.add(pt, cc);
                }
                let mpt = pool.mul_expanded(m, pt);
                pool.add(low.inertia[j][r][s], mpt)
            })
        });
        out.extend(ordered(m, &h, &k));
    }
    out
}

/// `chain` with its inertial data replaced by the standard parameters as fresh symbols
/// (`pi{j}_{name}`, one per link and parameter, returned in [`STANDARD_NAMES`]' order), moved
/// from the link frames into the joint frames: with `x_J = R x_L + t`,
///
/// ```text
/// h_J = R h + m t,    K_J = R K Rᵀ + 2 (t·h') 1 − t h'ᵀ − h' tᵀ + m (|t|² 1 − t tᵀ),  h' = R h
/// ```
///
/// (the inertia about the joint frame's origin, `∫ (|r|² 1 − r rᵀ) dm` with `r = t + r'`).
pub fn standard_chain(pool: &mut Pool, chain: &Chain) -> (Chain, Vec<Symbol>) {
    let e = Algebra::Expanded;
    let mut out = chain.clone();
    let mut symbols = Vec::with_capacity(10 * chain.mass.len());
    for j in 0..chain.mass.len() {
        let s: Vec<Symbol> = STANDARD_NAMES
            .iter()
            .map(|name| pool.symbol(&format!("pi{}_{name}", j + 1)))
            .collect();
        let v: Vec<ExprId> = s.iter().map(|s| pool.sym(*s)).collect();
        symbols.extend(&s);
        let m = v[0];
        let h = [v[1], v[2], v[3]];
        let k: M3 = [[v[4], v[5], v[7]], [v[5], v[6], v[8]], [v[7], v[8], v[9]]];
        let (r, t) = chain.links[j];
        let hp = mat_vec(pool, e, &r, &h);
        let mt: V3 = std::array::from_fn(|a| pool.mul_expanded(m, t[a]));
        let h_joint = vadd(pool, &hp, &mt);
        let rk = mat_mul(pool, e, &r, &k);
        let k_rot = mat_mul(pool, e, &rk, &transpose(&r));
        let th = dot(pool, e, &t, &hp);
        let tt = dot(pool, e, &t, &t);
        let k_joint: M3 = std::array::from_fn(|a| {
            std::array::from_fn(|b| {
                let mut terms = vec![k_rot[a][b]];
                let x = pool.mul_expanded(t[a], hp[b]);
                terms.push(pool.neg(x));
                let y = pool.mul_expanded(hp[a], t[b]);
                terms.push(pool.neg(y));
                let ttab = pool.mul_expanded(t[a], t[b]);
                let mut shift = pool.neg(ttab);
                if a == b {
                    let two_th = pool.scale(th, crate::expr::Number::int(2));
                    terms.push(two_th);
                    shift = pool.add(shift, tt);
                }
                terms.push(pool.mul_expanded(m, shift));
                pool.add_all(&terms)
            })
        });
        out.mass[j] = m;
        out.moment[j] = h_joint;
        out.inertia[j] = k_joint;
    }
    (out, symbols)
}

/// `Y = ∂tau/∂π`, `n × 10n` row-major, of the Newton–Euler at `qd`, `qdd` and gravity `g`
/// over the standard-parameter chain of [`standard_chain`].
pub fn regressor(
    pool: &mut Pool,
    chain: &Chain,
    symbols: &[Symbol],
    qd: &[ExprId],
    qdd: &[ExprId],
    gravity: &V3,
) -> Vec<ExprId> {
    let tau = chain.inverse_dynamics(pool, qd, qdd, gravity);
    let mut y = Vec::with_capacity(tau.len() * symbols.len());
    for t in &tau {
        for s in symbols {
            y.push(pool.diff(*t, *s));
        }
    }
    y
}
