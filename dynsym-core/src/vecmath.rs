//! Numbers in three dimensions: `f64` 3-vectors ([`Vec3`]) and 3×3 matrices ([`Mat3`]) for the
//! loaders' poses and inertias and the numeric Newton–Euler, the eigenvalues of a symmetric
//! 3×3 matrix (the loaders' physical-consistency checks), and a dense LU solve (the numeric
//! forward dynamics). Nothing here knows a robot.
//!
//! These are on the path of the derive, which every user's crate builds unoptimised, so they
//! are written here instead of taken from nalgebra (whose build, with simba's, took a quarter
//! of a clean build of a crate with one derive). Each operation sums in the order nalgebra's
//! fixed-size products do (`c_ij = (a_i0 b_0j + a_i1 b_1j) + a_i2 b_2j`, a row's dot product
//! from `+0`), so that the numbers, to the last bit, are the ones nalgebra gave.

use std::ops::{Add, AddAssign, Div, Index, IndexMut, Mul, Neg, Sub};

/// A 3-vector.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Vec3 {
    pub(crate) x: f64,
    pub(crate) y: f64,
    pub(crate) z: f64,
}

impl Vec3 {
    pub(crate) const fn new(x: f64, y: f64, z: f64) -> Vec3 {
        Vec3 { x, y, z }
    }

    pub(crate) const fn zeros() -> Vec3 {
        Vec3::new(0.0, 0.0, 0.0)
    }

    /// The unit `z` axis.
    pub(crate) const fn z() -> Vec3 {
        Vec3::new(0.0, 0.0, 1.0)
    }

    pub(crate) fn dot(&self, other: &Vec3) -> f64 {
        self.x * other.x + self.y * other.y + self.z * other.z
    }

    pub(crate) fn cross(&self, b: &Vec3) -> Vec3 {
        Vec3::new(
            self.y * b.z - self.z * b.y,
            self.z * b.x - self.x * b.z,
            self.x * b.y - self.y * b.x,
        )
    }

    pub(crate) fn norm_squared(&self) -> f64 {
        0.0 + self.dot(self)
    }

    pub(crate) fn norm(&self) -> f64 {
        self.norm_squared().sqrt()
    }

    /// `self / |self|`.
    pub(crate) fn normalize(&self) -> Vec3 {
        let n = self.norm();
        Vec3::new(self.x / n, self.y / n, self.z / n)
    }

    /// `self · otherᵀ`.
    pub(crate) fn outer(&self, other: &Vec3) -> Mat3 {
        Mat3::from_fn(|r, c| self[r] * other[c])
    }

    /// `[self]×`: the matrix of `v ↦ self × v`.
    pub(crate) fn cross_matrix(&self) -> Mat3 {
        Mat3::new(
            0.0, -self.z, self.y, self.z, 0.0, -self.x, -self.y, self.x, 0.0,
        )
    }

    fn map(self, f: impl Fn(f64) -> f64) -> Vec3 {
        Vec3::new(f(self.x), f(self.y), f(self.z))
    }

    fn zip(self, other: Vec3, f: impl Fn(f64, f64) -> f64) -> Vec3 {
        Vec3::new(f(self.x, other.x), f(self.y, other.y), f(self.z, other.z))
    }
}

impl From<[f64; 3]> for Vec3 {
    fn from(v: [f64; 3]) -> Vec3 {
        Vec3::new(v[0], v[1], v[2])
    }
}

impl From<Vec3> for [f64; 3] {
    fn from(v: Vec3) -> [f64; 3] {
        [v.x, v.y, v.z]
    }
}

impl Index<usize> for Vec3 {
    type Output = f64;
    fn index(&self, i: usize) -> &f64 {
        match i {
            0 => &self.x,
            1 => &self.y,
            2 => &self.z,
            _ => panic!("index {i} of a 3-vector"),
        }
    }
}

/// A 3×3 matrix, row-major.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Mat3(pub(crate) [[f64; 3]; 3]);

