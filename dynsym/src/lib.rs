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
//! generic over robots; the identification functions' traits ([`Regressor`],
//! [`StandardParameters`], [`BaseRegressor`], [`BaseParameters`], [`BaseInverseDynamics`]) also
//! give the number of parameters their results are over, `PARAMETERS`, and the array type it
//! sizes. A robot with every function implements [`Dynamics`], the union of the dynamics
//! functions, and [`Kinematics`], that of the kinematics ones.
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
//!   `SMatrix` and an extension trait per function (`GravityNalgebra::gravity_na`, …).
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

/// A robot with `N` degrees of freedom and its parameters. Implemented by
/// `#[derive(Dynamics)]`; each generated function has a trait of its own, so that code generic
/// over robots asks for just what it calls (`R: Gravity<N>` for gravity compensation).
pub trait Model<const N: usize> {
    /// The robot's parameters (empty for a numeric description).
    type Params: Default + Copy;
    /// Degrees of freedom.
    const DOF: usize = N;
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

/// The table of generated functions, one row each in the catalogue's order: the group, the
/// trait (with its docs and, for an identification function, its associated items), for a
/// result sized by `N` alone its nalgebra extension trait with the result's type and
/// conversion, and the function's signature without `p: &Self::Params` (`Output` and `Beta`
/// name the associated types). It hands the rows to the macro it is given, so that the traits, the
/// [`Robot`] methods and the nalgebra traits are written from one list; a test compares the
/// list with the code generator's catalogue.
macro_rules! with_functions {
    ($then:ident) => {
        $then! {
            /// The mass matrix.
            Dynamics MassMatrix {}
            nalgebra MassMatrixNalgebra::mass_matrix_na -> SMatrix<f64, N, N> = matrix;
            /// The mass matrix `D(q)`, symmetric positive definite; row-major: `m[i][j]` is row
            /// `i`, column `j`.
            fn mass_matrix(q: [f64; N]) -> [[f64; N]; N];

            /// The Coriolis/centrifugal matrix.
            Dynamics CoriolisMatrix {}
            nalgebra CoriolisMatrixNalgebra::coriolis_matrix_na -> SMatrix<f64, N, N> = matrix;
            /// The Christoffel Coriolis/centrifugal matrix `C(q, qd)`, not symmetric; row-major:
            /// `m[i][j]` is row `i`, column `j`, so `(C qd)[i] = Σ_j m[i][j] qd[j]`.
            fn coriolis_matrix(q: [f64; N], qd: [f64; N]) -> [[f64; N]; N];

            /// The Coriolis and centrifugal torques.
            Dynamics CoriolisTorque {}
            nalgebra CoriolisTorqueNalgebra::coriolis_torque_na -> SVector<f64, N> = vector;
            /// `C(q, qd) qd`, computed directly.
            fn coriolis_torque(q: [f64; N], qd: [f64; N]) -> [f64; N];

            /// The gravity torques.
            Dynamics Gravity {}
            nalgebra GravityNalgebra::gravity_na -> SVector<f64, N> = vector;
            /// The gravity torques `g(q)`.
            fn gravity(q: [f64; N]) -> [f64; N];

            /// The joints' friction, for a description that gives `viscous` or `coulomb` terms
            /// (not part of [`Dynamics`]: a rigid-body model has none).
            Dynamics Friction {}
            nalgebra FrictionNalgebra::friction_na -> SVector<f64, N> = vector;
            /// `Fv qd + Fc sgn(qd)` per joint, `sgn(0) = 0`.
            fn friction(qd: [f64; N]) -> [f64; N];

            /// The bias torques of a computed-torque loop.
            Dynamics NonlinearEffects {}
            nalgebra NonlinearEffectsNalgebra::nonlinear_effects_na -> SVector<f64, N> = vector;
            /// `C(q, qd) qd + g(q)` in one call.
            fn nonlinear_effects(q: [f64; N], qd: [f64; N]) -> [f64; N];

            /// The mass matrix and the bias torques in one call.
            Dynamics DynamicsTerms {}
            nalgebra DynamicsTermsNalgebra::dynamics_terms_na
                -> (SMatrix<f64, N, N>, SVector<f64, N>) = matrix_vector;
            /// `(D(q), C(q, qd) qd + g(q))`, so that `tau = D qdd + h`: the sines, cosines and
            /// kinematics they share computed once.
            fn dynamics_terms(q: [f64; N], qd: [f64; N]) -> ([[f64; N]; N], [f64; N]);

            /// Inverse dynamics.
            Dynamics InverseDynamics {}
            nalgebra InverseDynamicsNalgebra::inverse_dynamics_na -> SVector<f64, N> = vector;
            /// `tau = D qdd + C qd + g`.
            fn inverse_dynamics(q: [f64; N], qd: [f64; N], qdd: [f64; N]) -> [f64; N];

            /// Forward dynamics.
            Dynamics ForwardDynamics {}
            nalgebra ForwardDynamicsNalgebra::forward_dynamics_na -> SVector<f64, N> = vector;
            /// `qdd = D⁻¹ (tau − C qd − g)`.
            fn forward_dynamics(q: [f64; N], qd: [f64; N], tau: [f64; N]) -> [f64; N];

            /// The kinetic energy.
            Dynamics KineticEnergy {}
            nalgebra KineticEnergyNalgebra::kinetic_energy_na -> f64 = scalar;
            /// `½ qdᵀ D qd`.
            fn kinetic_energy(q: [f64; N], qd: [f64; N]) -> f64;

            /// The potential energy.
            Dynamics PotentialEnergy {}
            nalgebra PotentialEnergyNalgebra::potential_energy_na -> f64 = scalar;
            /// `−Σ m g⃗ · r_c`.
            fn potential_energy(q: [f64; N]) -> f64;

            /// The joint-torque regressor, for identification (opt-in).
            Identification Regressor {
                /// `P`, the number of standard parameters: the regressor's columns.
                const PARAMETERS: usize;
                /// The result, `[[f64; P]; N]`.
                type Output: Copy;
            }
            /// `Y(q, qd, qdd)`, `N × P` row-major: `inverse_dynamics = Y π` with `π` the standard
            /// parameters ([`StandardParameters`]).
            fn regressor(q: [f64; N], qd: [f64; N], qdd: [f64; N]) -> Output;

            /// The description's standard parameters, for identification (opt-in).
            Identification StandardParameters {
                /// `P`, the number of standard parameters.
                const PARAMETERS: usize;
                /// The result, `[f64; P]`.
                type Output: Copy;
            }
            /// `π`, the columns of [`Regressor`]: per link `m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy,
            /// Ixz, Iyz, Izz`, then the joint terms the description gives.
            fn standard_parameters() -> Output;

            /// The base regressor, for identification (opt-in).
            Identification BaseRegressor {
                /// `B`, the number of base parameters: the base regressor's columns.
                const PARAMETERS: usize;
                /// The result, `[[f64; B]; N]`.
                type Output: Copy;
            }
            /// `Y_b(q, qd, qdd)`, `N × B` row-major: `inverse_dynamics = Y_b β` with `β` the base
            /// parameters ([`BaseParameters`]).
            fn base_regressor(q: [f64; N], qd: [f64; N], qdd: [f64; N]) -> Output;

            /// The description's base parameters, for identification (opt-in).
            Identification BaseParameters {
                /// `B`, the number of base parameters.
                const PARAMETERS: usize;
                /// The result, `[f64; B]`.
                type Output: Copy;
            }
            /// `β`, the columns of [`BaseRegressor`]: combinations of the standard parameters.
            fn base_parameters() -> Output;

            /// Inverse dynamics over the base parameters alone, for an identified robot
            /// (opt-in).
            Identification BaseInverseDynamics {
                /// `B`, the number of base parameters.
                const PARAMETERS: usize;
                /// The base parameters' array, `[f64; B]`.
                type Beta: Copy;
            }
            /// `tau = Y_b(q, qd, qdd) beta`, for `beta` the description's base parameters
            /// ([`BaseParameters`]) or estimates of them.
            fn base_inverse_dynamics(q: [f64; N], qd: [f64; N], qdd: [f64; N], beta: Beta)
                -> [f64; N];

            /// The derivatives of the inverse dynamics.
            Derivatives InverseDynamicsDerivatives {}
            nalgebra InverseDynamicsDerivativesNalgebra::inverse_dynamics_derivatives_na
                -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) = matrix_pair;
            /// `(∂tau/∂q, ∂tau/∂qd)` at `(q, qd, qdd)`, row `i` the torque, column `j` the input.
            fn inverse_dynamics_derivatives(q: [f64; N], qd: [f64; N], qdd: [f64; N])
                -> ([[f64; N]; N], [[f64; N]; N]);

            /// The inverse of the mass matrix.
            Derivatives InverseMassMatrix {}
            nalgebra InverseMassMatrixNalgebra::inverse_mass_matrix_na
                -> SMatrix<f64, N, N> = matrix;
            /// `D(q)⁻¹`.
            fn inverse_mass_matrix(q: [f64; N]) -> [[f64; N]; N];

            /// The derivatives of the forward dynamics.
            Derivatives ForwardDynamicsDerivatives {}
            nalgebra ForwardDynamicsDerivativesNalgebra::forward_dynamics_derivatives_na
                -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>) = matrix_triple;
            /// `(∂qdd/∂q, ∂qdd/∂qd, ∂qdd/∂tau)` at `(q, qd, tau)`; the last is `D⁻¹`.
            fn forward_dynamics_derivatives(q: [f64; N], qd: [f64; N], tau: [f64; N])
                -> ([[f64; N]; N], [[f64; N]; N], [[f64; N]; N]);

            /// The poses of the link frames.
            Kinematics LinkPoses {}
            nalgebra LinkPosesNalgebra::link_poses_na -> [SMatrix<f64, 4, 4>; N] = each_rows;
            /// The pose of every link frame in the base frame, homogeneous and row-major:
            /// `t[i]` is link `i`'s `[[R, p], [0, 1]]`, `t[i][r][3]` the origin's coordinate `r`.
            fn link_poses(q: [f64; N]) -> [[[f64; 4]; 4]; N];

            /// The position Jacobians of the link frames' origins.
            Kinematics LinkOriginJacobians {}
            nalgebra LinkOriginJacobiansNalgebra::link_origin_jacobians_na
                -> [SMatrix<f64, 3, N>; N] = each_rows;
            /// `j[i]`, `3 × N` row-major, maps `qd` to the velocity of link `i`'s origin in base
            /// axes (and a force `f` on that origin to the joint torques `j[i]ᵀ f`).
            fn link_origin_jacobians(q: [f64; N]) -> [[[f64; N]; 3]; N];

            /// The pose of the derive's frame (`frame = "LINK"`, `frame_point`; default the last
            /// link).
            Kinematics FramePose {}
            nalgebra FramePoseNalgebra::frame_pose_na -> SMatrix<f64, 4, 4> = rows;
            /// The frame's pose in the base frame, homogeneous and row-major.
            fn frame_pose(q: [f64; N]) -> [[f64; 4]; 4];

            /// The geometric Jacobian of the derive's frame.
            Kinematics Jacobian {}
            nalgebra JacobianNalgebra::jacobian_na -> SMatrix<f64, 6, N> = rows;
            /// `6 × N` row-major: rows 0–2 the linear velocity of the frame's point, rows 3–5
            /// the angular velocity, both in base axes (Pinocchio's `LOCAL_WORLD_ALIGNED`).
            fn jacobian(q: [f64; N]) -> [[f64; N]; 6];

            /// The acceleration bias of the derive's frame.
            Kinematics JacobianDotQd {}
            nalgebra JacobianDotQdNalgebra::jacobian_dot_qd_na -> SVector<f64, 6> = vector;
            /// `J̇(q, qd) qd`: the frame point's acceleration (0–2) and the angular acceleration
            /// (3–5) at `qdd = 0`, base axes.
            fn jacobian_dot_qd(q: [f64; N], qd: [f64; N]) -> [f64; 6];
        }
    };
}

