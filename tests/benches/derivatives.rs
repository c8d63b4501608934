//! Nanoseconds per call of the generated derivatives of the dynamics (issue 14) of the UR5, the
//! Panda and the KUKA iiwa 14 (numeric mode; the iiwa is the arm of Pinocchio's published
//! generated-code figures: 1.4 µs, 2.5 µs and 0.5 µs on a 3.8 GHz desktop): `inverse_dynamics_derivatives`, `forward_dynamics_derivatives` and
//! `inverse_mass_matrix`, against, in the same run, what a user has without them — forward
//! differences of the generated `inverse_dynamics` (`2N + 1` calls for `∂tau/∂q` and
//! `∂tau/∂qd`) and of the generated `forward_dynamics` — and the numeric code (forward
//! differences of the `Vec`-based Newton–Euler and of its CRBA + LU forward dynamics; its CRBA
//! and an LU inverse for `D⁻¹`). For scale, Pinocchio 4.1 (another run of this kind of machine, ns, Panda / UR5):
//! `computeRNEADerivatives` 3,040 / 2,620, `computeABADerivatives` 4,440 / 3,690,
//! `computeMinverse` 1,160 / 970.
//!
//! `RUSTFLAGS="-C target-cpu=native" cargo bench -p dynsym-tests --bench derivatives`

#![allow(clippy::approx_constant)]

use criterion::{Criterion, criterion_group, criterion_main};
use dynsym_tests::robots_dir;

mod common;
use common::{State, cycle, states};

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    numeric,
    functions = "inverse_dynamics, forward_dynamics, inverse_dynamics_derivatives, forward_dynamics_derivatives, inverse_mass_matrix"
)]
struct Ur5;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/panda.yaml",
    numeric,
    functions = "inverse_dynamics, forward_dynamics, inverse_dynamics_derivatives, forward_dynamics_derivatives, inverse_mass_matrix"
)]
struct Panda;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/iiwa14.urdf",
    numeric,
    functions = "inverse_dynamics, forward_dynamics, inverse_dynamics_derivatives, forward_dynamics_derivatives, inverse_mass_matrix"
)]
struct Iiwa;

/// `(∂y/∂q, ∂y/∂qd)` by forward differences of `y = f(q, qd, x)` (the inverse dynamics at
/// `x = qdd`, the forward dynamics at `x = tau`): `2N + 1` calls.
fn differences<const N: usize>(
    f: impl Fn(&[f64; N], &[f64; N], &[f64; N]) -> [f64; N],
    s: &State<N>,
    x: &[f64; N],
) -> ([[f64; N]; N], [[f64; N]; N]) {
    let h = 1e-7;
    let t0 = f(&s.q, &s.qd, x);
    let (mut a, mut b) = ([[0.0; N]; N], [[0.0; N]; N]);
    for j in 0..N {
        let mut q = s.q;
        q[j] += h;
        let t = f(&q, &s.qd, x);
        let mut qd = s.qd;
        qd[j] += h;
        let u = f(&s.q, &qd, x);
        for i in 0..N {
            a[i][j] = (t[i] - t0[i]) / h;
            b[i][j] = (u[i] - t0[i]) / h;
        }
    }
    (a, b)
}

macro_rules! group {
    ($c:expr, $name:literal, $robot:ident, $params:ident, $n:literal, $file:literal) => {{
        let robot = dynsym_core::robot::load(&robots_dir().join($file)).unwrap();
        let rnea = dynsym_core::rnea::Rnea::new(&robot, &robot.parameter_values());
        let s = states::<$n>(0xd3);
        let p = $params::default();
        let tau: Vec<[f64; $n]> = s
            .iter()
            .map(|s| $robot::inverse_dynamics(&s.q, &s.qd, &s.qdd, &p))
            .collect();
        let with_tau: Vec<(&State<$n>, [f64; $n])> = s.iter().zip(tau).collect();
        let mut group = $c.benchmark_group($name);
        cycle(&mut group, "inverse_dynamics_derivatives", &s, |s| {
            $robot::inverse_dynamics_derivatives(&s.q, &s.qd, &s.qdd, &p)
        });
        cycle(&mut group, "differences of inverse_dynamics", &s, |s| {
            differences(
                |q, qd, qdd| $robot::inverse_dynamics(q, qd, qdd, &p),
                s,
                &s.qdd,
            )
        });
        cycle(
            &mut group,
            "numeric differences of the Newton–Euler",
            &s,
            |s| {
                let f = |q: &[f64; $n], qd: &[f64; $n], qdd: &[f64; $n]| -> [f64; $n] {
                    rnea.torques(q, qd, qdd).try_into().unwrap()
                };
                differences(f, s, &s.qdd)
            },
        );
        cycle(
            &mut group,
            "forward_dynamics_derivatives",
            &with_tau,
            |(s, tau)| $robot::forward_dynamics_derivatives(&s.q, &s.qd, tau, &p),
        );
        cycle(
            &mut group,
            "differences of forward_dynamics",
            &with_tau,
            |(s, tau)| {
                differences(
                    |q, qd, tau| $robot::forward_dynamics(q, qd, tau, &p),
                    s,
                    tau,
                )
            },
        );
        cycle(
            &mut group,
            "numeric differences of the forward dynamics",
            &with_tau,
            |(s, tau)| {
                let f = |q: &[f64; $n], qd: &[f64; $n], tau: &[f64; $n]| -> [f64; $n] {
                    dynsym_tests::forward_dynamics(&rnea, q, qd, tau)
                        .try_into()
                        .unwrap()
                };
                differences(f, s, tau)
            },
        );
        cycle(&mut group, "inverse_mass_matrix", &s, |s| {
            $robot::inverse_mass_matrix(&s.q, &p)
        });
        cycle(&mut group, "numeric crba + LU inverse", &s, |s| {
            let d = rnea.mass_matrix_crba(&s.q);
            nalgebra::DMatrix::from_fn($n, $n, |i, j| d[i][j]).try_inverse()
        });
        cycle(&mut group, "inverse_dynamics", &s, |s| {
            $robot::inverse_dynamics(&s.q, &s.qd, &s.qdd, &p)
        });
        group.finish();
    }};
}

fn bench(c: &mut Criterion) {
    for (name, file) in [
        ("ur5", "ur5.urdf"),
        ("panda", "panda.yaml"),
        ("iiwa", "iiwa14.urdf"),
    ] {
        let robot = dynsym_core::robot::load(&robots_dir().join(file)).unwrap();
        let mut pool = dynsym_core::expr::Pool::new();
        let options = dynsym_core::codegen::Options {
            selection: dynsym_core::codegen::select(
                "inverse_dynamics, forward_dynamics, inverse_dynamics_derivatives, forward_dynamics_derivatives, inverse_mass_matrix",
            )
            .unwrap(),
            ..dynsym_core::codegen::Options::new(dynsym_core::kinematics::Mode::Numeric)
        };
        let functions = dynsym_core::codegen::Functions::with(&mut pool, &robot, &options).unwrap();
        for p in functions.programs(&pool) {
            eprintln!("{name} {:<30} {}", p.name, p.counts());
        }
    }
    group!(c, "ur5", Ur5, Ur5Params, 6, "ur5.urdf");
    group!(c, "panda", Panda, PandaParams, 7, "panda.yaml");
    group!(c, "iiwa", Iiwa, IiwaParams, 7, "iiwa14.urdf");
}

criterion_group!(benches, bench);
criterion_main!(benches);