impl Mat3 {
    /// The matrix from its entries, row by row.
    #[allow(clippy::too_many_arguments)]
    pub(crate) const fn new(
        m00: f64,
        m01: f64,
        m02: f64,
        m10: f64,
        m11: f64,
        m12: f64,
        m20: f64,
        m21: f64,
        m22: f64,
    ) -> Mat3 {
        Mat3([[m00, m01, m02], [m10, m11, m12], [m20, m21, m22]])
    }

    pub(crate) const fn zeros() -> Mat3 {
        Mat3([[0.0; 3]; 3])
    }

    pub(crate) const fn identity() -> Mat3 {
        Mat3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
    }

    pub(crate) fn from_fn(f: impl Fn(usize, usize) -> f64) -> Mat3 {
        Mat3(std::array::from_fn(|r| std::array::from_fn(|c| f(r, c))))
    }

    pub(crate) fn transpose(&self) -> Mat3 {
        Mat3::from_fn(|r, c| self.0[c][r])
    }

    /// The dot product of row `a` of `self` with row `b` of `other`.
    pub(crate) fn row_dot(&self, a: usize, other: &Mat3, b: usize) -> f64 {
        let (u, v) = (&self.0[a], &other.0[b]);
        0.0 + u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
    }

    /// The largest entry's magnitude (for tests' comparisons).
    #[cfg(test)]
    pub(crate) fn max_abs(&self) -> f64 {
        self.0.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()))
    }

    fn map(self, f: impl Fn(f64) -> f64) -> Mat3 {
        Mat3::from_fn(|r, c| f(self.0[r][c]))
    }

    fn zip(self, other: Mat3, f: impl Fn(f64, f64) -> f64) -> Mat3 {
        Mat3::from_fn(|r, c| f(self.0[r][c], other.0[r][c]))
    }
}

impl Index<(usize, usize)> for Mat3 {
    type Output = f64;
    fn index(&self, (r, c): (usize, usize)) -> &f64 {
        &self.0[r][c]
    }
}

impl IndexMut<(usize, usize)> for Mat3 {
    fn index_mut(&mut self, (r, c): (usize, usize)) -> &mut f64 {
        &mut self.0[r][c]
    }
}

impl Mul<Vec3> for Mat3 {
    type Output = Vec3;
    fn mul(self, v: Vec3) -> Vec3 {
        let m = &self.0;
        let row = |r: usize| m[r][0] * v.x + m[r][1] * v.y + m[r][2] * v.z;
        Vec3::new(row(0), row(1), row(2))
    }
}

impl Mul for Mat3 {
    type Output = Mat3;
    fn mul(self, b: Mat3) -> Mat3 {
        let (a, b) = (&self.0, &b.0);
        Mat3::from_fn(|r, c| a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c])
    }
}

/// `+`, `-` and `+=` entry by entry, `·f64`, `/f64` and unary `-`, for values and references.
macro_rules! entrywise {
    ($t:ty) => {
        impl Add for $t {
            type Output = $t;
            fn add(self, o: $t) -> $t {
                self.zip(o, |a, b| a + b)
            }
        }
        impl Sub for $t {
            type Output = $t;
            fn sub(self, o: $t) -> $t {
                self.zip(o, |a, b| a - b)
            }
        }
        impl AddAssign for $t {
            fn add_assign(&mut self, o: $t) {
                *self = *self + o;
            }
        }
        impl Mul<f64> for $t {
            type Output = $t;
            fn mul(self, s: f64) -> $t {
                self.map(|a| a * s)
            }
        }
        impl Mul<f64> for &$t {
            type Output = $t;
            fn mul(self, s: f64) -> $t {
                *self * s
            }
        }
        impl Div<f64> for $t {
            type Output = $t;
            fn div(self, s: f64) -> $t {
                self.map(|a| a / s)
            }
        }
        impl Neg for $t {
            type Output = $t;
            fn neg(self) -> $t {
                self.map(|a| -a)
            }
        }
        impl Add<$t> for &$t {
            type Output = $t;
            fn add(self, o: $t) -> $t {
                *self + o
            }
        }
        impl Sub<$t> for &$t {
            type Output = $t;
            fn sub(self, o: $t) -> $t {
                *self - o
            }
        }
        impl Sub<&$t> for &$t {
            type Output = $t;
            fn sub(self, o: &$t) -> $t {
                *self - *o
            }
        }
    };
}
entrywise!(Vec3);
entrywise!(Mat3);

