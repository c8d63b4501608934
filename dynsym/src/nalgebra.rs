//! The results as nalgebra types (feature `nalgebra`).
//!
//! The generated functions return matrices row-major, `m[i][j]` being row `i`, column `j`;
//! nalgebra stores them column-major, and `SMatrix::from([[f64; N]; N])` reads the outer index as
//! the column, so converting with it transposes (silently for the symmetric `D`, wrongly for
//! `C`). [`matrix`] keeps rows as rows.
//!
//! ```
//! use dynsym::nalgebra::{MassMatrixNalgebra, matrix, vector};
//!
//! #[derive(dynsym::Dynamics)]
//! #[dynsym(path = "../robots/puma560.yaml", numeric)]
//! struct Puma;
//!
//! let (q, qd, p) = ([0.1, -0.4, 0.7, 0.2, -0.3, 0.5], [0.9, 0.1, -0.6, 0.4, 0.3, -0.2], PumaParams::default());
//! let c = Puma::coriolis_matrix(&q, &qd, &p);
//! assert_eq!(matrix(c)[(1, 0)], c[1][0]); // row 1, column 0
//! let tau = matrix(c) * vector(qd); // C qd
//! let direct = Puma::coriolis_torque(&q, &qd, &p);
//! assert!((0..6).all(|i| (tau[i] - direct[i]).abs() < 1e-12));
//! let d = Puma::mass_matrix_na(&vector(q), &p);
//! assert_eq!(d, matrix(Puma::mass_matrix(&q, &p)));
//! ```

use crate::{Dynamics, Kinematics, Model};
pub use ::nalgebra::{SMatrix, SVector};

/// A row-major `[[f64; N]; N]` (as the generated functions return) as an `SMatrix`:
/// `matrix(m)[(i, j)] == m[i][j]`.
#[must_use]
pub fn matrix<const N: usize>(m: [[f64; N]; N]) -> SMatrix<f64, N, N> {
    SMatrix::from_fn(|i, j| m[i][j])
}

/// A row-major `[[f64; C]; R]` (a Jacobian, a pose) as an `SMatrix<f64, R, C>`:
/// `rows(m)[(i, j)] == m[i][j]`.
#[must_use]
pub fn rows<const R: usize, const C: usize>(m: [[f64; C]; R]) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| m[i][j])
}

/// An array as a column vector.
#[must_use]
pub fn vector<const N: usize>(v: [f64; N]) -> SVector<f64, N> {
    SVector::from(v)
}

/// A column vector as an array (the generated functions' arguments).
#[must_use]
pub fn array<const N: usize>(v: &SVector<f64, N>) -> [f64; N] {
    core::array::from_fn(|i| v[i])
}

/// The results of `N`-sized functions as nalgebra types, one conversion per result shape of
/// the table of functions.
fn scalar(x: f64) -> f64 {
    x
}

#[allow(clippy::type_complexity)]
fn matrix_vector<const N: usize>(
    (d, h): ([[f64; N]; N], [f64; N]),
) -> (SMatrix<f64, N, N>, SVector<f64, N>) {
    (matrix(d), vector(h))
}

#[allow(clippy::type_complexity)]
fn matrix_pair<const N: usize>(
    (a, b): ([[f64; N]; N], [[f64; N]; N]),
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    (matrix(a), matrix(b))
}

#[allow(clippy::type_complexity)]
fn matrix_triple<const N: usize>(
    (a, b, c): ([[f64; N]; N], [[f64; N]; N], [[f64; N]; N]),
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    (matrix(a), matrix(b), matrix(c))
}

fn each_rows<const K: usize, const R: usize, const C: usize>(
    m: [[[f64; C]; R]; K],
) -> [SMatrix<f64, R, C>; K] {
    m.map(rows)
}

/// One extension trait per function of the table whose result `N` sizes (`R::gravity_na(&q, &p)`
/// for `R: Gravity<N>`, so that a derive of some functions has theirs), each implemented for
/// every robot with the function's trait; the rows without a `nalgebra` clause (the
/// identification functions, sized by their parameters) are skipped.
macro_rules! define_nalgebra {
    () => {};
    (
        $(#[doc = $trait_doc:literal])*
        $group:ident $trait_name:ident { $($associated:tt)* }
        nalgebra $na_trait:ident::$f_na:ident -> $na_ret:ty = $convert:ident;
        $(#[doc = $doc:literal])*
        fn $f:ident($($arg:ident: $arg_type:tt),*) -> $ret:tt;
        $($rest:tt)*
    ) => {
        #[doc = concat!(
            "[`crate::", stringify!($trait_name), "`] with nalgebra arguments and results."
        )]
        pub trait $na_trait<const N: usize>: crate::$trait_name<N> {
            #[doc = concat!(
                "[`crate::", stringify!($trait_name), "::", stringify!($f),
                "`] of column vectors, rows kept as rows."
            )]
            #[must_use]
            #[allow(clippy::type_complexity)]
            fn $f_na($($arg: &SVector<f64, N>,)* p: &<Self as Model<N>>::Params) -> $na_ret {
                $convert(Self::$f($(&array($arg),)* p))
            }
        }

        impl<T: crate::$trait_name<N>, const N: usize> $na_trait<N> for T {}

        define_nalgebra! { $($rest)* }
    };
    (
        $(#[doc = $trait_doc:literal])*
        $group:ident $trait_name:ident { $($associated:tt)* }
        $(#[doc = $doc:literal])*
        fn $f:ident($($arg:ident: $arg_type:tt),*) -> $ret:tt;
        $($rest:tt)*
    ) => {
        define_nalgebra! { $($rest)* }
    };
}

with_functions!(define_nalgebra);

/// Every dynamics function's extension trait ([`Dynamics`]'s): a bound for code that calls
/// several (`R: DynamicsNalgebra<N>`). Calling them on a robot type needs the functions' own
/// traits in scope (`use dynsym::nalgebra::*`).
pub trait DynamicsNalgebra<const N: usize>:
    Dynamics<N>
    + MassMatrixNalgebra<N>
    + CoriolisMatrixNalgebra<N>
    + CoriolisTorqueNalgebra<N>
    + GravityNalgebra<N>
    + NonlinearEffectsNalgebra<N>
    + DynamicsTermsNalgebra<N>
    + InverseDynamicsNalgebra<N>
    + ForwardDynamicsNalgebra<N>
    + KineticEnergyNalgebra<N>
    + PotentialEnergyNalgebra<N>
{
}

impl<T: Dynamics<N>, const N: usize> DynamicsNalgebra<N> for T {}

/// Every kinematics function's extension trait ([`Kinematics`]'s), as [`DynamicsNalgebra`]:
/// `R::jacobian_na(&q, &p) * qd` is the frame's twist.
pub trait KinematicsNalgebra<const N: usize>:
    Kinematics<N>
    + LinkPosesNalgebra<N>
    + LinkOriginJacobiansNalgebra<N>
    + FramePoseNalgebra<N>
    + JacobianNalgebra<N>
    + JacobianDotQdNalgebra<N>
{
}

impl<T: Kinematics<N>, const N: usize> KinematicsNalgebra<N> for T {}