/// A type of [`with_functions`]' rows in a trait (`Self`) or a [`Robot`] method (`R`): `Output`
/// and `Beta` are the trait's associated types, anything else is written as is.
macro_rules! function_type {
    ($robot:ty, $trait_name:ident, Output) => {
        <$robot as $trait_name<N>>::Output
    };
    ($robot:ty, $trait_name:ident, Beta) => {
        <$robot as $trait_name<N>>::Beta
    };
    ($robot:ty, $trait_name:ident, $t:ty) => {
        $t
    };
}

/// The traits, the [`Robot`] methods and [`FUNCTIONS`] of [`with_functions`]' rows.
macro_rules! define_functions {
    ($(
        $(#[doc = $trait_doc:literal])*
        $group:ident $trait_name:ident { $($associated:tt)* }
        $(nalgebra $na_trait:ident::$f_na:ident -> $na_ret:ty = $convert:ident;)?
        $(#[doc = $doc:literal])*
        fn $f:ident($($arg:ident: $arg_type:tt),*) -> $ret:tt;
    )*) => {
        $(
            $(#[doc = $trait_doc])*
            pub trait $trait_name<const N: usize>: Model<N> {
                $($associated)*
                $(#[doc = $doc])*
                #[allow(clippy::type_complexity)]
                fn $f(
                    $($arg: &function_type!(Self, $trait_name, $arg_type),)*
                    p: &Self::Params,
                ) -> function_type!(Self, $trait_name, $ret);
            }

            impl<R: $trait_name<N>, const N: usize> Robot<R, N> {
                #[doc = concat!(
                    "[`", stringify!($trait_name), "::", stringify!($f),
                    "`] with [`Robot::params`]."
                )]
                #[must_use]
                #[allow(clippy::type_complexity)]
                pub fn $f(
                    &self,
                    $($arg: &function_type!(R, $trait_name, $arg_type)),*
                ) -> function_type!(R, $trait_name, $ret) {
                    R::$f($($arg,)* &self.params)
                }
            }
        )*

        /// Every generated function as `(name, trait, group)`, in the code generator's order:
        /// what a test compares with the catalogue of `dynsym-core`.
        #[doc(hidden)]
        pub const FUNCTIONS: &[(&str, &str, &str)] = &[
            $((stringify!($f), stringify!($trait_name), stringify!($group)),)*
        ];
    };
}

with_functions!(define_functions);

#[cfg(feature = "nalgebra")]
pub mod nalgebra;
