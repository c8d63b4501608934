//! Closed-form robot dynamics as generated Rust.
//!
//! `#[derive(Dynamics)]` reads a robot description at compile time and generates its equations
//! of motion as flattened, branch-free, allocation-free functions:
//!
//! ```
//! use dynsym::Dynamics;
//!
//! #[derive(Dynamics)]
//! #[dynsym(path = "../robots/planar_rr.yaml")] // here, from dynsym's own folder
//! struct PlanarRr;
//!
//! let p = PlanarRrParams::default();          // the description's parameters
//! let d = PlanarRr::mass_matrix(&[0.1, 0.2], &p);
//! assert_eq!(d[0][1], d[1][0]);
//! ```
//!
//! The path is resolved against the crate's `CARGO_MANIFEST_DIR` (in your crate, as
//! `"robots/planar_rr.yaml"` for a `robots/` beside its `Cargo.toml`; this example runs in the
//! `dynsym` repository's `dynsym/` folder) and the file is included, so Cargo rebuilds when it
//! changes. The guide is `docs/derive.md` of the repository. Options of the attribute: `path = "…"` (required),
//! `numeric` (fold the description's parameters into the code; `Params` is then empty),
//! `functions = "gravity, mass_matrix"` (generate only these; default all), `frame = "LINK"` and
//! `frame_point = "X, Y, Z"` (the frame of [`FramePose`], [`Jacobian`] and [`JacobianDotQd`]:
//! default the last link's origin), `snap_angles` (take every angle within 1e-5 rad of a
//! multiple of π/2 as that multiple, a model that differs from the file but smaller code;
//! `snap_angles = 1e-4` for another tolerance; without it the file's angles are the model, but
//! for decimals of π/2 within 1e-9 rad such as `1.57079632679`, and the generated `DOF`'s docs
//! say which angles it would snap and what that would save), `exact_angles` (every angle bit
//! for bit, even those decimals), `symbolic_inertia` (every inertial field
//! that is a number a parameter of `NameParamValues`: `m{i}`, `cx{i}` … `iyz{i}` per link `i`;
//! `symbolic_inertia = "LINK, …"` for those links only, a payload), `trig = "std"`, and for a
//! URDF `tip = "LINK"`, `lock = "JOINT=VALUE"` (repeatable) and `lenient_inertia`.
//!
//! The derive generates `Name::DOF`, a `NameParams` struct (`Default` = the description's
//! values; with symbolic parameters built from the public fields of `NameParamValues` by
//! `NameParams::new`, which computes once what the functions would otherwise recompute from the
//! parameters on every call, and changed with `update`), each generated function as an
//! inherent associated function, and impls of [`Model`]
//! and of each function's trait ([`MassMatrix`], [`Gravity`], [`Jacobian`], …) for writing code
//! generic over robots. A robot with every function implements [`Dynamics`], the union of the
//! dynamics functions, and [`Kinematics`], that of the kinematics ones.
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

/// The sine, cosine and multiply–add that the derive's code calls: `libm`'s with the `libm`
/// feature, else std's.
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

    /// `a·b + c`: one fused multiply–add (one rounding) with std where the target has the
    /// instruction (`target_feature = "fma"`, as with `-C target-cpu=native` on a current
    /// x86-64), else a multiplication and an addition (always with `libm`, whose `fma`
    /// chooses its instruction at run time and would not inline).
    #[inline(always)]
    #[must_use]
    #[allow(clippy::suboptimal_flops)]
    pub fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        #[cfg(all(feature = "std", not(feature = "libm"), target_feature = "fma"))]
        {
            a.mul_add(b, c)
        }
        #[cfg(not(all(feature = "std", not(feature = "libm"), target_feature = "fma")))]
        {
            a * b + c
        }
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

