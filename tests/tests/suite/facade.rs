//! The `dynsym` crate's table of functions (from which its traits, the `Robot` methods and the
//! nalgebra extension traits are written) and the code generator's catalogue agree: the same
//! functions in the same order, with the same traits and groups, and a derive of every function
//! implements every trait.

use dynsym::{
    BaseInverseDynamics, BaseParameters, BaseRegressor, CoriolisMatrix, CoriolisTorque, Dynamics,
    DynamicsTerms, ForwardDynamics, ForwardDynamicsDerivatives, FramePose, Friction, Gravity,
    InverseDynamics, InverseDynamicsDerivatives, InverseMassMatrix, Jacobian, JacobianDotQd,
    Kinematics, KineticEnergy, LinkOriginJacobians, LinkPoses, MassMatrix, NonlinearEffects,
    PotentialEnergy, Regressor, StandardParameters,
};
use dynsym_core::codegen::catalogue::{CATALOGUE, Group, OnlyIf};

#[test]
fn the_facade_lists_the_catalogue_in_order() {
    let catalogue: Vec<(&str, &str, String)> = CATALOGUE
        .iter()
        .map(|s| (s.name, s.trait_name, format!("{:?}", s.group)))
        .collect();
    let facade: Vec<(&str, &str, String)> = dynsym::FUNCTIONS
        .iter()
        .map(|(name, trait_name, group)| (*name, *trait_name, (*group).to_owned()))
        .collect();
    assert_eq!(facade, catalogue);
}

/// A robot with friction, so that `all` includes `friction`.
#[derive(dynsym::Dynamics)]
#[dynsym(path = "data/synthetic/planar_rr_drives.yaml", functions = "all")]
struct Every;

/// Compiles only for a robot with every function's trait.
fn every_trait<R, const N: usize>()
where
    R: MassMatrix<N>
        + CoriolisMatrix<N>
        + CoriolisTorque<N>
        + Gravity<N>
        + Friction<N>
        + NonlinearEffects<N>
        + DynamicsTerms<N>
        + InverseDynamics<N>
        + ForwardDynamics<N>
        + KineticEnergy<N>
        + PotentialEnergy<N>
        + Regressor<N>
        + StandardParameters<N>
        + BaseRegressor<N>
        + BaseParameters<N>
        + BaseInverseDynamics<N>
        + InverseDynamicsDerivatives<N>
        + InverseMassMatrix<N>
        + ForwardDynamicsDerivatives<N>
        + LinkPoses<N>
        + LinkOriginJacobians<N>
        + FramePose<N>
        + Jacobian<N>
        + JacobianDotQd<N>
        + Dynamics<N>
        + Kinematics<N>,
{
}

#[test]
fn a_derive_of_every_function_implements_every_trait() {
    every_trait::<Every, 2>();
    // One bound per catalogue entry above, and the umbrella traits' members are the dynamics
    // (but the functions only some robots have) and the kinematics.
    assert_eq!(CATALOGUE.len(), 24);
    let dynamics: Vec<&str> = CATALOGUE
        .iter()
        .filter(|s| s.group == Group::Dynamics && s.only_if == OnlyIf::Always)
        .map(|s| s.trait_name)
        .collect();
    assert_eq!(dynamics.len(), 10, "{dynamics:?}");
}

/// The identification traits' associated counts size their results, and the generic calls
/// agree with the inherent ones.
#[test]
fn the_identification_traits_carry_their_parameter_counts() {
    let p = EveryParams::default();
    let (q, qd, qdd) = ([0.3, -0.7], [0.9, 0.4], [-0.2, 1.1]);
    // Ten per link, then armature, viscous and Coulomb friction per joint.
    assert_eq!(<Every as Regressor<2>>::PARAMETERS, 26);
    assert_eq!(<Every as StandardParameters<2>>::PARAMETERS, 26);
    let b = <Every as BaseParameters<2>>::PARAMETERS;
    assert_eq!(<Every as BaseRegressor<2>>::PARAMETERS, b);
    assert_eq!(<Every as BaseInverseDynamics<2>>::PARAMETERS, b);
    fn torques<
        R: BaseParameters<N> + BaseInverseDynamics<N, Beta = <R as BaseParameters<N>>::Output>,
        const N: usize,
    >(
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
        p: &R::Params,
    ) -> [f64; N] {
        R::base_inverse_dynamics(q, qd, qdd, &R::base_parameters(p), p)
    }
    let tau = torques::<Every, 2>(&q, &qd, &qdd, &p);
    let expected = Every::inverse_dynamics(&q, &qd, &qdd, &p);
    for i in 0..2 {
        assert!(
            (tau[i] - expected[i]).abs() <= 1e-9 * (1.0 + expected[i].abs()),
            "{tau:?} {expected:?}"
        );
    }
    let y = <Every as Regressor<2>>::regressor(&q, &qd, &qdd, &p);
    assert_eq!(y, Every::regressor(&q, &qd, &qdd, &p));
    let arm = dynsym::Robot::<Every, 2>::default();
    assert_eq!(arm.standard_parameters(), Every::standard_parameters(&p));
}

/// The supertraits of `pub trait NAME<const N: usize>:` in the `dynsym` crate's source.
fn supertraits(name: &str) -> Vec<String> {
    let src = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../dynsym/src/lib.rs"))
        .unwrap();
    let head = format!("pub trait {name}<const N: usize>:");
    let start = src
        .find(&head)
        .unwrap_or_else(|| panic!("`{head}` in dynsym/src/lib.rs"))
        + head.len();
    let end = start + src[start..].find('{').unwrap();
    src[start..end]
        .split('+')
        .map(|t| t.trim().trim_end_matches("<N>").to_owned())
        .collect()
}

/// The umbrella traits `Dynamics` and `Kinematics`, written by hand, have exactly the members
/// the catalogue's groups give them: the dynamics functions every robot has, and the
/// kinematics, in catalogue order.
#[test]
fn the_umbrella_traits_are_the_catalogues_groups() {
    let group = |g: Group| -> Vec<String> {
        CATALOGUE
            .iter()
            .filter(|s| s.group == g && s.only_if == OnlyIf::Always)
            .map(|s| s.trait_name.to_owned())
            .collect()
    };
    assert_eq!(supertraits("Dynamics"), group(Group::Dynamics));
    assert_eq!(supertraits("Kinematics"), group(Group::Kinematics));
}
