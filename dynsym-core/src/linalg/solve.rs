//! Solving with symbolic matrices: the unrolled `LDLᵀ` of a symmetric matrix of expressions, the
//! inverse it gives, and the matrix–vector product, each emitted as straight-line code by the
//! catalogue's forms. Nothing here knows a robot.

use crate::expr::{ExprId, Pool};

/// Solves `D x = b` for symmetric positive definite `D` by `D = L diag(e) Lᵀ`, unrolled.
pub(crate) fn ldlt_solve(pool: &mut Pool, d: &[Vec<ExprId>], b: &[ExprId]) -> Vec<ExprId> {
    let n = d.len();
    let z = pool.zero();
    let mut l = vec![vec![z; n]; n];
    let mut e = vec![z; n];
    let mut inv_e = vec![z; n];
    for j in 0..n {
        let mut terms = vec![d[j][j]];
        for k in 0..j {
            let t = pool.mul_all(&[l[j][k], l[j][k], e[k]]);
            terms.push(pool.neg(t));
        }
        e[j] = pool.add_all(&terms);
        inv_e[j] = pool.pow(e[j], -1);
        for i in j + 1..n {
            let mut terms = vec![d[i][j]];
            for k in 0..j {
                let t = pool.mul_all(&[l[i][k], l[j][k], e[k]]);
                terms.push(pool.neg(t));
            }
            let s = pool.add_all(&terms);
            l[i][j] = pool.mul(s, inv_e[j]);
        }
    }
    // L y = b, then diag(e) Lᵀ x = y.
    let mut y = vec![z; n];
    for i in 0..n {
        let mut terms = vec![b[i]];
        for k in 0..i {
            let t = pool.mul(l[i][k], y[k]);
            terms.push(pool.neg(t));
        }
        y[i] = pool.add_all(&terms);
    }
    let mut x = vec![z; n];
    for i in (0..n).rev() {
        let mut terms = vec![pool.mul(y[i], inv_e[i])];
        for k in i + 1..n {
            let t = pool.mul(l[k][i], x[k]);
            terms.push(pool.neg(t));
        }
        x[i] = pool.add_all(&terms);
    }
    x
}

/// `d⁻¹` row-major for symmetric positive definite `d`, by [`ldlt_solve`] of the unit vectors
/// (one factorisation: its nodes are shared across the columns).
pub(crate) fn symmetric_inverse(pool: &mut Pool, d: &[Vec<ExprId>]) -> Vec<ExprId> {
    let n = d.len();
    let (zero, one) = (pool.zero(), pool.one());
    let columns: Vec<Vec<ExprId>> = (0..n)
        .map(|j| {
            let e: Vec<ExprId> = (0..n).map(|i| if i == j { one } else { zero }).collect();
            ldlt_solve(pool, d, &e)
        })
        .collect();
    // Symmetric: the upper triangle from the columns, mirrored.
    let mut out = vec![zero; n * n];
    for i in 0..n {
        for j in i..n {
            out[i * n + j] = columns[j][i];
            out[j * n + i] = columns[j][i];
        }
    }
    out
}

/// `m v` for `m` row-major `n × n`, `n` the length of `v`.
pub(crate) fn times_vector(pool: &mut Pool, m: &[ExprId], v: &[ExprId]) -> Vec<ExprId> {
    let n = v.len();
    (0..n)
        .map(|i| {
            let terms: Vec<ExprId> = (0..n).map(|k| pool.mul(m[i * n + k], v[k])).collect();
            pool.add_all(&terms)
        })
        .collect()
}