/// The derivatives of the inverse dynamics.
pub trait InverseDynamicsDerivatives<const N: usize>: Model<N> {
    /// `(∂tau/∂q, ∂tau/∂qd)` at `(q, qd, qdd)`, row `i` the torque, column `j` the input.
    #[allow(clippy::type_complexity)]
    fn inverse_dynamics_derivatives(
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
        p: &Self::Params,
    ) -> ([[f64; N]; N], [[f64; N]; N]);
}

/// The inverse of the mass matrix.
pub trait InverseMassMatrix<const N: usize>: Model<N> {
    /// `D(q)⁻¹`.
    fn inverse_mass_matrix(q: &[f64; N], p: &Self::Params) -> [[f64; N]; N];
}

/// The derivatives of the forward dynamics.
pub trait ForwardDynamicsDerivatives<const N: usize>: Model<N> {
    /// `(∂qdd/∂q, ∂qdd/∂qd, ∂qdd/∂tau)` at `(q, qd, tau)`; the last is `D⁻¹`.
    #[allow(clippy::type_complexity)]
    fn forward_dynamics_derivatives(
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
        p: &Self::Params,
    ) -> ([[f64; N]; N], [[f64; N]; N], [[f64; N]; N]);
}

/// The joints' friction, for a description that gives `viscous` or `coulomb` terms (not part of
/// [`Dynamics`]: a rigid-body model has none).
pub trait Friction<const N: usize>: Model<N> {
    /// `Fv qd + Fc sgn(qd)` per joint, `sgn(0) = 0`.
    fn friction(qd: &[f64; N], p: &Self::Params) -> [f64; N];
}

/// The bias torques of a computed-torque loop.
pub trait NonlinearEffects<const N: usize>: Model<N> {
    /// `C(q, qd) qd + g(q)` in one call.
    fn nonlinear_effects(q: &[f64; N], qd: &[f64; N], p: &Self::Params) -> [f64; N];
}

