//! `dynsym::Robot`: a value owning its parameters; each method is the free function with them.

use dynsym::Robot;

#[derive(dynsym::Dynamics)]
#[dynsym(path = "../robots/planar_rr.yaml")]
struct PlanarRr;

#[derive(dynsym::Dynamics)]
#[dynsym(path = "../robots/planar_rr.yaml", functions = "gravity")]
struct GravityOnly;

const Q: [f64; 2] = [0.4, -1.1];
const QD: [f64; 2] = [0.7, 1.3];
const QDD: [f64; 2] = [-0.2, 0.9];

#[test]
fn methods_are_the_functions_with_the_owned_params() {
    let mut arm = Robot::<PlanarRr, 2>::default();
    assert_eq!(arm.params, PlanarRrParams::default());
    // A payload changed at run time: the methods see it.
    let before = arm.gravity(&Q);
    arm.params.update(|v| v.m2 += 1.5);
    let p = arm.params;
    assert_ne!(arm.gravity(&Q), before);
    assert_eq!(arm.gravity(&Q), PlanarRr::gravity(&Q, &p));
    assert_eq!(arm.mass_matrix(&Q), PlanarRr::mass_matrix(&Q, &p));
    assert_eq!(
        arm.coriolis_matrix(&Q, &QD),
        PlanarRr::coriolis_matrix(&Q, &QD, &p)
    );
    assert_eq!(
        arm.coriolis_torque(&Q, &QD),
        PlanarRr::coriolis_torque(&Q, &QD, &p)
    );
    assert_eq!(
        arm.nonlinear_effects(&Q, &QD),
        PlanarRr::nonlinear_effects(&Q, &QD, &p)
    );
    let tau = arm.inverse_dynamics(&Q, &QD, &QDD);
    assert_eq!(tau, PlanarRr::inverse_dynamics(&Q, &QD, &QDD, &p));
    assert_eq!(
        arm.forward_dynamics(&Q, &QD, &tau),
        PlanarRr::forward_dynamics(&Q, &QD, &tau, &p)
    );
    assert_eq!(
        arm.kinetic_energy(&Q, &QD),
        PlanarRr::kinetic_energy(&Q, &QD, &p)
    );
    assert_eq!(arm.potential_energy(&Q), PlanarRr::potential_energy(&Q, &p));
    // Copy, and Debug shows the parameters.
    let copy = arm;
    assert_eq!(copy.params, arm.params);
    assert!(format!("{arm:?}").starts_with("Robot { params: "));
    assert_eq!(Robot::<PlanarRr, 2>::new(p).params, p);
}

#[test]
fn a_partial_derive_has_just_its_methods() {
    let arm = Robot::<GravityOnly, 2>::default();
    assert_eq!(
        arm.gravity(&Q),
        GravityOnly::gravity(&Q, &GravityOnlyParams::default())
    );
}

/// The planar RR with its parameters named as the generated code names its own inputs: the
/// torques `tau1`, `tau2` (the masses), the base parameters `beta1` (a length), the standard
/// and regrouped parameters `pi1_m` (a length), `rho1_m` (gravity).
#[derive(dynsym::Dynamics)]
#[dynsym(path = "tests/data/colliding_names.yaml", functions = "all")]
struct CollidingNames;

/// The planar RR's inverse dynamics by hand (`MATH.md`), for the parameters of
/// `colliding_names.yaml`.
fn planar_rr_torques(
    v: &CollidingNamesParamValues,
    q: &[f64; 2],
    qd: &[f64; 2],
    qdd: &[f64; 2],
) -> [f64; 2] {
    let (m1, m2, a1, g) = (v.tau1, v.tau2, v.beta1, v.rho1_m);
    let (c2, s2) = (q[1].cos(), q[1].sin());
    let d11 = v.Izz1
        + v.Izz2
        + m1 * v.ac1 * v.ac1
        + m2 * (a1 * a1 + v.ac2 * v.ac2 + 2.0 * a1 * v.ac2 * c2);
    let d12 = v.Izz2 + m2 * (v.ac2 * v.ac2 + a1 * v.ac2 * c2);
    let d22 = v.Izz2 + m2 * v.ac2 * v.ac2;
    let h = m2 * a1 * v.ac2 * s2;
    let g1 = (m1 * v.ac1 + m2 * a1) * g * q[0].cos() + m2 * v.ac2 * g * (q[0] + q[1]).cos();
    let g2 = m2 * v.ac2 * g * (q[0] + q[1]).cos();
    [
        d11 * qdd[0] + d12 * qdd[1] - h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) + g1,
        d12 * qdd[0] + d22 * qdd[1] + h * qd[0] * qd[0] + g2,
    ]
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-9 * (1.0 + y.abs()))
}

fn times<const C: usize>(rows: &[[f64; C]; 2], x: &[f64; C]) -> [f64; 2] {
    rows.map(|r| r.iter().zip(x).map(|(a, b)| a * b).sum())
}

#[test]
fn parameters_named_as_the_generated_inputs_do_not_replace_them() {
    let mut p = CollidingNamesParams::default();
    for change in [0.0, 0.7] {
        p.update(|v| {
            v.tau1 += change;
            v.beta1 += change / 2.0;
            v.rho1_m -= change;
        });
        let expected = planar_rr_torques(p.values(), &Q, &QD, &QDD);
        let tau = CollidingNames::inverse_dynamics(&Q, &QD, &QDD, &p);
        assert!(close(&tau, &expected), "{tau:?} against {expected:?}");
        // forward_dynamics reads its `tau`, not the parameters `tau1`, `tau2`.
        let qdd = CollidingNames::forward_dynamics(&Q, &QD, &tau, &p);
        assert!(close(&qdd, &QDD), "{qdd:?} against {QDD:?}");
        // base_inverse_dynamics reads its `beta`, not the parameter `beta1`.
        let beta = CollidingNames::base_parameters(&p);
        let base = CollidingNames::base_inverse_dynamics(&Q, &QD, &QDD, &beta, &p);
        assert!(close(&base, &expected), "{base:?} against {expected:?}");
        let other = beta.map(|b| 2.0 * b);
        let doubled = CollidingNames::base_inverse_dynamics(&Q, &QD, &QDD, &other, &p);
        assert!(close(&doubled, &expected.map(|t| 2.0 * t)), "{doubled:?}");
        // The regressors differentiate by their own symbols, not by `pi1_m` or `rho1_m`.
        let y = CollidingNames::regressor(&Q, &QD, &QDD, &p);
        let pi = CollidingNames::standard_parameters(&p);
        assert!(close(&times(&y, &pi), &expected), "{:?}", times(&y, &pi));
        let yb = CollidingNames::base_regressor(&Q, &QD, &QDD, &p);
        assert!(
            close(&times(&yb, &beta), &expected),
            "{:?}",
            times(&yb, &beta)
        );
    }
}
