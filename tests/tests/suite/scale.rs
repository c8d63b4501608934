//! Scale (issue 9): the generated functions of long and random chains, from the compact forms,
//! against the numeric Newton–Euler; node counts that grow polynomially with the joints.

use dynsym_core::codegen::{Arg, Functions, Options};
use dynsym_core::expr::{Pool, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{Robot, yaml};
use dynsym_tests::{Rng, entry_err, planar_chain, random_chain};

const TOLERANCE: f64 = 1e-9;

fn parse(text: &str, name: &str) -> Robot {
    yaml::parse(text, name).unwrap_or_else(|e| panic!("{e}"))
}

/// Every generated function at `states` random states against the Newton–Euler, per entry
/// ([`entry_err`]): `D` by
/// columns, `C qd`, `g`, `C qd + g`, `tau`, `forward_dynamics` through `tau`, `C` through
/// `C qd` and `½ qdᵀ D qd` for the kinetic energy.
fn check(robot: &Robot, seed: u64, states: usize) {
    let mut pool = Pool::new();
    let f = Functions::with(&mut pool, robot, &Options::new(Mode::Numeric))
        .unwrap_or_else(|e| panic!("{}: {e}", robot.name));
    let n = robot.dof();
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let tapes: Vec<(&str, Tape)> = f
        .functions
        .iter()
        .map(|g| (g.name, Tape::new(&pool, &g.roots)))
        .collect();
    let mut rng = Rng::new(seed);
    for _ in 0..states {
        let (q, qd, qdd) = (rng.vector(n, 2.0), rng.vector(n, 1.5), rng.vector(n, 2.0));
        let tau = rnea.torques(&q, &qd, &qdd);
        let values = f.inputs(
            &pool,
            &[
                (Arg::Q, &q),
                (Arg::Qd, &qd),
                (Arg::Qdd, &qdd),
                (Arg::Tau, &tau),
            ],
        );
        let get = |name: &str| {
            tapes
                .iter()
                .find(|t| t.0 == name)
                .unwrap_or_else(|| panic!("{name}"))
                .1
                .eval(&values)
        };
        let rows = rnea.mass_matrix(&q);
        let d: Vec<f64> = rows.concat();
        let cqd = rnea.coriolis_torque(&q, &qd);
        let bias = rnea.torques(&q, &qd, &vec![0.0; n]);
        let c = get("coriolis_matrix");
        let c_qd: Vec<f64> = (0..n)
            .map(|k| (0..n).map(|j| c[k * n + j] * qd[j]).sum())
            .collect();
        let kinetic = dynsym_tests::kinetic_energy(&rows, &qd);
        let checks = [
            ("mass_matrix", entry_err(&get("mass_matrix"), &d)),
            ("coriolis_torque", entry_err(&get("coriolis_torque"), &cqd)),
            ("coriolis_matrix · qd", entry_err(&c_qd, &cqd)),
            (
                "gravity",
                entry_err(&get("gravity"), &rnea.gravity_torque(&q)),
            ),
            (
                "nonlinear_effects",
                entry_err(&get("nonlinear_effects"), &bias),
            ),
            (
                "inverse_dynamics",
                entry_err(&get("inverse_dynamics"), &tau),
            ),
            (
                "forward_dynamics",
                entry_err(&get("forward_dynamics"), &qdd),
            ),
            (
                "kinetic_energy",
                entry_err(&get("kinetic_energy"), &[kinetic]),
            ),
        ];
        // g = ∂P/∂q, by central differences of the generated potential energy.
        let potential = tapes.iter().find(|t| t.0 == "potential_energy").expect("P");
        let q_symbols = &f.symbols.iter().find(|s| s.0 == Arg::Q).expect("q").1;
        let step = 1e-6;
        let dp: Vec<f64> = (0..n)
            .map(|i| {
                let mut v = values.clone();
                v[q_symbols[i].index()] += step;
                let up = potential.1.eval(&v)[0];
                v[q_symbols[i].index()] -= 2.0 * step;
                (up - potential.1.eval(&v)[0]) / (2.0 * step)
            })
            .collect();
        let e = entry_err(&dp, &rnea.gravity_torque(&q));
        assert!(e <= 1e-6, "{}: ∂P/∂q off g by {e:e}", robot.name);
        for (name, err) in checks {
            assert!(
                err <= TOLERANCE,
                "{} ({n} joints, seed {seed}): {name} off by {err:e}",
                robot.name
            );
        }
    }
}

#[test]
fn random_chains_of_2_to_20_joints_agree_with_newton_euler() {
    for n in 2..=20 {
        for seed in 0..2 {
            let seed = 1000 * n as u64 + seed;
            let robot = parse(&random_chain(n, seed), "random.yaml");
            assert!(
                robot
                    .links
                    .iter()
                    .any(|l| l.joint.kind == dynsym_core::robot::JointKind::Revolute)
            );
            check(&robot, seed, 3);
        }
    }
}

#[test]
fn synthetic_robots_agree_with_newton_euler() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic");
    let hard = dynsym_core::robot::load(&dir.join("hard.yaml")).unwrap();
    check(&hard, 11, 5);
    let locked = dynsym_core::robot::LoadOptions {
        lock: vec![("side_joint".into(), 0.7)],
        ..Default::default()
    };
    let urdf = dynsym_core::robot::load_with(&dir.join("hard.urdf"), &locked).unwrap();
    check(&urdf, 12, 5);
}

