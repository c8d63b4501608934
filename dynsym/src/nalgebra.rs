//! The results as nalgebra types (feature `nalgebra`).
//!
//! The generated functions return matrices row-major, `m[i][j]` being row `i`, column `j`;
//! nalgebra stores them column-major, and `SMatrix::from([[f64; N]; N])` reads the outer index as
//! the column, so converting with it transposes (silently for the symmetric `D`, wrongly for
//! `C`). [`matrix`] keeps rows as rows.
//!
//! ```
//! use dynsym::nalgebra::{DynamicsNalgebra, matrix, vector};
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

/// Every generated function with nalgebra arguments and results, for every robot that
/// implements [`Dynamics`] (a derive of every function): `R::mass_matrix_na(&q, &p)`.
pub trait DynamicsNalgebra<const N: usize>: Dynamics<N> {
    /// [`crate::MassMatrix::mass_matrix`].
    #[must_use]
    fn mass_matrix_na(q: &SVector<f64, N>, p: &<Self as Model<N>>::Params) -> SMatrix<f64, N, N> {
        matrix(Self::mass_matrix(&array(q), p))
    }

    /// [`crate::CoriolisMatrix::coriolis_matrix`].
    #[must_use]
    fn coriolis_matrix_na(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> SMatrix<f64, N, N> {
        matrix(Self::coriolis_matrix(&array(q), &array(qd), p))
    }

    /// [`crate::CoriolisTorque::coriolis_torque`].
    #[must_use]
    fn coriolis_torque_na(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> SVector<f64, N> {
        vector(Self::coriolis_torque(&array(q), &array(qd), p))
    }

    /// [`crate::Gravity::gravity`].
    #[must_use]
    fn gravity_na(q: &SVector<f64, N>, p: &<Self as Model<N>>::Params) -> SVector<f64, N> {
        vector(Self::gravity(&array(q), p))
    }

    /// [`crate::NonlinearEffects::nonlinear_effects`].
    #[must_use]
    fn nonlinear_effects_na(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> SVector<f64, N> {
        vector(Self::nonlinear_effects(&array(q), &array(qd), p))
    }

    /// [`crate::DynamicsTerms::dynamics_terms`]: `(D, h)`.
    #[must_use]
    fn dynamics_terms_na(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> (SMatrix<f64, N, N>, SVector<f64, N>) {
        let (d, h) = Self::dynamics_terms(&array(q), &array(qd), p);
        (matrix(d), vector(h))
    }

    /// [`crate::InverseDynamics::inverse_dynamics`].
    #[must_use]
    fn inverse_dynamics_na(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> SVector<f64, N> {
        vector(Self::inverse_dynamics(
            &array(q),
            &array(qd),
            &array(qdd),
            p,
        ))
    }

    /// [`crate::ForwardDynamics::forward_dynamics`].
    #[must_use]
    fn forward_dynamics_na(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> SVector<f64, N> {
        vector(Self::forward_dynamics(
            &array(q),
            &array(qd),
            &array(tau),
            p,
        ))
    }

    /// [`crate::KineticEnergy::kinetic_energy`].
    #[must_use]
    fn kinetic_energy_na(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> f64 {
        Self::kinetic_energy(&array(q), &array(qd), p)
    }

    /// [`crate::PotentialEnergy::potential_energy`].
    #[must_use]
    fn potential_energy_na(q: &SVector<f64, N>, p: &<Self as Model<N>>::Params) -> f64 {
        Self::potential_energy(&array(q), p)
    }
}

impl<T: Dynamics<N>, const N: usize> DynamicsNalgebra<N> for T {}

/// Every generated kinematics function with nalgebra arguments and results, for every robot
/// that implements [`Kinematics`]: `R::jacobian_na(&q, &p) * qd` is the frame's twist.
pub trait KinematicsNalgebra<const N: usize>: Kinematics<N> {
    /// [`crate::LinkPoses::link_poses`], each pose a 4×4 homogeneous matrix.
    #[must_use]
    fn link_poses_na(
        q: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> [SMatrix<f64, 4, 4>; N] {
        Self::link_poses(&array(q), p).map(rows)
    }

    /// [`crate::LinkOriginJacobians::link_origin_jacobians`], each `3 × N`.
    #[must_use]
    fn link_origin_jacobians_na(
        q: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> [SMatrix<f64, 3, N>; N] {
        Self::link_origin_jacobians(&array(q), p).map(rows)
    }

    /// [`crate::FramePose::frame_pose`], a 4×4 homogeneous matrix.
    #[must_use]
    fn frame_pose_na(q: &SVector<f64, N>, p: &<Self as Model<N>>::Params) -> SMatrix<f64, 4, 4> {
        rows(Self::frame_pose(&array(q), p))
    }

    /// [`crate::Jacobian::jacobian`], `6 × N`.
    #[must_use]
    fn jacobian_na(q: &SVector<f64, N>, p: &<Self as Model<N>>::Params) -> SMatrix<f64, 6, N> {
        rows(Self::jacobian(&array(q), p))
    }

    /// [`crate::JacobianDotQd::jacobian_dot_qd`].
    #[must_use]
    fn jacobian_dot_qd_na(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> SVector<f64, 6> {
        vector(Self::jacobian_dot_qd(&array(q), &array(qd), p))
    }
}

impl<T: Kinematics<N>, const N: usize> KinematicsNalgebra<N> for T {}

/// [`crate::InverseDynamicsDerivatives`] with nalgebra arguments and results.
pub trait InverseDynamicsDerivativesNalgebra<const N: usize>:
    crate::InverseDynamicsDerivatives<N>
{
    /// `(∂tau/∂q, ∂tau/∂qd)`, rows the torques.
    #[must_use]
    fn inverse_dynamics_derivatives_na(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let (dq, dqd) = Self::inverse_dynamics_derivatives(&array(q), &array(qd), &array(qdd), p);
        (matrix(dq), matrix(dqd))
    }
}

impl<T: crate::InverseDynamicsDerivatives<N>, const N: usize> InverseDynamicsDerivativesNalgebra<N>
    for T
{
}

/// [`crate::InverseMassMatrix`] with nalgebra arguments and results.
pub trait InverseMassMatrixNalgebra<const N: usize>: crate::InverseMassMatrix<N> {
    /// `D(q)⁻¹`.
    #[must_use]
    fn inverse_mass_matrix_na(
        q: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> SMatrix<f64, N, N> {
        matrix(Self::inverse_mass_matrix(&array(q), p))
    }
}

impl<T: crate::InverseMassMatrix<N>, const N: usize> InverseMassMatrixNalgebra<N> for T {}

/// [`crate::ForwardDynamicsDerivatives`] with nalgebra arguments and results.
pub trait ForwardDynamicsDerivativesNalgebra<const N: usize>:
    crate::ForwardDynamicsDerivatives<N>
{
    /// `(∂qdd/∂q, ∂qdd/∂qd, ∂qdd/∂tau = D⁻¹)`, rows the accelerations.
    #[must_use]
    fn forward_dynamics_derivatives_na(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        p: &<Self as Model<N>>::Params,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let (dq, dqd, dtau) =
            Self::forward_dynamics_derivatives(&array(q), &array(qd), &array(tau), p);
        (matrix(dq), matrix(dqd), matrix(dtau))
    }
}

impl<T: crate::ForwardDynamicsDerivatives<N>, const N: usize> ForwardDynamicsDerivativesNalgebra<N>
    for T
{
}
