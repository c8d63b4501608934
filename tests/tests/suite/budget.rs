//! The expansion budget (issue 8, rows 11 and 17): a symbolic field or a derivation whose
//! expanded closed forms explode ends in an error naming it and suggesting `--numeric`, within
//! the budget's units of work; the code generator falls back to its compact forms; flat sums are not nesting.

use dynsym_core::codegen::{Arg, Functions};
use dynsym_core::expr::{Pool, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_core::lagrange::{self, Error, Options};
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{Robot, yaml};
use dynsym_tests::{Rng, derive, rel_err, rel_err_mat};

/// A two-link arm with `field` as link 1's `key` (`mass` or `com`, given whole).
fn two_link(mass: &str, com: &str) -> String {
    format!(
        r#"name: budget
parameters: {{ a: 0.5, b: 0.25, c: 0.125, d: 0.0625, e: 0.03125, g: 9.81 }}
gravity: [0, "-g", 0]
links:
  - name: link1
    joint: revolute
    dh: {{ a: 1, alpha: 0, d: 0 }}
    mass: "{mass}"
    com: {com}
    inertia: {{ iyy: 0.1, izz: 0.1 }}
  - name: link2
    joint: revolute
    dh: {{ a: 1, alpha: 0, d: 0 }}
    mass: 1
    com: [-0.5, 0, 0]
    inertia: {{ iyy: 0.1, izz: 0.1 }}
"#
    )
}

const POWER: &str = "(a + b + c + d + e)^16";

/// An `n`-link planar arm with symbolic masses, lengths, centres of mass and inertias.
fn planar(n: usize) -> String {
    let mut s = format!("name: planar{n}\nparameters:\n");
    for i in 1..=n {
        s += &format!("  m{i}: 1.0\n  a{i}: 1.0\n  ac{i}: 0.5\n  Izz{i}: 0.1\n");
    }
    s += "  g: 9.81\ngravity: [0, \"-g\", 0]\nlinks:\n";
    for i in 1..=n {
        s += &format!(
            "  - name: link{i}\n    joint: revolute\n    dh: {{ a: a{i}, alpha: 0, d: 0 }}\n    \
             mass: m{i}\n    com: [ac{i} - a{i}, 0, 0]\n    inertia: {{ iyy: Izz{i}, izz: Izz{i} }}\n"
        );
    }
    s
}

/// [`lagrange::derive`] and the units of work it spent ([`Pool::work_spent`]).
fn derive_counting(
    pool: &mut Pool,
    robot: &Robot,
    options: Options,
) -> (Result<lagrange::Dynamics, Error>, u64) {
    let unlimited = dynsym_core::expr::Budget {
        max_terms: usize::MAX,
        max_work: u64::MAX,
    };
    pool.with_budget(unlimited, |pool| {
        let result = lagrange::derive(pool, robot, options);
        (result, pool.work_spent())
    })
    .0
}

fn parse(text: &str) -> Robot {
    yaml::parse(text, "budget.yaml").unwrap_or_else(|e| panic!("{e}"))
}

/// The generated functions' mass matrix, `C·qd` and gravity at one state, against Newton–Euler.
fn check_functions(robot: &Robot, mode: Mode, seed: u64) {
    let mut pool = Pool::new();
    let f = Functions::new(&mut pool, robot, mode).unwrap_or_else(|e| panic!("{e}"));
    let n = robot.dof();
    let mut rng = Rng::new(seed);
    let (q, qd) = (rng.vector(n, 1.5), rng.vector(n, 1.0));
    let mut values = vec![f64::NAN; pool.symbol_count()];
    for p in &f.params {
        values[p.symbol.index()] = p.value;
    }
    for (arg, symbols) in &f.symbols {
        let v = match arg {
            Arg::Q => &q,
            Arg::Qd => &qd,
            _ => continue,
        };
        for (s, x) in symbols.iter().zip(v) {
            values[s.index()] = *x;
        }
    }
    let get = |name: &str| {
        let function = f.functions.iter().find(|g| g.name == name).unwrap();
        Tape::new(&pool, &function.roots).eval(&values)
    };
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let d: Vec<Vec<f64>> = get("mass_matrix").chunks(n).map(<[f64]>::to_vec).collect();
    assert!(rel_err_mat(&d, &rnea.mass_matrix(&q)) < 1e-9);
    assert!(rel_err(&get("coriolis_torque"), &rnea.coriolis_torque(&q, &qd)) < 1e-9);
    assert!(rel_err(&get("gravity"), &rnea.gravity_torque(&q)) < 1e-9);
}

#[test]
fn an_oversized_symbolic_field_is_refused_at_its_line() {
    for (text, place, field) in [
        (
            two_link(POWER, "[-0.5, 0, 0]"),
            "budget.yaml:8:11",
            "link `link1` mass",
        ),
        (
            two_link("a", &format!("[\"{POWER}\", 0, 0]")),
            "budget.yaml:9:11",
            "link `link1` com[0]",
        ),
    ] {
        let e = yaml::parse_with(&text, "budget.yaml", true).unwrap_err();
        let e = e.to_string();
        for part in [place, field, "more than 1000 terms", "--numeric"] {
            assert!(e.contains(part), "{part}: {e}");
        }
        // Not refused when the parameters are to be folded in.
        let robot = parse(&text);
        // The derivation refuses it as well, naming the field, before expanding anything large.
        let mut pool = Pool::new();
        let (e, work) = derive_counting(&mut pool, &robot, Options::default());
        let e = e.unwrap_err();
        // A hundredth of the budget (26,075 units: lowering the robot), where expanding the
        // field would pass the whole budget.
        let most = lagrange::DERIVE_BUDGET.max_work / 100;
        assert!(work <= most, "{work} units of work");
        assert!(pool.len() as u64 <= most, "a pool of {} nodes", pool.len());
        assert_eq!(
            e,
            Error::Field {
                field: field.into(),
                mode: Mode::Symbolic
            }
        );
        assert!(e.to_string().contains("--numeric"), "{e}");
        // Numeric mode is not limited: it derives, and agrees with Newton–Euler.
        let derived = derive(&robot, Mode::Numeric);
        let q = [0.3, -0.7];
        let got = derived.evaluator.eval(&q, &[0.0; 2], &[0.0; 2]);
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        assert!(rel_err_mat(&got.mass_matrix, &rnea.mass_matrix(&q)) < 1e-9);
        assert!(rel_err(&got.gravity, &rnea.gravity_torque(&q)) < 1e-9);
        // The code generator keeps the field unexpanded, in either mode.
        check_functions(&robot, Mode::Symbolic, 1);
        check_functions(&robot, Mode::Numeric, 2);
    }
}

/// Issue 9: a planar chain's closed forms grow polynomially, and so does the pool that builds
/// them. Before the angle-sum rules and the composites moved link by link, planar 10 (numeric)
/// took 433,524 pool nodes for a D of 1,086 nodes (doubling with every link) and planar 12
/// 4.67 M; now 6,266 and 145 (planar 20: 38,668 and 590).
#[test]
fn planar_closed_forms_and_their_pool_grow_polynomially() {
    for (n, mode, max_d, max_pool) in [
        (10, Mode::Numeric, 200, 15_000),
        (20, Mode::Numeric, 800, 80_000),
        (13, Mode::Symbolic, 1_000, 50_000),
    ] {
        let text = match mode {
            Mode::Numeric => dynsym_tests::planar_chain(n),
            Mode::Symbolic => planar(n),
        };
        let robot = parse(&text);
        let mut pool = Pool::new();
        let dy =
            lagrange::derive(&mut pool, &robot, Options { mode }).unwrap_or_else(|e| panic!("{e}"));
        let d: Vec<_> = dy.mass_matrix.iter().flatten().copied().collect();
        let d_nodes = pool.count_nodes(&d);
        assert!(
            d_nodes <= max_d,
            "planar {n} {mode:?}: D has {d_nodes} nodes"
        );
        assert!(
            pool.len() <= max_pool,
            "planar {n} {mode:?}: pool of {} nodes",
            pool.len()
        );
        // d_11 is a sum over the cosines of summed angles, not of their multiplied-out products.
        let text = pool.display(dy.mass_matrix[0][0]).to_string();
        assert!(!text.contains("sin"), "{text}");
        // And right.
        let mut rng = Rng::new(n as u64);
        let (q, qd) = (rng.vector(n, 1.5), rng.vector(n, 1.0));
        let got = dy.evaluator(&pool, &robot).eval(&q, &qd, &vec![0.0; n]);
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        assert!(rel_err_mat(&got.mass_matrix, &rnea.mass_matrix(&q)) < 1e-9);
        assert!(rel_err(&got.coriolis_torque, &rnea.coriolis_torque(&q, &qd)) < 1e-9);
        assert!(rel_err(&got.gravity, &rnea.gravity_torque(&q)) < 1e-9);
    }
}

#[test]
fn a_40_link_chain_ends_in_an_error_and_the_generator_falls_back() {
    let robot = parse(&planar(40));
    // Unbudgeted, the expanded derivation of a 13-link chain ran out of 10 GB; a 40-link one
    // now passes the budget (it would take seconds and gigabytes), and stops within it.
    let mut pool = Pool::new();
    let (e, work) = derive_counting(&mut pool, &robot, Options::default());
    let e = e.unwrap_err();
    // Within the budget's work, plus what the last step overshoots by.
    let most = lagrange::DERIVE_BUDGET.max_work;
    assert!(work <= most + most / 10, "{work} units of work");
    assert!(
        matches!(
            e,
            Error::Output {
                output: "the mass matrix D",
                mode: Mode::Symbolic,
                ..
            }
        ),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.contains("--numeric") && text.contains("grows too large"),
        "{text}"
    );
    // The generated code uses the compact forms alone, and is right.
    check_functions(&robot, Mode::Symbolic, 3);
}

/// The CLI tests' `n`-joint spatial chain (`dynsym-cli/tests/suite/cli.rs`): axes alternating
/// by ±90° and 0, every fifth joint from the third prismatic.
fn spatial_chain(n: usize) -> String {
    let mut s = format!("name: spatial{n}\ngravity: [0, 0, -9.81]\nlinks:\n");
    for i in 1..=n {
        let alpha = ["1.5707963267948966", "-1.5707963267948966", "0"][i % 3];
        let prismatic = i % 5 == 3;
        s.push_str(&format!(
            "  - name: link{i}\n    joint: {}\n    dh: {{ a: {}, alpha: {alpha}, {}: {} }}\n    \
             mass: {}\n    com: [{}, {}, 0.03]\n    inertia: {{ ixx: {}, iyy: 0.025, izz: 0.03, \
             ixy: 0.001, ixz: 0, iyz: 0.0005 }}\n",
            if prismatic { "prismatic" } else { "revolute" },
            0.1 * (i % 4) as f64,
            if prismatic { "theta" } else { "d" },
            0.05 * (i % 3) as f64,
            1.0 + 0.1 * i as f64,
            0.01 * i as f64,
            -0.02 * (i % 2) as f64,
            0.02 + 0.001 * i as f64,
        ));
    }
    s
}

#[test]
fn a_14_joint_spatial_chain_is_refused_as_predicted_within_a_quarter_of_the_budget() {
    // Issue 22, row 6: it used to pass D (12 M units of work) and run out in the Christoffel
    // symbols; the composites' growth predicts that long before.
    let robot = parse(&spatial_chain(14));
    for mode in [Mode::Numeric, Mode::Symbolic] {
        let mut pool = Pool::new();
        let (e, work) = derive_counting(&mut pool, &robot, Options { mode });
        let e = e.unwrap_err();
        let most = lagrange::DERIVE_BUDGET.max_work;
        assert!(work < most / 4, "{mode:?}: {work} units of work");
        let Error::Output {
            output: "the mass matrix D",
            exceeded:
                dynsym_core::expr::Exceeded::Predicted {
                    predicted,
                    spent,
                    limit,
                },
            ..
        } = e
        else {
            panic!("{e:?}")
        };
        assert_eq!(limit, most);
        assert!(predicted > most && spent <= work, "{e:?}");
        let text = e.to_string();
        assert!(
            text.contains("units of work") && text.contains(&format!("predicted after {spent}")),
            "{text}"
        );
    }
}

#[test]
fn a_spatial_chain_that_fits_is_not_refused_by_the_prediction() {
    // A 9-joint chain of the series (11 is the longest that derives, in seconds): its
    // prediction stays below the budget, so it is derived in full.
    let robot = parse(&spatial_chain(9));
    let mut pool = Pool::new();
    let (result, work) = derive_counting(
        &mut pool,
        &robot,
        Options {
            mode: Mode::Numeric,
        },
    );
    assert!(result.is_ok(), "{:?}", result.err());
    assert!(work < lagrange::DERIVE_BUDGET.max_work, "{work}");
}

#[test]
fn a_smaller_budget_stops_a_derivation_that_fits_the_default() {
    let robot = dynsym_tests::load("puma560");
    let mut pool = Pool::new();
    let budget = dynsym_core::expr::Budget {
        max_terms: 10,
        max_work: u64::MAX,
    };
    let e = lagrange::derive_within(
        &mut pool,
        &robot,
        Options {
            mode: Mode::Numeric,
        },
        budget,
    )
    .unwrap_err();
    let Error::Output { exceeded, mode, .. } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(*mode, Mode::Numeric);
    assert!(matches!(
        exceeded,
        dynsym_core::expr::Exceeded::Terms { limit: 10, .. }
    ));
    // Already numeric: the advice is the compact code and Newton–Euler, not --numeric.
    assert!(!e.to_string().contains("--numeric"), "{e}");
    // The same pool derives it afterwards within the default budget, correctly: nothing built
    // over the budget was memoised as expanded.
    let dynamics = lagrange::derive(
        &mut pool,
        &robot,
        Options {
            mode: Mode::Numeric,
        },
    )
    .unwrap();
    let evaluator = dynamics.evaluator(&pool, &robot);
    let q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    let got = evaluator.eval(&q, &[0.0; 6], &[0.0; 6]);
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    assert!(rel_err_mat(&got.mass_matrix, &rnea.mass_matrix(&q)) < 1e-9);
}

#[test]
fn flat_sums_are_not_nesting() {
    for n in [201usize, 10_000] {
        let sum = vec!["a"; n].join(" + ");
        let text = two_link(&sum, "[-0.5, 0, 0]");
        // Loads either way (it expands to one term), with its value.
        let robot = yaml::parse_with(&text, "flat.yaml", true).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(robot.value(&robot.links[0].mass), 0.5 * n as f64);
        let derived = derive(&robot, Mode::Symbolic);
        let q = [0.3, -0.7];
        let got = derived.evaluator.eval(&q, &[0.0; 2], &[0.0; 2]);
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        assert!(rel_err_mat(&got.mass_matrix, &rnea.mass_matrix(&q)) < 1e-9);
        // A flat product too (a^n would overflow the exponent limit; a/a does not).
        let product = format!("a{}", " * b / b".repeat(n / 2));
        let robot = parse(&two_link(&product, "[-0.5, 0, 0]"));
        assert_eq!(robot.value(&robot.links[0].mass), 0.5);
    }
}
