//! Linear algebra over pool expressions: 3-vectors ([`V3`]) and 3×3 matrices ([`M3`]) in
//! the expanded or the compact [`Algebra`], and, for the recursions on compact expressions, the
//! sums that keep a running sum as one term (`add_kept`) and the symmetric-matrix helpers.
//! `spatial` builds spatial vectors and inertias on them; `solve` the unrolled `LDLᵀ` solve and
//! inverse of symbolic matrices. Nothing here knows a robot.

use crate::expr::{ExprId, Number, Pool};

mod solve;
pub(crate) mod spatial;

pub(crate) use solve::{ldlt_solve, symmetric_inverse, times_vector};

const C: Algebra = Algebra::Compact;

/// A 3-vector of expressions.
pub(crate) type V3 = [ExprId; 3];
/// A 3×3 matrix of expressions, row-major.
pub(crate) type M3 = [[ExprId; 3]; 3];

/// How products are formed: expanded into sums of monomials (canonical, for the closed forms)
/// or kept as products of sums (compact, for emitted code, where every shared subexpression is
/// computed once).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub(crate) enum Algebra {
    /// Products distribute; sums are simplified with the trigonometric pair rules.
    #[default]
    Expanded,
    /// Products of sums stay products; nothing is expanded.
    Compact,
}

impl Algebra {
    /// `a · b` in this algebra.
    pub(crate) fn mul(self, pool: &mut Pool, a: ExprId, b: ExprId) -> ExprId {
        match self {
            Algebra::Expanded => pool.mul_expanded(a, b),
            Algebra::Compact => pool.mul(a, b),
        }
    }

    /// The tidy form of a sum: trigonometric pairs simplified (expanded algebra) or as is.
    pub(crate) fn tidy(self, pool: &mut Pool, x: ExprId) -> ExprId {
        match self {
            Algebra::Expanded => pool.simplify_trig(x),
            Algebra::Compact => x,
        }
    }
}

/// `a · b`.
pub(crate) fn dot(pool: &mut Pool, alg: Algebra, a: &V3, b: &V3) -> ExprId {
    let terms: Vec<ExprId> = (0..3).map(|i| alg.mul(pool, a[i], b[i])).collect();
    pool.add_all(&terms)
}

/// `a × b`.
pub(crate) fn cross(pool: &mut Pool, alg: Algebra, a: &V3, b: &V3) -> V3 {
    let mut c = |i: usize, j: usize| {
        let x = alg.mul(pool, a[i], b[j]);
        let y = alg.mul(pool, a[j], b[i]);
        pool.sub(x, y)
    };
    [c(1, 2), c(2, 0), c(0, 1)]
}

/// `a + b`.
pub(crate) fn vadd(pool: &mut Pool, a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| pool.add(a[i], b[i]))
}

/// `s · a` for an expression `s`.
pub(crate) fn vscale(pool: &mut Pool, alg: Algebra, s: ExprId, a: &V3) -> V3 {
    std::array::from_fn(|i| alg.mul(pool, s, a[i]))
}

/// `M v`.
pub(crate) fn mat_vec(pool: &mut Pool, alg: Algebra, m: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| dot(pool, alg, &m[i], v))
}

/// `Mᵀ v`.
pub(crate) fn mat_t_vec(pool: &mut Pool, alg: Algebra, m: &M3, v: &V3) -> V3 {
    let mt = transpose(m);
    mat_vec(pool, alg, &mt, v)
}

/// `Mᵀ`.
pub(crate) fn transpose(m: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i]))
}

/// `A B`.
pub(crate) fn mat_mul(pool: &mut Pool, alg: Algebra, a: &M3, b: &M3) -> M3 {
    let bt = transpose(b);
    std::array::from_fn(|i| std::array::from_fn(|j| dot(pool, alg, &a[i], &bt[j])))
}

/// The identity matrix.
pub(crate) fn identity(pool: &Pool) -> M3 {
    let (z, o) = (pool.zero(), pool.one());
    [[o, z, z], [z, o, z], [z, z, o]]
}

pub(crate) fn zero3(pool: &Pool) -> V3 {
    let z = pool.zero();
    [z, z, z]
}

/// `fresh + old`, with a sum `old` kept as one term rather than flattened into the result: a
/// recursion's running sums (velocities, suffix sums of inertias) then cost `O(1)` per step
/// instead of growing by one term per joint. (Flattening only short sums was measured too: it
/// is cheaper on some robots and dearer on others, by a few percent.)
pub(crate) fn add_kept(pool: &mut Pool, fresh: ExprId, old: ExprId) -> ExprId {
    let minus_one = pool.int(-1);
    let negated = pool.mul(minus_one, old); // a sum of one term, `(old, −1)`
    pool.sub(fresh, negated)
}

/// [`add_kept`] by entries.
pub(crate) fn vadd_kept(pool: &mut Pool, fresh: &V3, old: &V3) -> V3 {
    std::array::from_fn(|i| add_kept(pool, fresh[i], old[i]))
}

