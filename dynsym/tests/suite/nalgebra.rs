//! `dynsym::nalgebra`: row-major arrays become matrices with rows kept as rows (not the
//! transpose that `SMatrix::from` gives), on the PUMA 560, whose `C` is not symmetric.

// The glob brings each function's extension trait (`MassMatrixNalgebra`, …) into scope.
use dynsym::nalgebra::*;
use dynsym::{CoriolisMatrix, CoriolisTorque};

#[derive(dynsym::Dynamics)]
#[dynsym(path = "../robots/puma560.yaml")]
struct Puma;

const Q: [f64; 6] = [0.3, -0.7, 1.1, 0.4, -0.9, 0.25];
const QD: [f64; 6] = [0.8, -1.3, 0.6, 1.7, -0.4, 1.1];

fn assert_close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
        "{what}: {a} != {b}"
    );
}

#[test]
fn matrix_keeps_rows_as_rows() {
    let p = PumaParams::default();
    let c = Puma::coriolis_matrix(&Q, &QD, &p);
    let m = matrix(c);
    for i in 0..6 {
        for j in 0..6 {
            assert_eq!(m[(i, j)], c[i][j], "entry ({i}, {j})");
        }
    }
    // C is not symmetric here, so the column-major reading is really different: the helper
    // matters.
    let transposed = SMatrix::<f64, 6, 6>::from(c);
    let asymmetry = (m - m.transpose()).abs().max();
    assert!(
        asymmetry > 1e-3,
        "C is symmetric at this state ({asymmetry})"
    );
    assert_eq!(transposed, m.transpose());
}

#[test]
fn coriolis_matrix_times_qd_is_coriolis_torque() {
    let p = PumaParams::default();
    let tau = matrix(Puma::coriolis_matrix(&Q, &QD, &p)) * vector(QD);
    let expected = Puma::coriolis_torque(&Q, &QD, &p);
    for i in 0..6 {
        assert_close(tau[i], expected[i], &format!("(C qd)[{i}]"));
    }
    // Through the generic traits as well.
    fn generic<R: CoriolisMatrix<6> + CoriolisTorque<6>>(p: &R::Params) -> [f64; 6] {
        array(&(matrix(R::coriolis_matrix(&Q, &QD, p)) * vector(QD)))
    }
    let g = generic::<Puma>(&p);
    for i in 0..6 {
        assert_close(g[i], expected[i], &format!("generic (C qd)[{i}]"));
    }
}

#[test]
fn extension_trait_matches_the_arrays() {
    fn check<R: DynamicsNalgebra<6>>(p: &R::Params) {
        let (q, qd, qdd) = (
            vector(Q),
            vector(QD),
            vector([0.5, -0.2, 0.9, -1.4, 0.3, 0.7]),
        );
        assert_eq!(R::mass_matrix_na(&q, p), matrix(R::mass_matrix(&Q, p)));
        assert_eq!(
            R::coriolis_matrix_na(&q, &qd, p),
            matrix(R::coriolis_matrix(&Q, &QD, p))
        );
        assert_eq!(
            R::coriolis_torque_na(&q, &qd, p),
            vector(R::coriolis_torque(&Q, &QD, p))
        );
        assert_eq!(R::gravity_na(&q, p), vector(R::gravity(&Q, p)));
        assert_eq!(
            R::nonlinear_effects_na(&q, &qd, p),
            vector(R::nonlinear_effects(&Q, &QD, p))
        );
        let tau = R::inverse_dynamics_na(&q, &qd, &qdd, p);
        assert_eq!(tau, vector(R::inverse_dynamics(&Q, &QD, &array(&qdd), p)));
        // tau = D qdd + C qd + g with nalgebra's products.
        let rebuilt = R::mass_matrix_na(&q, p) * qdd
            + R::coriolis_matrix_na(&q, &qd, p) * qd
            + R::gravity_na(&q, p);
        for i in 0..6 {
            assert_close(rebuilt[i], tau[i], &format!("D qdd + C qd + g [{i}]"));
        }
        let back = R::forward_dynamics_na(&q, &qd, &tau, p);
        for i in 0..6 {
            assert!((back[i] - qdd[i]).abs() < 1e-9, "forward_dynamics [{i}]");
        }
        assert_eq!(
            R::kinetic_energy_na(&q, &qd, p),
            R::kinetic_energy(&Q, &QD, p)
        );
        assert_close(
            R::kinetic_energy_na(&q, &qd, p),
            0.5 * qd.dot(&(R::mass_matrix_na(&q, p) * qd)),
            "kinetic energy",
        );
        assert_eq!(R::potential_energy_na(&q, p), R::potential_energy(&Q, p));
    }
    check::<Puma>(&PumaParams::default());
}

