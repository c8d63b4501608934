//! Nanoseconds per call of every generated function of the PUMA 560, the UR5 and the Panda —
//! numeric mode, and for the UR5 and the Panda also with every inertial field a parameter
//! (`symbolic_inertia`: 60 and 70 fields of `Params`) and with those of the last link only (a
//! payload: 10 fields) — against the numeric Newton–Euler
//! (`Rnea::torques`), composite-rigid-body algorithm (`Rnea::mass_matrix_crba`) and gravity
//! (`Rnea::gravity_torque`) in the same run, and `mass_matrix` + `nonlinear_effects` as two
//! calls against `dynamics_terms` as one.
//!
//! `RUSTFLAGS="-C target-cpu=native" cargo bench -p dynsym-tests --bench generated [-- --warm-up-time 1 --measurement-time 2]`
//!
//! Each robot's operation counts are printed once, before its benchmarks. At the end a table
//! prints every function's median with its operation counts, the symbolic mode's ratio to the
//! numeric, and, for scale, Pinocchio 4.1's figures measured on another run of this kind of
//! machine (`PINOCCHIO`; not the same run, so the ratios are indicative). Every call takes the
//! next of 64 precomputed random states, so neither the branch predictor nor the optimiser can
//! settle on one input; inputs and outputs go through `black_box`.

// The UR5's folded URDF numbers include 1.570796… and 3.14159… literals, which the generated
// code does not yet exempt from `clippy::approx_constant`.
#![allow(clippy::approx_constant)]

use criterion::{Criterion, criterion_group, criterion_main};
use dynsym::{Dynamics, Kinematics};
use dynsym_core::codegen::{Functions, OpCounts};
use dynsym_core::expr::Pool;
use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{self, Robot};
use dynsym_tests::{Rng, robots_dir};
use std::path::{Path, PathBuf};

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

#[derive(Dynamics)]
#[dynsym(path = "../robots/ur5.urdf", symbolic_inertia)]
struct Ur5Symbolic;

#[derive(Dynamics)]
#[dynsym(path = "../robots/panda.yaml", symbolic_inertia)]
struct PandaSymbolic;

#[derive(Dynamics)]
#[dynsym(path = "../robots/ur5.urdf", symbolic_inertia = "wrist_3_link")]
struct Ur5Payload;

#[derive(Dynamics)]
#[dynsym(path = "../robots/panda.yaml", symbolic_inertia = "panda_link7")]
struct PandaPayload;

/// Pinocchio 4.1 (header-only, -O3 -march=native, this kind of machine, another run), ns per
/// call: (robot, dynsym function, Pinocchio algorithm, ns).
const PINOCCHIO: &[(&str, &str, &str, f64)] = &[
    ("panda", "mass_matrix", "crba", 400.0),
    ("panda", "coriolis_matrix", "computeCoriolisMatrix", 1950.0),
    ("panda", "gravity", "computeGeneralizedGravity", 520.0),
    ("panda", "nonlinear_effects", "nonLinearEffects", 880.0),
    ("panda", "inverse_dynamics", "rnea", 830.0),
    ("panda", "forward_dynamics", "aba", 1750.0),
    ("panda", "link_poses", "forwardKinematics", 210.0),
    ("panda", "jacobian", "tip Jacobian", 345.0),
    ("ur5", "mass_matrix", "crba", 325.0),
    ("ur5", "coriolis_matrix", "computeCoriolisMatrix", 1600.0),
    ("ur5", "gravity", "computeGeneralizedGravity", 450.0),
    ("ur5", "nonlinear_effects", "nonLinearEffects", 800.0),
    ("ur5", "inverse_dynamics", "rnea", 720.0),
    ("ur5", "forward_dynamics", "aba", 1450.0),
    ("ur5", "link_poses", "forwardKinematics", 180.0),
    ("ur5", "jacobian", "tip Jacobian", 292.0),
];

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

