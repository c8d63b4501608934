//! Nanoseconds per call of every generated function (numeric mode) of the PUMA 560, the UR5
//! and the Panda, against the numeric Newton–Euler (`Rnea::torques`), composite-rigid-body
//! algorithm (`Rnea::mass_matrix_crba`) and gravity (`Rnea::gravity_torque`) in the same run.
//!
//! `cargo bench -p dynsym-tests --bench generated [-- --warm-up-time 1 --measurement-time 2]`
//!
//! Each robot's operation counts are printed once, before its benchmarks. Every call takes the
//! next of 64 precomputed random states, so neither the branch predictor nor the optimiser can
//! settle on one input; inputs and outputs go through `black_box`.

// The UR5's folded URDF numbers include 1.570796… and 3.14159… literals, which the generated
// code does not yet exempt from `clippy::approx_constant`.
#![allow(clippy::approx_constant)]

use criterion::{Criterion, criterion_group, criterion_main};
use dynsym::Dynamics;
use dynsym_core::codegen::Functions;
use dynsym_core::expr::Pool;
use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot;
use dynsym_tests::{Rng, robots_dir};

mod common;
use common::{STATES, cycle};

#[derive(Dynamics)]
#[dynsym(path = "../robots/puma560.yaml", numeric)]
struct Puma560;

#[derive(Dynamics)]
#[dynsym(path = "../robots/ur5.urdf", numeric)]
struct Ur5;

#[derive(Dynamics)]
#[dynsym(path = "../robots/panda.yaml", numeric)]
struct Panda;

/// One random state, as arrays for the generated code and as vectors for the RNEA.
struct State<const N: usize> {
    q: [f64; N],
    qd: [f64; N],
    qdd: [f64; N],
    tau: [f64; N],
    q_vec: Vec<f64>,
    qd_vec: Vec<f64>,
    qdd_vec: Vec<f64>,
}

fn states<const N: usize>(rnea: &Rnea) -> Vec<State<N>> {
    let mut rng = Rng::new(0xbe9c ^ N as u64);
    (0..STATES)
        .map(|_| {
            let q_vec = rng.vector(N, std::f64::consts::PI);
            let qd_vec = rng.vector(N, 2.0);
            let qdd_vec = rng.vector(N, 3.0);
            let tau = rnea.torques(&q_vec, &qd_vec, &qdd_vec);
            State {
                q: q_vec.clone().try_into().unwrap(),
                qd: qd_vec.clone().try_into().unwrap(),
                qdd: qdd_vec.clone().try_into().unwrap(),
                tau: tau.try_into().unwrap(),
                q_vec,
                qd_vec,
                qdd_vec,
            }
        })
        .collect()
}

fn bench_robot<R: Dynamics<N>, const N: usize>(c: &mut Criterion, name: &str, file: &str) {
    let robot = robot::load(&robots_dir().join(file)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(robot.dof(), N, "{file}");
    let rnea = Rnea::new(&robot, &robot.parameter_values());

    let mut pool = Pool::new();
    let functions = Functions::new(&mut pool, &robot, Mode::Numeric).expect("generates");
    eprintln!("{name} ({file}, {N} DOF, numeric): operation counts");
    for program in functions.programs(&pool) {
        let counts = program.counts();
        eprintln!(
            "  {:<17} {counts} ({} arithmetic)",
            program.name,
            counts.arithmetic()
        );
    }

    let states = states::<N>(&rnea);
    let p = R::Params::default();
    let mut group = c.benchmark_group(name);
    cycle(&mut group, "mass_matrix", &states, |s| {
        R::mass_matrix(&s.q, &p)
    });
    cycle(&mut group, "coriolis_matrix", &states, |s| {
        R::coriolis_matrix(&s.q, &s.qd, &p)
    });
    cycle(&mut group, "coriolis_torque", &states, |s| {
        R::coriolis_torque(&s.q, &s.qd, &p)
    });
    cycle(&mut group, "gravity", &states, |s| R::gravity(&s.q, &p));
    cycle(&mut group, "nonlinear_effects", &states, |s| {
        R::nonlinear_effects(&s.q, &s.qd, &p)
    });
    cycle(&mut group, "inverse_dynamics", &states, |s| {
        R::inverse_dynamics(&s.q, &s.qd, &s.qdd, &p)
    });
    cycle(&mut group, "forward_dynamics", &states, |s| {
        R::forward_dynamics(&s.q, &s.qd, &s.tau, &p)
    });
    cycle(&mut group, "kinetic_energy", &states, |s| {
        R::kinetic_energy(&s.q, &s.qd, &p)
    });
    cycle(&mut group, "potential_energy", &states, |s| {
        R::potential_energy(&s.q, &p)
    });
    cycle(&mut group, "rnea", &states, |s| {
        rnea.torques(&s.q_vec, &s.qd_vec, &s.qdd_vec)
    });
    cycle(&mut group, "crba", &states, |s| {
        rnea.mass_matrix_crba(&s.q_vec)
    });
    cycle(&mut group, "rnea_gravity", &states, |s| {
        rnea.gravity_torque(&s.q_vec)
    });
    group.finish();
}

fn bench(c: &mut Criterion) {
    bench_robot::<Puma560, 6>(c, "puma560", "puma560.yaml");
    bench_robot::<Ur5, 6>(c, "ur5", "ur5.urdf");
    bench_robot::<Panda, 7>(c, "panda", "panda.yaml");
}

criterion_group!(benches, bench);
criterion_main!(benches);