/// The kinematics as nalgebra types: non-square row-major results keep their rows (the
/// Jacobian is `6 × N`, not its transpose), `J qd` is the twist, poses compose.
#[test]
fn kinematics_keep_rows_as_rows() {
    let p = PumaParams::default();
    let (q, qd) = (vector(Q), vector(QD));
    let j = Puma::jacobian(&Q, &p);
    let jn = Puma::jacobian_na(&q, &p);
    assert_eq!(jn, rows(j));
    for r in 0..6 {
        for c in 0..6 {
            assert_eq!(jn[(r, c)], j[r][c], "J ({r}, {c})");
        }
    }
    let twist = jn * qd;
    for r in 0..6 {
        let direct: f64 = (0..6).map(|c| j[r][c] * QD[c]).sum();
        assert_close(twist[r], direct, "J qd");
    }
    let t = Puma::frame_pose_na(&q, &p);
    assert_eq!(t, rows(Puma::frame_pose(&Q, &p)));
    assert_eq!(t[(3, 3)], 1.0);
    let poses = Puma::link_poses_na(&q, &p);
    assert_eq!(poses[5], t);
    assert_eq!(poses[2][(0, 3)], Puma::link_poses(&Q, &p)[2][0][3]);
    let o = Puma::link_origin_jacobians_na(&q, &p);
    assert_eq!(o[5].fixed_rows::<3>(0), jn.fixed_rows::<3>(0));
    assert_eq!(o[1][(2, 0)], Puma::link_origin_jacobians(&Q, &p)[1][2][0]);
    assert_eq!(
        Puma::jacobian_dot_qd_na(&q, &qd, &p),
        vector(Puma::jacobian_dot_qd(&Q, &QD, &p))
    );
}

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/puma560.yaml",
    functions = "mass_matrix, inverse_dynamics, inverse_dynamics_derivatives, inverse_mass_matrix, forward_dynamics_derivatives"
)]
struct PumaDerivatives;

/// The derivatives as nalgebra types: rows kept, `∂qdd/∂tau = D⁻¹`, `D⁻¹ D = 1`, and
/// `∂qdd/∂x = −D⁻¹ ∂tau/∂x` at the same state with nalgebra's products.
#[test]
fn derivatives_keep_rows_as_rows() {
    let p = PumaDerivativesParams::default();
    let qdd = [0.5, -0.2, 0.9, -1.4, 0.3, 0.7];
    let (q, qd) = (vector(Q), vector(QD));
    let (dq, dqd) = PumaDerivatives::inverse_dynamics_derivatives(&Q, &QD, &qdd, &p);
    let (ndq, ndqd) = PumaDerivatives::inverse_dynamics_derivatives_na(&q, &qd, &vector(qdd), &p);
    assert_eq!((ndq, ndqd), (matrix(dq), matrix(dqd)));
    assert_eq!(ndq[(1, 2)], dq[1][2]);
    assert!(
        (ndq - ndq.transpose()).abs().max() > 1e-3,
        "∂tau/∂q symmetric here"
    );
    let minv = PumaDerivatives::inverse_mass_matrix_na(&q, &p);
    let product = minv * matrix(PumaDerivatives::mass_matrix(&Q, &p));
    assert!((product - SMatrix::<f64, 6, 6>::identity()).abs().max() < 1e-12);
    let tau = vector(PumaDerivatives::inverse_dynamics(&Q, &QD, &qdd, &p));
    let (fq, fqd, ftau) = PumaDerivatives::forward_dynamics_derivatives_na(&q, &qd, &tau, &p);
    assert!((ftau - minv).abs().max() < 1e-12);
    let scale = |m: &SMatrix<f64, 6, 6>| 1.0 + m.abs().max();
    assert!((fq + minv * ndq).abs().max() < 1e-9 * scale(&fq));
    assert!((fqd + minv * ndqd).abs().max() < 1e-9 * scale(&fqd));
}

#[derive(dynsym::Dynamics)]
#[dynsym(path = "../robots/planar_rr.yaml", functions = "gravity, jacobian")]
struct GravityAndJacobian;

/// A derive of some functions has the extension methods of those (each function has its own
/// extension trait), though not [`DynamicsNalgebra`] or [`KinematicsNalgebra`].
#[test]
fn a_derive_of_some_functions_has_their_extension_methods() {
    let p = GravityAndJacobianParams::default();
    let q = [0.3, -0.7];
    let g = GravityAndJacobian::gravity_na(&vector(q), &p);
    assert_eq!(g, vector(GravityAndJacobian::gravity(&q, &p)));
    let j = GravityAndJacobian::jacobian_na(&vector(q), &p);
    assert_eq!(j, rows(GravityAndJacobian::jacobian(&q, &p)));
}
