//! Nanoseconds per call of the generated joint-torque regressor `Y(q, qd, qdd)` and base
//! regressor `Y_b` of the UR5 and the Panda (numeric mode) against the generated `inverse_dynamics` and the tape evaluator of
//! the same expressions (`NumericRegressor`, what `dynsym identify` uses) in the same run; for
//! scale, Pinocchio 4.1's `computeJointTorqueRegressor` on another run of this kind of machine
//! (Panda 1,580 ns, UR5 1,230 ns).
//!
//! `RUSTFLAGS="-C target-cpu=native" cargo bench -p dynsym-tests --bench regressor`

// The UR5's folded URDF numbers include 1.570796… and 3.14159… literals.
#![allow(clippy::approx_constant)]

use criterion::{Criterion, criterion_group, criterion_main};
use dynsym_core::regressor::NumericRegressor;
use dynsym_tests::robots_dir;

mod common;
use common::{cycle, states};

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    numeric,
    functions = "regressor, base_regressor, inverse_dynamics"
)]
struct Ur5;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/panda.yaml",
    numeric,
    functions = "regressor, base_regressor, inverse_dynamics"
)]
struct Panda;

fn bench(c: &mut Criterion) {
    let ur5 = dynsym_core::robot::load(&robots_dir().join("ur5.urdf")).unwrap();
    let panda = dynsym_core::robot::load(&robots_dir().join("panda.yaml")).unwrap();
    for (name, robot) in [("ur5", &ur5), ("panda", &panda)] {
        let mut pool = dynsym_core::expr::Pool::new();
        let options = dynsym_core::codegen::Options {
            selection: dynsym_core::codegen::select("regressor, base_regressor, inverse_dynamics")
                .unwrap(),
            ..dynsym_core::codegen::Options::new(dynsym_core::kinematics::Mode::Numeric)
        };
        let functions = dynsym_core::codegen::Functions::with(&mut pool, robot, &options).unwrap();
        for p in functions.programs(&pool) {
            eprintln!("{name} {:<18} {}", p.name, p.counts());
        }
    }
    let tape6 = NumericRegressor::new(&ur5);
    let s6 = states::<6>(0x7e9);
    let p6 = Ur5Params::default();
    let mut group = c.benchmark_group("ur5");
    cycle(&mut group, "regressor", &s6, |s| {
        Ur5::regressor(&s.q, &s.qd, &s.qdd, &p6)
    });
    cycle(&mut group, "base_regressor", &s6, |s| {
        Ur5::base_regressor(&s.q, &s.qd, &s.qdd, &p6)
    });
    cycle(&mut group, "inverse_dynamics", &s6, |s| {
        Ur5::inverse_dynamics(&s.q, &s.qd, &s.qdd, &p6)
    });
    cycle(&mut group, "regressor_tape", &s6, |s| {
        tape6.at(&s.q, &s.qd, &s.qdd)
    });
    group.finish();
    let tape7 = NumericRegressor::new(&panda);
    let s7 = states::<7>(0x7e9);
    let p7 = PandaParams::default();
    let mut group = c.benchmark_group("panda");
    cycle(&mut group, "regressor", &s7, |s| {
        Panda::regressor(&s.q, &s.qd, &s.qdd, &p7)
    });
    cycle(&mut group, "base_regressor", &s7, |s| {
        Panda::base_regressor(&s.q, &s.qd, &s.qdd, &p7)
    });
    cycle(&mut group, "inverse_dynamics", &s7, |s| {
        Panda::inverse_dynamics(&s.q, &s.qd, &s.qdd, &p7)
    });
    cycle(&mut group, "regressor_tape", &s7, |s| {
        tape7.at(&s.q, &s.qd, &s.qdd)
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
