//! Closed-form robot dynamics as generated Rust.
//!
//! `#[derive(Dynamics)]` reads a robot description at compile time and generates its equations
//! of motion as flattened, branch-free, allocation-free functions:
//!
//! ```ignore
//! use dynsym::Dynamics;
//!
//! #[derive(Dynamics)]
//! #[dynsym(path = "robots/planar_rr.yaml")]
//! struct PlanarRr;
//!
//! let p = PlanarRrParams::default();          // the description's parameters
//! let d = PlanarRr::mass_matrix(&[0.1, 0.2], &p);
//! ```
//!
//! The path is resolved against the crate's `CARGO_MANIFEST_DIR` and the file is included, so
//! Cargo rebuilds when it changes. Options of the attribute: `path = "…"` (required),
//! `numeric` (fold the description's parameters into the code; `Params` is then empty),
//! `functions = "gravity, mass_matrix"` (generate only these; default all), and for a URDF
//! `tip = "LINK"`, `lock = "JOINT=VALUE"` (repeatable) and `lenient_inertia`.
//!
//! The derive generates `Name::DOF`, a `NameParams` struct (`Default` = the description's
//! values), each generated function as an inherent associated function, and impls of [`Model`]
//! and of each function's trait ([`MassMatrix`], [`Gravity`], …) for writing code generic over
//! robots. A robot with every function implements [`Dynamics`], the union of them all.
//!
//! Matrices are returned row-major as `[[f64; N]; N]`: `m[i][j]` is row `i`, column `j`. (Beware
//! `nalgebra::SMatrix::from(m)`, which reads the array column-major and so gives the transpose:
//! use `dynsym::nalgebra::matrix`, with the `nalgebra` feature.)
//!
//! # Features
//!
//! - `std` (default): the generated code's `sin` and `cos` are std's.
//! - `libm`: they are the `libm` crate's, so the derive works in a `#![no_std]` crate
//!   (`default-features = false, features = ["libm"]`). With both, `libm` is used.
//! - `nalgebra`: the module `dynsym::nalgebra`, conversions of the results to `SVector` and
//!   `SMatrix` and the extension trait `DynamicsNalgebra`.
//!
//! Without features the crate has no dependencies at run time.
#![no_std]

#[cfg(all(feature = "std", not(feature = "libm")))]
extern crate std;

pub use dynsym_macro::Dynamics;

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "dynsym needs the feature `std` (default) or `libm` for the sine and cosine of the generated code"
);

/// The sine and cosine that the derive's code calls: `libm`'s with the `libm` feature, else
/// std's.
pub mod math {
    /// `(sin x, cos x)`.
    #[cfg(feature = "libm")]
    #[inline(always)]
    #[must_use]
    pub fn sin_cos(x: f64) -> (f64, f64) {
        libm::sincos(x)
    }

    /// `(sin x, cos x)`.
    #[cfg(all(feature = "std", not(feature = "libm")))]
    #[inline(always)]
    #[must_use]
    pub fn sin_cos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }

    /// `sin x`.
    #[cfg(feature = "libm")]
    #[inline(always)]
    #[must_use]
    pub fn sin(x: f64) -> f64 {
        libm::sin(x)
    }

    /// `sin x`.
    #[cfg(all(feature = "std", not(feature = "libm")))]
    #[inline(always)]
    #[must_use]
    pub fn sin(x: f64) -> f64 {
        x.sin()
    }

    /// `cos x`.
    #[cfg(feature = "libm")]
    #[inline(always)]
    #[must_use]
    pub fn cos(x: f64) -> f64 {
        libm::cos(x)
    }

    /// `cos x`.
    #[cfg(all(feature = "std", not(feature = "libm")))]
    #[inline(always)]
    #[must_use]
    pub fn cos(x: f64) -> f64 {
        x.cos()
    }
}

#[cfg(feature = "nalgebra")]
pub mod nalgebra;

