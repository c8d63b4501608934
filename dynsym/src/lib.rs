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
//! `numeric` (fold the description's parameters into the code; `Params` is then empty).
//! The derive generates `Name::DOF`, a `NameParams` struct (`Default` = the description's
//! values), the functions of [`Dynamics`] as inherent associated functions, and an impl of
//! [`Dynamics`] for writing code generic over robots. This crate has no dependencies at run time.
#![no_std]

pub use dynsym_macro::Dynamics;

/// A robot's equations of motion, `tau = D(q) qdd + C(q, qd) qd + g(q)`, with `N` degrees of
/// freedom. Implemented by `#[derive(Dynamics)]`.
pub trait Dynamics<const N: usize> {
    /// The robot's parameters (empty for a numeric description).
    type Params: Default + Copy;
    /// Degrees of freedom.
    const DOF: usize = N;
    /// The mass matrix `D(q)`, symmetric positive definite.
    fn mass_matrix(q: &[f64; N], p: &Self::Params) -> [[f64; N]; N];
    /// The Christoffel Coriolis/centrifugal matrix `C(q, qd)`.
    fn coriolis_matrix(q: &[f64; N], qd: &[f64; N], p: &Self::Params) -> [[f64; N]; N];
    /// `C(q, qd) qd`, computed directly.
    fn coriolis_torque(q: &[f64; N], qd: &[f64; N], p: &Self::Params) -> [f64; N];
    /// The gravity torques `g(q)`.
    fn gravity(q: &[f64; N], p: &Self::Params) -> [f64; N];
    /// `tau = D qdd + C qd + g`.
    fn inverse_dynamics(q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], p: &Self::Params) -> [f64; N];
    /// `qdd = D⁻¹ (tau − C qd − g)`.
    fn forward_dynamics(q: &[f64; N], qd: &[f64; N], tau: &[f64; N], p: &Self::Params) -> [f64; N];
    /// `½ qdᵀ D qd`.
    fn kinetic_energy(q: &[f64; N], qd: &[f64; N], p: &Self::Params) -> f64;
    /// `−Σ m g⃗ · r_c`.
    fn potential_energy(q: &[f64; N], p: &Self::Params) -> f64;
}