/// The operation counts of every generated function (and of `Params::new`, as `prepare`).
fn op_counts(robot: &Robot, mode: Mode, label: &str) -> Vec<(String, OpCounts)> {
    let mut pool = Pool::new();
    let functions = Functions::new(&mut pool, robot, mode).expect("generates");
    let mut programs = functions.programs(&pool);
    programs.iter_mut().for_each(|p| p.batch_trig());
    let mut out: Vec<(String, OpCounts)> = programs
        .iter()
        .map(|p| (p.name.to_owned(), p.counts()))
        .collect();
    if let Some(p) = functions.prepare_program(&pool) {
        out.push(("Params::new".to_owned(), p.counts()));
    }
    eprintln!(
        "{label} ({}, {} DOF, {} parameters, {} prepared): operation counts",
        robot.name,
        robot.dof(),
        functions.params.len(),
        functions.hoisted.slots.len()
    );
    for (name, c) in &out {
        eprintln!("  {name:<22} {c} ({} arithmetic)", c.arithmetic());
    }
    out
}

fn bench_robot<R: Dynamics<N> + Kinematics<N>, const N: usize>(
    c: &mut Criterion,
    label: &str,
    robot: &Robot,
    mode: Mode,
    numeric_rnea: bool,
) -> Vec<(String, OpCounts)> {
    assert_eq!(robot.dof(), N, "{label}");
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let counts = op_counts(robot, mode, label);
    let states = states::<N>(&rnea);
    let p = R::Params::default();
    let mut group = c.benchmark_group(label);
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
    cycle(&mut group, "dynamics_terms", &states, |s| {
        R::dynamics_terms(&s.q, &s.qd, &p)
    });
    cycle(&mut group, "mass_matrix+nonlinear_effects", &states, |s| {
        (
            R::mass_matrix(&s.q, &p),
            R::nonlinear_effects(&s.q, &s.qd, &p),
        )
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
    cycle(&mut group, "link_poses", &states, |s| {
        R::link_poses(&s.q, &p)
    });
    cycle(&mut group, "link_origin_jacobians", &states, |s| {
        R::link_origin_jacobians(&s.q, &p)
    });
    cycle(&mut group, "frame_pose", &states, |s| {
        R::frame_pose(&s.q, &p)
    });
    cycle(&mut group, "jacobian", &states, |s| R::jacobian(&s.q, &p));
    cycle(&mut group, "jacobian_dot_qd", &states, |s| {
        R::jacobian_dot_qd(&s.q, &s.qd, &p)
    });
    if mode == Mode::Symbolic {
        cycle(&mut group, "Params::new", &states, |_| R::Params::default());
    }
    if numeric_rnea {
        cycle(&mut group, "rnea", &states, |s| {
            rnea.torques(&s.q_vec, &s.qd_vec, &s.qdd_vec)
        });
        cycle(&mut group, "crba", &states, |s| {
            rnea.mass_matrix_crba(&s.q_vec)
        });
        cycle(&mut group, "rnea_gravity", &states, |s| {
            rnea.gravity_torque(&s.q_vec)
        });
    }
    group.finish();
    counts
}

/// Where this run's criterion results go (and are read back for the table).
fn output_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"),
        PathBuf::from,
    );
    target.join("criterion")
}