/// The mass matrix and the bias torques in one call.
pub trait DynamicsTerms<const N: usize>: Model<N> {
    /// `(D(q), C(q, qd) qd + g(q))`, so that `tau = D qdd + h`: the sines, cosines and
    /// kinematics they share computed once.
    #[allow(clippy::type_complexity)]
    fn dynamics_terms(q: &[f64; N], qd: &[f64; N], p: &Self::Params) -> ([[f64; N]; N], [f64; N]);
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
    + DynamicsTerms<N>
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
        + DynamicsTerms<N>
        + InverseDynamics<N>
        + ForwardDynamics<N>
        + KineticEnergy<N>
        + PotentialEnergy<N>
{
}

/// The poses of the link frames.
pub trait LinkPoses<const N: usize>: Model<N> {
    /// The pose of every link frame in the base frame, homogeneous and row-major: `t[i]` is
    /// link `i`'s `[[R, p], [0, 1]]`, `t[i][r][3]` the origin's coordinate `r`.
    fn link_poses(q: &[f64; N], p: &Self::Params) -> [[[f64; 4]; 4]; N];
}

/// The position Jacobians of the link frames' origins.
pub trait LinkOriginJacobians<const N: usize>: Model<N> {
    /// `j[i]`, `3 × N` row-major, maps `qd` to the velocity of link `i`'s origin in base axes
    /// (and a force `f` on that origin to the joint torques `j[i]ᵀ f`).
    fn link_origin_jacobians(q: &[f64; N], p: &Self::Params) -> [[[f64; N]; 3]; N];
}

/// The pose of the derive's frame (`frame = "LINK"`, `frame_point`; default the last link).
pub trait FramePose<const N: usize>: Model<N> {
    /// The frame's pose in the base frame, homogeneous and row-major.
    fn frame_pose(q: &[f64; N], p: &Self::Params) -> [[f64; 4]; 4];
}

/// The geometric Jacobian of the derive's frame.
pub trait Jacobian<const N: usize>: Model<N> {
    /// `6 × N` row-major: rows 0–2 the linear velocity of the frame's point, rows 3–5 the
    /// angular velocity, both in base axes (Pinocchio's `LOCAL_WORLD_ALIGNED`).
    fn jacobian(q: &[f64; N], p: &Self::Params) -> [[f64; N]; 6];
}

/// The acceleration bias of the derive's frame.
pub trait JacobianDotQd<const N: usize>: Model<N> {
    /// `J̇(q, qd) qd`: the frame point's acceleration (0–2) and the angular acceleration (3–5)
    /// at `qdd = 0`, base axes.
    fn jacobian_dot_qd(q: &[f64; N], qd: &[f64; N], p: &Self::Params) -> [f64; 6];
}

/// A robot's kinematics: every generated kinematics function. Implemented for every type that
/// implements all of their traits (a derive without `functions = "…"`).
pub trait Kinematics<const N: usize>:
    LinkPoses<N> + LinkOriginJacobians<N> + FramePose<N> + Jacobian<N> + JacobianDotQd<N>
{
}

impl<T, const N: usize> Kinematics<N> for T where
    T: LinkPoses<N> + LinkOriginJacobians<N> + FramePose<N> + Jacobian<N> + JacobianDotQd<N>
{
}

/// A robot value that owns its parameters, for code that keeps them with the robot (a payload
/// changed at run time lives in [`Robot::params`]): each generated function `R::f(…, &p)` is the
/// method `robot.f(…)`, available where `R` implements the function's trait.
///
/// ```
/// #[derive(dynsym::Dynamics)]
/// #[dynsym(path = "../robots/planar_rr.yaml")]
/// struct PlanarRr;
///
/// let mut arm = dynsym::Robot::<PlanarRr, 2>::default(); // the description's parameters
/// arm.params.update(|v| v.m2 = 2.5);                     // a heavier payload
/// let g = arm.gravity(&[0.1, 0.2]);
/// assert_eq!(g, PlanarRr::gravity(&[0.1, 0.2], &arm.params));
/// ```
pub struct Robot<R: Model<N>, const N: usize> {
    /// The parameters every method passes to `R`'s functions.
    pub params: R::Params,
    robot: core::marker::PhantomData<fn() -> R>,
}

impl<R: Model<N>, const N: usize> Robot<R, N> {
    /// A robot with these parameters.
    #[must_use]
    pub fn new(params: R::Params) -> Self {
        Robot {
            params,
            robot: core::marker::PhantomData,
        }
    }
}

impl<R: Model<N>, const N: usize> Default for Robot<R, N> {
    /// The description's parameters.
    fn default() -> Self {
        Self::new(R::Params::default())
    }
}

impl<R: Model<N>, const N: usize> Clone for Robot<R, N> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<R: Model<N>, const N: usize> Copy for Robot<R, N> {}

impl<R: Model<N>, const N: usize> core::fmt::Debug for Robot<R, N>
where
    R::Params: core::fmt::Debug,
{
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Robot")
            .field("params", &self.params)
            .finish()
    }
}

impl<R: MassMatrix<N>, const N: usize> Robot<R, N> {
    /// [`MassMatrix::mass_matrix`] with [`Robot::params`].
    #[must_use]
    pub fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N] {
        R::mass_matrix(q, &self.params)
    }
}

impl<R: CoriolisMatrix<N>, const N: usize> Robot<R, N> {
    /// [`CoriolisMatrix::coriolis_matrix`] with [`Robot::params`].
    #[must_use]
    pub fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        R::coriolis_matrix(q, qd, &self.params)
    }
}

impl<R: CoriolisTorque<N>, const N: usize> Robot<R, N> {
    /// [`CoriolisTorque::coriolis_torque`] with [`Robot::params`].
    #[must_use]
    pub fn coriolis_torque(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        R::coriolis_torque(q, qd, &self.params)
    }
}

impl<R: Gravity<N>, const N: usize> Robot<R, N> {
    /// [`Gravity::gravity`] with [`Robot::params`].
    #[must_use]
    pub fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        R::gravity(q, &self.params)
    }
}

