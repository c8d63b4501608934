//! Kinematic trees on the symbolic side. The numeric Newton–Euler takes whole trees (its own
//! tests, against Pinocchio), and so does every form of every entry of the catalogue (and the
//! closed forms): each is built here on whole trees and held to the Newton–Euler there (the
//! derivatives' forms to its differences), and the derive takes a YAML tree (`parent:`).

use super::forms::{Want, error};
use dynsym_core::codegen::catalogue::{Builder, CATALOGUE};
use dynsym_core::codegen::{Arg, ClosedForms, Frame};
use dynsym_core::expr::{ExprId, Pool, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{LoadOptions, Robot};
use dynsym_tests::Rng;
use std::collections::{BTreeMap, BTreeSet};

/// A whole tree of `tests/data/trees/`.
fn tree(file: &str) -> Robot {
    tree_locked(file, &[])
}

/// [`tree`] with `locked` joints held at 0.
fn tree_locked(file: &str, locked: &[&str]) -> Robot {
    let path = format!("{}/../tests/data/trees/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let options = LoadOptions {
        whole_tree: true,
        lock: locked.iter().map(|j| ((*j).to_owned(), 0.0)).collect(),
        ..LoadOptions::default()
    };
    let robot = dynsym_core::robot::urdf::parse(&text, &path, &options).unwrap();
    assert!(!robot.is_serial(), "{file}");
    robot
}

/// Entries not tried here: the derivative entries' oracle is differences (below).
const NOT_TRIED: &[&str] = &[
    "inverse_dynamics_derivatives",
    "forward_dynamics_derivatives",
];

/// A YAML tree (two arms on a turning torso, a head on the base), derived: its `parent` keys.
#[derive(dynsym::Dynamics)]
#[dynsym(path = "data/trees/two_arms.yaml")]
struct TwoArms;

/// The derive on a YAML tree: its generated functions against the Newton–Euler, and the
/// branch-induced zeros of `D` exactly zero.
#[test]
fn the_derive_takes_a_yaml_tree() {
    let path = format!("{}/data/trees/two_arms.yaml", env!("CARGO_MANIFEST_DIR"));
    let robot = dynsym_core::robot::load(std::path::Path::new(&path)).unwrap();
    assert!(!robot.is_serial());
    let parents: Vec<Option<usize>> = robot.links.iter().map(|l| l.parent).collect();
    assert_eq!(parents, [None, Some(0), None, Some(1), Some(0), Some(4)]);
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let p = TwoArmsParams::default();
    let mut rng = Rng::new(61);
    for _ in 0..3 {
        let (q, qd, qdd) = (rng.vector(6, 2.0), rng.vector(6, 1.5), rng.vector(6, 2.0));
        let arr = |v: &[f64]| -> [f64; 6] { v.try_into().unwrap() };
        let d = TwoArms::mass_matrix(&arr(&q), &p);
        let want = rnea.mass_matrix(&q);
        for i in 0..6 {
            for j in 0..6 {
                assert!((d[i][j] - want[i][j]).abs() <= 1e-12, "D[{i}][{j}]");
            }
        }
        // The head (joint 3) is on its own branch: its row is zero but for its diagonal.
        assert!((0..6).all(|j| j == 2 || d[2][j] == 0.0), "{:?}", d[2]);
        let tau = TwoArms::inverse_dynamics(&arr(&q), &arr(&qd), &arr(&qdd), &p);
        let want = rnea.torques(&q, &qd, &qdd);
        let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (a, b) in tau.iter().zip(&want) {
            assert!((a - b).abs() <= 1e-12 * scale, "{tau:?} {want:?}");
        }
        let qdd_back = TwoArms::forward_dynamics(&arr(&q), &arr(&qd), &tau, &p);
        for (a, b) in qdd_back.iter().zip(&qdd) {
            assert!((a - b).abs() <= 1e-9, "{qdd_back:?} {qdd:?}");
        }
    }
}

#[test]
fn forms_on_trees() {
    // (entry, form) → worst error over the trees, or why it could not be built.
    let mut ledger: BTreeMap<(&str, &str), Result<f64, String>> = BTreeMap::new();
    // The two trees, and Solo12's front legs alone (the hind legs locked: two branches of three
    // joints), small enough for the closed forms.
    let hind = ["HL_HAA", "HL_HFE", "HL_KFE", "HR_HAA", "HR_HFE", "HR_KFE"];
    for (file, robot, closed) in [
        ("solo12.urdf", tree("solo12.urdf"), ClosedForms::Never),
        (
            "random_tree.urdf",
            tree("random_tree.urdf"),
            ClosedForms::Never,
        ),
        (
            "solo12.urdf, front legs",
            tree_locked("solo12.urdf", &hind),
            ClosedForms::WithinBudget,
        ),
    ] {
        let n = robot.dof();
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        let standard = dynsym_core::codegen::krate::standard_parameters(&robot);
        let frame = Frame::tip(&robot);
        let mut pool = Pool::new();
        let mut b = Builder::new(&mut pool, &robot, Mode::Numeric, closed, frame.clone());
        let mut forms: Vec<(&str, &str, Vec<ExprId>)> = Vec::new();
        for spec in CATALOGUE {
            if NOT_TRIED.contains(&spec.name) || spec.name == "friction" && !robot.has_friction() {
                continue;
            }
            for form in spec.forms {
                let built = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    form.build_with(&mut b)
                }));
                match built {
                    Ok(Some(roots)) => forms.push((spec.name, form.name, roots)),
                    Ok(None) => {}
                    Err(_) => {
                        ledger.insert((spec.name, form.name), Err(format!("panics on {file}")));
                    }
                }
            }
        }
        let base = b.base().clone();
        // As many base parameters as Pinocchio's regressor has rank.
        let text = std::fs::read_to_string(format!(
            "{}/../tests/data/reference/tree_base_parameters.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        let counts: serde_json::Value = serde_json::from_str(&text).unwrap();
        if let Some(count) = counts["base_parameters"][file].as_u64() {
            assert_eq!(base.kept.len() as u64, count, "{file}: base parameters");
        }
        let symbols: Vec<_> = [Arg::Q, Arg::Qd, Arg::Qdd, Arg::Tau, Arg::Beta]
            .map(|a| b.symbols(a).to_vec())
            .into();
        drop(b);
        let beta = base.values(&standard);
        let mut rng = Rng::new(0x7733 ^ n as u64);
        for _ in 0..2 {
            let (q, qd, qdd) = (rng.vector(n, 2.0), rng.vector(n, 1.5), rng.vector(n, 2.0));
            let w = Want::at(&rnea, q, qd, qdd, beta.clone());
            let values = w.values(&pool, &robot, &symbols);
            for (entry, form, roots) in &forms {
                let got = Tape::new(&pool, roots).eval(&values);
                let e = if got.iter().all(|x| x.is_finite()) {
                    error(entry, &got, &w, &rnea, &frame, &standard)
                } else {
                    f64::INFINITY
                };
                let slot = ledger.entry((entry, form)).or_insert(Ok(0.0));
                if let Ok(worst) = slot {
                    *worst = worst.max(e);
                }
            }
        }
    }
    let mut ready: BTreeSet<(&str, &str)> = BTreeSet::new();
    for ((entry, form), result) in &ledger {
        let verdict = match result {
            Ok(e) if *e <= 1e-9 => {
                ready.insert((*entry, *form));
                format!("agrees ({e:.1e})")
            }
            Ok(e) => format!("disagrees ({e:.1e})"),
            Err(why) => why.clone(),
        };
        println!("{entry:>28} by {form:<40} {verdict}");
    }
    let wrong: Vec<_> = ledger.keys().filter(|k| !ready.contains(*k)).collect();
    assert!(wrong.is_empty(), "forms that do not take a tree: {wrong:?}");
    // Every form of every entry tried was built on some tree (friction: no tree has any).
    let missing: Vec<_> = CATALOGUE
        .iter()
        .filter(|s| !NOT_TRIED.contains(&s.name) && s.name != "friction")
        .flat_map(|s| s.forms.iter().map(move |f| (s.name, f.name)))
        .filter(|k| !ledger.contains_key(k))
        .collect();
    assert!(
        missing.is_empty(),
        "forms never built on a tree: {missing:?}"
    );
}