/// The median of one benchmark of this run, ns.
fn median(group: &str, id: &str) -> Option<f64> {
    let id = id.replace(['/', ':'], "_");
    let path = output_dir()
        .join(group)
        .join(id)
        .join("new")
        .join("estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v["median"]["point_estimate"].as_f64()
}

fn load(file: &str) -> Robot {
    robot::load(&robots_dir().join(file)).unwrap_or_else(|e| panic!("{e}"))
}

/// A benchmark function of one robot type.
type Bench = fn(&mut Criterion, &str, &Robot, Mode, bool) -> Counts;

fn bench(c: &mut Criterion) {
    let puma = load("puma560.yaml");
    let ur5 = load("ur5.urdf");
    let panda = load("panda.yaml");
    let mut table = Vec::new();
    bench_robot::<Puma560, 6>(c, "puma560", &puma, Mode::Numeric, true);
    let robots: [(&str, &Robot, &str, [Bench; 3]); 2] = [
        (
            "ur5",
            &ur5,
            "wrist_3_link",
            [
                bench_robot::<Ur5, 6>,
                bench_robot::<Ur5Symbolic, 6>,
                bench_robot::<Ur5Payload, 6>,
            ],
        ),
        (
            "panda",
            &panda,
            "panda_link7",
            [
                bench_robot::<Panda, 7>,
                bench_robot::<PandaSymbolic, 7>,
                bench_robot::<PandaPayload, 7>,
            ],
        ),
    ];
    for (name, robot, last, [numeric, symbolic, payload]) in robots {
        let n = numeric(c, name, robot, Mode::Numeric, true);
        let s = symbolic(
            c,
            &format!("{name}_symbolic"),
            &robot.with_symbolic_inertia(),
            Mode::Symbolic,
            false,
        );
        let payload_robot = robot.with_symbolic_inertia_of(&[last]).unwrap();
        let p = payload(
            c,
            &format!("{name}_payload"),
            &payload_robot,
            Mode::Symbolic,
            false,
        );
        table.push((name, [n, s, p]));
    }
    print_table(&table);
}

type Counts = Vec<(String, OpCounts)>;

/// The modes of the table: numeric, every inertial field symbolic, the last link's symbolic.
const MODES: [&str; 3] = ["", "_symbolic", "_payload"];

fn print_table(table: &[(&str, [Counts; 3])]) {
    let count = |c: &Counts, f: &str| {
        c.iter().find(|(n, _)| n == f).map_or_else(
            || "–".to_owned(),
            |(_, c)| format!("{}/{}/{}", c.mul, c.add, c.trig),
        )
    };
    let ns = |x: Option<f64>| x.map_or_else(|| "–".to_owned(), |x| format!("{x:.0}"));
    println!();
    println!(
        "| robot | function | numeric ns | mul/add/trig | all inertia symbolic ns (ratio) | mul/add/trig | last link symbolic ns (ratio) | mul/add/trig | Pinocchio (other run) ns | Pinocchio / numeric |"
    );
    println!("| --- | --- | ---: | --- | ---: | --- | ---: | --- | --- | ---: |");
    for (robot, counts) in table {
        let mut names: Vec<String> = counts[0].iter().map(|(n, _)| n.clone()).collect();
        names.push("mass_matrix+nonlinear_effects".to_owned());
        names.push("Params::new".to_owned());
        for f in names {
            let t: Vec<Option<f64>> = MODES
                .iter()
                .map(|m| median(&format!("{robot}{m}"), &f))
                .collect();
            let with_ratio = |k: usize| match (t[0], t[k]) {
                (Some(a), Some(b)) => format!("{b:.0} ({:.2})", b / a),
                (_, b) => ns(b),
            };
            let (pin, pin_ratio) = PINOCCHIO.iter().find(|p| p.0 == *robot && p.1 == f).map_or(
                (String::new(), String::new()),
                |p| {
                    (
                        format!("{} {:.0}", p.2, p.3),
                        t[0].map_or_else(String::new, |t| format!("{:.1}×", p.3 / t)),
                    )
                },
            );
            println!(
                "| {robot} | {f} | {} | {} | {} | {} | {} | {} | {pin} | {pin_ratio} |",
                ns(t[0]),
                count(&counts[0], &f),
                with_ratio(1),
                count(&counts[1], &f),
                with_ratio(2),
                count(&counts[2], &f),
            );
        }
    }
}

fn config() -> Criterion {
    Criterion::default().output_directory(&output_dir())
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench
}
criterion_main!(benches);