/// A robot with `N` degrees of freedom and its parameters. Implemented by
/// `#[derive(Dynamics)]`; each generated function has a trait of its own, so that code generic
/// over robots asks for just what it calls (`R: Gravity<N>` for gravity compensation).
pub trait Model<const N: usize> {
    /// The robot's parameters (empty for a numeric description).
    type Params: Default + Copy;
    /// Degrees of freedom.
    const DOF: usize = N;
}

/// The mass matrix.
pub trait MassMatrix<const N: usize>: Model<N> {
    /// The mass matrix `D(q)`, symmetric positive definite; row-major: `m[i][j]` is row `i`,
    /// column `j`.
    fn mass_matrix(q: &[f64; N], p: &Self::Params) -> [[f64; N]; N];
}

/// The Coriolis/centrifugal matrix.
pub trait CoriolisMatrix<const N: usize>: Model<N> {
    /// The Christoffel Coriolis/centrifugal matrix `C(q, qd)`, not symmetric; row-major:
    /// `m[i][j]` is row `i`, column `j`, so `(C qd)[i] = Σ_j m[i][j] qd[j]`.
    fn coriolis_matrix(q: &[f64; N], qd: &[f64; N], p: &Self::Params) -> [[f64; N]; N];
}

/// The Coriolis and centrifugal torques.
pub trait CoriolisTorque<const N: usize>: Model<N> {
    /// `C(q, qd) qd`, computed directly.
    fn coriolis_torque(q: &[f64; N], qd: &[f64; N], p: &Self::Params) -> [f64; N];
}

/// The gravity torques.
pub trait Gravity<const N: usize>: Model<N> {
    /// The gravity torques `g(q)`.
    fn gravity(q: &[f64; N], p: &Self::Params) -> [f64; N];
}

/// The bias torques of a computed-torque loop.
pub trait NonlinearEffects<const N: usize>: Model<N> {
    /// `C(q, qd) qd + g(q)` in one call.
    fn nonlinear_effects(q: &[f64; N], qd: &[f64; N], p: &Self::Params) -> [f64; N];
}

/// Inverse dynamics.
pub trait InverseDynamics<const N: usize>: Model<N> {
    /// `tau = D qdd + C qd + g`.
    fn inverse_dynamics(q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], p: &Self::Params) -> [f64; N];
}

/// Forward dynamics.
pub trait ForwardDynamics<const N: usize>: Model<N> {
    /// `qdd = D⁻¹ (tau − C qd − g)`.
    fn forward_dynamics(q: &[f64; N], qd: &[f64; N], tau: &[f64; N], p: &Self::Params) -> [f64; N];
}

/// The kinetic energy.
pub trait KineticEnergy<const N: usize>: Model<N> {
    /// `½ qdᵀ D qd`.
    fn kinetic_energy(q: &[f64; N], qd: &[f64; N], p: &Self::Params) -> f64;
}

/// The potential energy.
pub trait PotentialEnergy<const N: usize>: Model<N> {
    /// `−Σ m g⃗ · r_c`.
    fn potential_energy(q: &[f64; N], p: &Self::Params) -> f64;
}

/// A robot's equations of motion, `tau = D(q) qdd + C(q, qd) qd + g(q)`: every generated
/// function. Implemented for every type that implements all of their traits (a derive without
/// `functions = "…"`).
pub trait Dynamics<const N: usize>:
    MassMatrix<N>
    + CoriolisMatrix<N>
    + CoriolisTorque<N>
    + Gravity<N>
    + NonlinearEffects<N>
    + InverseDynamics<N>
    + ForwardDynamics<N>
    + KineticEnergy<N>
    + PotentialEnergy<N>
{
}

impl<T, const N: usize> Dynamics<N> for T where
    T: MassMatrix<N>
        + CoriolisMatrix<N>
        + CoriolisTorque<N>
        + Gravity<N>
        + NonlinearEffects<N>
        + InverseDynamics<N>
        + ForwardDynamics<N>
        + KineticEnergy<N>
        + PotentialEnergy<N>
{
}