#[test]
fn long_planar_chains_agree_with_newton_euler() {
    for n in [13, 20, 40] {
        check(&parse(&planar_chain(n), "planar.yaml"), n as u64, 2);
    }
}

/// The nodes of one function's expressions on an `n`-link planar chain, and their cost
/// (operations of the generated code, which also counts a long sum's every term).
fn nodes(n: usize, name: &str) -> (usize, usize) {
    let robot = parse(&planar_chain(n), "planar.yaml");
    let mut pool = Pool::new();
    let options = Options {
        selection: dynsym_core::codegen::select(name).unwrap(),
        ..Options::new(Mode::Numeric)
    };
    let f = Functions::with(&mut pool, &robot, &options).unwrap();
    let roots = &f.functions[0].roots;
    (
        pool.count_nodes(roots),
        dynsym_core::codegen::cost(&pool, roots),
    )
}

#[test]
fn node_counts_grow_polynomially_with_the_joints() {
    // From 20 to 40 links: at most ×4.6 (n²) for the matrices, ×2.6 (n, with the angle sums'
    // n² additions) for the rest; the expanded algebra multiplies by thousands.
    for (name, most) in [
        ("mass_matrix", 4.6),
        ("coriolis_matrix", 4.6),
        ("gravity", 4.6),
        ("nonlinear_effects", 4.6),
        ("inverse_dynamics", 4.6),
        ("forward_dynamics", 4.6),
        ("kinetic_energy", 4.6),
        ("potential_energy", 2.6),
    ] {
        let (small, large) = (nodes(20, name), nodes(40, name));
        for (what, a, b) in [("nodes", small.0, large.0), ("cost", small.1, large.1)] {
            let ratio = b as f64 / a as f64;
            assert!(
                ratio <= most,
                "{name}: {what} {a} at 20 links, {b} at 40 (×{ratio:.2}, at most ×{most})"
            );
        }
    }
}

/// The operations of one generated function of a robot (numeric).
fn operations(robot: &Robot, name: &str) -> usize {
    let mut pool = Pool::new();
    let options = Options {
        selection: dynsym_core::codegen::select(name).unwrap(),
        ..Options::new(Mode::Numeric)
    };
    let f = Functions::with(&mut pool, robot, &options).unwrap();
    f.programs(&pool)[0].counts().arithmetic()
}