impl<R: Friction<N>, const N: usize> Robot<R, N> {
    /// [`Friction::friction`] with [`Robot::params`].
    #[must_use]
    pub fn friction(&self, qd: &[f64; N]) -> [f64; N] {
        R::friction(qd, &self.params)
    }
}

impl<R: NonlinearEffects<N>, const N: usize> Robot<R, N> {
    /// [`NonlinearEffects::nonlinear_effects`] with [`Robot::params`].
    #[must_use]
    pub fn nonlinear_effects(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        R::nonlinear_effects(q, qd, &self.params)
    }
}

impl<R: DynamicsTerms<N>, const N: usize> Robot<R, N> {
    /// [`DynamicsTerms::dynamics_terms`] with [`Robot::params`].
    #[must_use]
    #[allow(clippy::type_complexity)]
    pub fn dynamics_terms(&self, q: &[f64; N], qd: &[f64; N]) -> ([[f64; N]; N], [f64; N]) {
        R::dynamics_terms(q, qd, &self.params)
    }
}

impl<R: InverseDynamics<N>, const N: usize> Robot<R, N> {
    /// [`InverseDynamics::inverse_dynamics`] with [`Robot::params`].
    #[must_use]
    pub fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        R::inverse_dynamics(q, qd, qdd, &self.params)
    }
}

impl<R: ForwardDynamics<N>, const N: usize> Robot<R, N> {
    /// [`ForwardDynamics::forward_dynamics`] with [`Robot::params`].
    #[must_use]
    pub fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        R::forward_dynamics(q, qd, tau, &self.params)
    }
}

impl<R: KineticEnergy<N>, const N: usize> Robot<R, N> {
    /// [`KineticEnergy::kinetic_energy`] with [`Robot::params`].
    #[must_use]
    pub fn kinetic_energy(&self, q: &[f64; N], qd: &[f64; N]) -> f64 {
        R::kinetic_energy(q, qd, &self.params)
    }
}

impl<R: PotentialEnergy<N>, const N: usize> Robot<R, N> {
    /// [`PotentialEnergy::potential_energy`] with [`Robot::params`].
    #[must_use]
    pub fn potential_energy(&self, q: &[f64; N]) -> f64 {
        R::potential_energy(q, &self.params)
    }
}

impl<R: LinkPoses<N>, const N: usize> Robot<R, N> {
    /// [`LinkPoses::link_poses`] with [`Robot::params`].
    #[must_use]
    pub fn link_poses(&self, q: &[f64; N]) -> [[[f64; 4]; 4]; N] {
        R::link_poses(q, &self.params)
    }
}

impl<R: LinkOriginJacobians<N>, const N: usize> Robot<R, N> {
    /// [`LinkOriginJacobians::link_origin_jacobians`] with [`Robot::params`].
    #[must_use]
    pub fn link_origin_jacobians(&self, q: &[f64; N]) -> [[[f64; N]; 3]; N] {
        R::link_origin_jacobians(q, &self.params)
    }
}

impl<R: FramePose<N>, const N: usize> Robot<R, N> {
    /// [`FramePose::frame_pose`] with [`Robot::params`].
    #[must_use]
    pub fn frame_pose(&self, q: &[f64; N]) -> [[f64; 4]; 4] {
        R::frame_pose(q, &self.params)
    }
}

impl<R: Jacobian<N>, const N: usize> Robot<R, N> {
    /// [`Jacobian::jacobian`] with [`Robot::params`].
    #[must_use]
    pub fn jacobian(&self, q: &[f64; N]) -> [[f64; N]; 6] {
        R::jacobian(q, &self.params)
    }
}

impl<R: JacobianDotQd<N>, const N: usize> Robot<R, N> {
    /// [`JacobianDotQd::jacobian_dot_qd`] with [`Robot::params`].
    #[must_use]
    pub fn jacobian_dot_qd(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; 6] {
        R::jacobian_dot_qd(q, qd, &self.params)
    }
}
