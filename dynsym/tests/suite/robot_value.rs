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