/// [`add_kept`] of matrices.
pub(crate) fn madd_kept(pool: &mut Pool, fresh: &M3, old: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| add_kept(pool, fresh[i][j], old[i][j])))
}

/// [`add_kept`] of symmetric matrices.
pub(crate) fn symadd_kept(pool: &mut Pool, fresh: &M3, old: &M3) -> M3 {
    symmetric(pool, |pool, i, j| add_kept(pool, fresh[i][j], old[i][j]))
}

pub(crate) fn vsub(pool: &mut Pool, a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| pool.sub(a[i], b[i]))
}

pub(crate) fn vneg(pool: &mut Pool, a: &V3) -> V3 {
    a.map(|x| pool.neg(x))
}

pub(crate) fn vmul(pool: &mut Pool, s: ExprId, a: &V3) -> V3 {
    a.map(|x| pool.mul(s, x))
}

/// `c x` as one multiplication: a sum `x` is kept as one term (`Pool::scale` would multiply
/// each of its terms).
pub(crate) fn times(pool: &mut Pool, c: Number, x: ExprId) -> ExprId {
    let c = pool.num(c);
    pool.mul(c, x)
}

pub(crate) fn vhalf(pool: &mut Pool, a: &V3) -> V3 {
    a.map(|x| times(pool, Number::rational(1, 2), x))
}

/// A symmetric matrix from its entries `i ≤ j` (each built once, mirrored).
pub(crate) fn symmetric(
    pool: &mut Pool,
    mut f: impl FnMut(&mut Pool, usize, usize) -> ExprId,
) -> M3 {
    const UPPER: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
    let entries = UPPER.map(|(i, j)| f(pool, i, j));
    let at = |i: usize, j: usize| {
        let key = (i.min(j), i.max(j));
        entries[UPPER
            .iter()
            .position(|u| *u == key)
            .expect("an upper entry")]
    };
    std::array::from_fn(|i| std::array::from_fn(|j| at(i, j)))
}

/// `E S Eᵀ` for symmetric `S`.
pub(crate) fn congruence(pool: &mut Pool, e: &M3, s: &M3) -> M3 {
    let se: [V3; 3] = std::array::from_fn(|j| mat_vec(pool, C, s, &e[j])); // S (row j of E)
    symmetric(pool, |pool, i, j| dot(pool, C, &e[i], &se[j]))
}

/// `M + Mᵀ`, symmetric.
pub(crate) fn sym_part(pool: &mut Pool, m: &M3) -> M3 {
    symmetric(pool, |pool, i, j| pool.add(m[i][j], m[j][i]))
}

pub(crate) fn madd(pool: &mut Pool, a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| pool.add(a[i][j], b[i][j])))
}

pub(crate) fn mtranspose(m: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i]))
}

/// `[t]× M`, column by column.
pub(crate) fn skew_mul(pool: &mut Pool, t: &V3, m: &M3) -> M3 {
    let cols: [V3; 3] = std::array::from_fn(|j| {
        let col = [m[0][j], m[1][j], m[2][j]];
        cross(pool, C, t, &col)
    });
    std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn add_kept_keeps_the_running_sum_as_one_term() {
        use crate::expr::{Node, Tape};
        let mut pool = Pool::new();
        let xs: Vec<ExprId> = (0..5).map(|i| pool.var(&format!("x{i}"))).collect();
        let old = pool.add_all(&xs);
        let y = pool.var("y");
        let two = pool.int(2);
        let fresh = pool.mul(two, y);
        let kept = add_kept(&mut pool, fresh, old);
        match pool.node(kept) {
            Node::Add(k, ts) => assert!(pool.number(*k).is_zero() && ts.len() == 2, "{ts:?}"),
            other => panic!("{other:?}"),
        }
        let values: Vec<f64> = (0..pool.symbol_count()).map(|i| i as f64 + 1.0).collect();
        let plain = pool.add(fresh, old);
        let got = Tape::new(&pool, &[kept, plain]).eval(&values);
        assert_eq!(got[0], got[1]);
        // Nothing to keep: a plain sum.
        let z = pool.zero();
        assert_eq!(add_kept(&mut pool, fresh, z), fresh);
        assert_eq!(add_kept(&mut pool, z, old), old);
    }

    #[test]
    fn skew_mul_is_the_cross_product_by_columns() {
        let mut pool = Pool::new();
        let t = [pool.int(1), pool.int(2), pool.int(3)];
        let m: M3 = std::array::from_fn(|i| std::array::from_fn(|j| pool.int((3 * i + j) as i64)));
        let got = skew_mul(&mut pool, &t, &m);
        for j in 0..3 {
            let col = [m[0][j], m[1][j], m[2][j]];
            let want = cross(&mut pool, C, &t, &col);
            for i in 0..3 {
                assert_eq!(got[i][j], want[i]);
            }
        }
    }
}