/// The derivative entries' every form on the trees, against differences of the Newton–Euler.
#[test]
fn derivative_forms_on_trees() {
    let cases: Vec<(Robot, Mode)> = ["solo12.urdf", "random_tree.urdf"]
        .map(|f| (tree(f), Mode::Numeric))
        .into();
    super::derivatives::every_derivative_form_agrees_with_differences(&cases);
}

/// A YAML tree written back (`parent:` only where it is not the link before) reads as the same
/// robot; the whole Solo12 tree from its URDF too.
#[test]
fn yaml_trees_round_trip() {
    use dynsym_core::robot::yaml_write::{Comments, to_yaml};
    let path = format!("{}/data/trees/two_arms.yaml", env!("CARGO_MANIFEST_DIR"));
    let robot = dynsym_core::robot::load(std::path::Path::new(&path)).unwrap();
    let solo = tree("solo12.urdf");
    for robot in [robot, solo] {
        let text = to_yaml(&robot, &Comments::default());
        let back = dynsym_core::robot::yaml::parse(&text, "back.yaml").unwrap();
        let parents = |r: &Robot| r.links.iter().map(|l| l.parent).collect::<Vec<_>>();
        assert_eq!(parents(&back), parents(&robot), "{text}");
        let (a, b) = (
            Rnea::new(&robot, &robot.parameter_values()),
            Rnea::new(&back, &back.parameter_values()),
        );
        let q: Vec<f64> = (0..robot.dof()).map(|i| 0.3 * i as f64 - 1.0).collect();
        assert_eq!(a.mass_matrix(&q), b.mass_matrix(&q));
    }
    // A chain is written without a single `parent:`.
    let chain = dynsym_tests::load("ur5");
    assert!(!to_yaml(&chain, &Comments::default()).contains("parent:"));
}