impl Mul<Vec3> for &Mat3 {
    type Output = Vec3;
    fn mul(self, v: Vec3) -> Vec3 {
        *self * v
    }
}

impl Mul<&Vec3> for Mat3 {
    type Output = Vec3;
    fn mul(self, v: &Vec3) -> Vec3 {
        self * *v
    }
}

impl Mul<Mat3> for &Mat3 {
    type Output = Mat3;
    fn mul(self, m: Mat3) -> Mat3 {
        *self * m
    }
}

/// The eigenvalues of the symmetric matrix `m` (its upper triangle), in no particular order, by
/// cyclic Jacobi rotations: accurate to rounding relative to the largest, which is what a
/// tolerance relative to the largest principal moment asks. Any non-finite entry gives `NaN`s.
pub(crate) fn symmetric_eigenvalues(m: &Mat3) -> [f64; 3] {
    let mut a = Mat3::from_fn(|r, c| if r <= c { m.0[r][c] } else { m.0[c][r] });
    if a.0.iter().flatten().any(|x| !x.is_finite()) {
        return [f64::NAN; 3];
    }
    // Each sweep at least squares the off-diagonal part once it is small: a handful suffice.
    for _ in 0..64 {
        let off = a.0[0][1].abs() + a.0[0][2].abs() + a.0[1][2].abs();
        let diagonal = a.0[0][0].abs() + a.0[1][1].abs() + a.0[2][2].abs();
        if off == 0.0 || off <= f64::EPSILON * 1e-3 * diagonal {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let apq = a.0[p][q];
            if apq == 0.0 {
                continue;
            }
            // The rotation that zeroes a_pq: t = tan φ, the smaller root of t² + 2θt − 1 = 0.
            let theta = (a.0[q][q] - a.0[p][p]) / (2.0 * apq);
            let t = if theta.abs() > 1e150 {
                0.5 / theta
            } else {
                theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
            };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            a.0[p][p] -= t * apq;
            a.0[q][q] += t * apq;
            a.0[p][q] = 0.0;
            a.0[q][p] = 0.0;
            let r = 3 - p - q;
            let (arp, arq) = (a.0[r][p], a.0[r][q]);
            a.0[r][p] = c * arp - s * arq;
            a.0[p][r] = a.0[r][p];
            a.0[r][q] = s * arp + c * arq;
            a.0[q][r] = a.0[r][q];
        }
    }
    [a.0[0][0], a.0[1][1], a.0[2][2]]
}