#[test]
fn negated_coordinate_axes_take_the_exact_path() {
    // The UR5 with its y axes flipped: the same arm with those joint angles negated. About −e_k
    // by q is about e_k by −q, so consecutive rotations still merge (the c23 of the elbow) and
    // the code is as short as the original's.
    let text = std::fs::read_to_string(dynsym_tests::robots_dir().join("ur5.yaml")).unwrap();
    let flipped = text.replace("axis: [0, 1, 0]", "axis: [0, -1, 0]");
    assert_ne!(flipped, text);
    let (original, flipped) = (
        parse(&text, "ur5.yaml"),
        parse(&flipped, "ur5_flipped.yaml"),
    );
    check(&flipped, 5, 3);
    for name in [
        "gravity",
        "mass_matrix",
        "coriolis_matrix",
        "inverse_dynamics",
    ] {
        let (a, b) = (operations(&original, name), operations(&flipped, name));
        assert!(
            b <= a,
            "{name}: {b} operations with flipped axes, {a} without"
        );
    }
}

/// The straight-line programs themselves — sums read through earlier ones, products fused
/// into sums, parameter-only parts read from `Params::new`'s slots — run on random chains of
/// 2–10 joints, numeric and with every inertial field a parameter, against the Newton–Euler.
#[test]
fn programs_with_prepared_parameters_agree_with_newton_euler() {
    for n in 2..=10 {
        let seed = 7000 + n as u64;
        let base = parse(&random_chain(n, seed), "random.yaml");
        for (robot, mode) in [
            (base.clone(), Mode::Numeric),
            (base.with_symbolic_inertia(), Mode::Symbolic),
        ] {
            let mut pool = Pool::new();
            let f = Functions::with(&mut pool, &robot, &Options::new(mode)).unwrap();
            let params: Vec<f64> = f.params.iter().map(|p| p.value).collect();
            assert_eq!(mode == Mode::Symbolic, !f.hoisted.is_empty(), "{n} joints");
            let prepared = f
                .prepare_program(&pool)
                .map_or_else(Vec::new, |p| p.eval(&[], &params, &[]));
            let mut programs = f.programs(&pool);
            programs.iter_mut().for_each(|p| p.batch_trig());
            let rnea = Rnea::new(&robot, &robot.parameter_values());
            let mut rng = Rng::new(seed);
            for _ in 0..3 {
                let (q, qd, qdd) = (rng.vector(n, 2.0), rng.vector(n, 1.5), rng.vector(n, 2.0));
                let tau = rnea.torques(&q, &qd, &qdd);
                let args = [
                    (Arg::Q, q.as_slice()),
                    (Arg::Qd, qd.as_slice()),
                    (Arg::Qdd, qdd.as_slice()),
                    (Arg::Tau, tau.as_slice()),
                ];
                let run = |name: &str| {
                    programs
                        .iter()
                        .find(|p| p.name == name)
                        .unwrap()
                        .eval(&args, &params, &prepared)
                };
                let d = rnea.mass_matrix(&q).concat();
                let bias = rnea.torques(&q, &qd, &vec![0.0; n]);
                let mut terms = d.clone();
                terms.extend(&bias);
                for (name, got, want) in [
                    ("mass_matrix", run("mass_matrix"), d.clone()),
                    ("gravity", run("gravity"), rnea.gravity_torque(&q)),
                    ("nonlinear_effects", run("nonlinear_effects"), bias.clone()),
                    ("dynamics_terms", run("dynamics_terms"), terms),
                    ("inverse_dynamics", run("inverse_dynamics"), tau.clone()),
                    ("forward_dynamics", run("forward_dynamics"), qdd.clone()),
                ] {
                    let e = entry_err(&got, &want);
                    assert!(e <= TOLERANCE, "{n} joints, {mode:?}: {name} off by {e:e}");
                }
            }
        }
    }
}