/// A `parent` must be a link listed before, or the base: each mistake is located and fixed.
#[test]
fn a_bad_parent_is_refused_at_its_place() {
    let arm = |parent: &str| {
        format!(
            "name: t\ngravity: [0, 0, -9.81]\nlinks:\n  - name: upper\n    joint: revolute\n    dh: {{ a: 1 }}\n    mass: 1\n    com: [0, 0, 0]\n    inertia: {{ iyy: 0.1, izz: 0.1 }}\n  - name: lower\n    parent: {parent}\n    joint: revolute\n    dh: {{ a: 1 }}\n    mass: 1\n    com: [0, 0, 0]\n    inertia: {{ iyy: 0.1, izz: 0.1 }}\n  - name: hand\n    joint: revolute\n    dh: {{ a: 1 }}\n    mass: 1\n    com: [0, 0, 0]\n    inertia: {{ iyy: 0.1, izz: 0.1 }}\n"
        )
    };
    let err = |parent: &str| {
        dynsym_core::robot::yaml::parse(&arm(parent), "t.yaml")
            .unwrap_err()
            .to_string()
    };
    let e = err("hand");
    assert!(
        e.contains("t.yaml:11:") && e.contains("`hand` is not a link listed before it"),
        "{e}"
    );
    let e = err("lower");
    assert!(e.contains("names itself as its `parent`"), "{e}");
    let e = err("uper");
    assert!(e.contains("did you mean `upper`?"), "{e}");
    for base in ["base", "~"] {
        let robot = dynsym_core::robot::yaml::parse(&arm(base), "t.yaml").unwrap();
        let parents: Vec<_> = robot.links.iter().map(|l| l.parent).collect();
        assert_eq!(parents, [None, None, Some(1)]);
    }
}