/// The solution `x` of `m x = b` for a square `m` (rows), by LU with partial pivoting, or `None`
/// where a pivot is zero. The same steps as nalgebra's `LU::solve`: the pivot is the first
/// largest magnitude, the multipliers are scaled by the pivot's reciprocal, and a zero column
/// is skipped in the factorisation and then fails the back substitution.
pub(crate) fn lu_solve(mut m: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let mut swaps = Vec::new();
    for i in 0..n {
        let mut piv = i;
        for r in i + 1..n {
            if m[r][i].abs() > m[piv][i].abs() {
                piv = r;
            }
        }
        let diag = m[piv][i];
        if diag == 0.0 {
            continue;
        }
        if piv != i {
            swaps.push((i, piv));
            m.swap(i, piv);
        }
        let inv = 1.0 / diag;
        for row in m.iter_mut().skip(i + 1) {
            row[i] *= inv;
        }
        let (above, below) = m.split_at_mut(i + 1);
        let pivot_row = &above[i];
        for k in i + 1..n {
            let p = pivot_row[k];
            for row in below.iter_mut() {
                row[k] += -p * row[i];
            }
        }
    }
    for (i, piv) in swaps {
        b.swap(i, piv);
    }
    for i in 0..n.saturating_sub(1) {
        let coeff = b[i];
        for r in i + 1..n {
            b[r] += -coeff * m[r][i];
        }
    }
    for i in (0..n).rev() {
        if m[i][i] == 0.0 {
            return None;
        }
        let coeff = b[i] / m[i][i];
        b[i] = coeff;
        for r in 0..i {
            b[r] += -coeff * m[r][i];
        }
    }
    Some(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted(mut e: [f64; 3]) -> [f64; 3] {
        e.sort_by(f64::total_cmp);
        e
    }

    #[test]
    fn eigenvalues_of_a_rotated_diagonal_matrix_are_its_diagonal() {
        let r = Mat3::new(0.36, 0.48, -0.8, -0.8, 0.6, 0.0, 0.48, 0.64, 0.6);
        let d = Mat3::new(0.3, 0.0, 0.0, 0.0, -2.0, 0.0, 0.0, 0.0, 7.5);
        let e = sorted(symmetric_eigenvalues(&(r * d * r.transpose())));
        for (x, want) in e.iter().zip([-2.0, 0.3, 7.5]) {
            assert!((x - want).abs() < 1e-14 * 7.5, "{e:?}");
        }
    }

    #[test]
    fn eigenvalues_of_degenerate_and_tiny_matrices() {
        assert_eq!(sorted(symmetric_eigenvalues(&Mat3::zeros())), [0.0; 3]);
        let e = sorted(symmetric_eigenvalues(&Mat3::identity()));
        assert_eq!(e, [1.0; 3]);
        // A point mass's rounding noise: the eigenvalues keep their scale.
        let m = Mat3::new(1e-20, 3e-21, 0.0, 3e-21, -5e-21, 0.0, 0.0, 0.0, 2e-20);
        let e = sorted(symmetric_eigenvalues(&m));
        let trace = 1e-20 - 5e-21 + 2e-20;
        assert!((e.iter().sum::<f64>() - trace).abs() < 1e-35, "{e:?}");
        assert!(e[0] < 0.0 && e[2] == 2e-20, "{e:?}");
        let nan = Mat3::new(f64::NAN, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(symmetric_eigenvalues(&nan).iter().all(|x| x.is_nan()));
    }

    #[test]
    fn lu_solves_with_pivoting_and_refuses_a_singular_matrix() {
        let m = vec![
            vec![0.0, 2.0, 1.0],
            vec![1.0, 1.0, 0.0],
            vec![3.0, 0.0, 1.0],
        ];
        let x = [1.5, -2.0, 0.25];
        let b: Vec<f64> = m
            .iter()
            .map(|row| row.iter().zip(&x).map(|(a, b)| a * b).sum())
            .collect();
        let got = lu_solve(m, b).expect("regular");
        for (g, w) in got.iter().zip(x) {
            assert!((g - w).abs() < 1e-15, "{got:?}");
        }
        let singular = vec![vec![1.0, 2.0], vec![2.0, 4.0]];
        assert_eq!(lu_solve(singular, vec![1.0, 1.0]), None);
        assert_eq!(lu_solve(vec![vec![0.0]], vec![1.0]), None);
    }

    #[test]
    fn products_sum_in_order() {
        let a = Mat3::from_fn(|r, c| (r * 3 + c) as f64 + 0.1);
        let v = Vec3::new(1.0, -2.0, 0.5);
        let av = a * v;
        assert_eq!(av.x, 0.1 * 1.0 + 1.1 * -2.0 + 2.1 * 0.5);
        let aa = a * a.transpose();
        assert_eq!(aa[(1, 2)], a.row_dot(1, &a, 2) - 0.0);
        assert_eq!(v.cross(&v), Vec3::zeros());
        assert_eq!(v.cross_matrix() * Vec3::z(), v.cross(&Vec3::z()));
    }
}
