//! The UR5 against an independent implementation: Pinocchio's values in
//! `tests/data/ur5_pinocchio.json` (mass matrix by CRBA, Christoffel C by finite differences of
//! M, gravity, RNEA torques, nonlinear effects C·qd + g, at 20 states; its `conventions` key
//! states the definitions). The whole path is checked: `robots/ur5.urdf` in, D, C·qd, g, tau
//! and the Christoffel C out, from the derivation and from the project's own Newton–Euler.

use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{self, LoadOptions};
use dynsym_tests::{derive, rel_err, rel_err_mat, robots_dir};
use serde_json::Value;

/// D, C·qd, g and tau: relative to the largest entry of the reference.
const TOLERANCE: f64 = 1e-9;
/// The Christoffel C: the reference's finite differences are accurate to about 1e-9.
const CHRISTOFFEL_TOLERANCE: f64 = 1e-7;

use dynsym_tests::{json_matrix as matrix, json_vector as vector};

fn reference() -> Value {
    dynsym_tests::data_json("ur5_pinocchio.json")
}

#[test]
fn ur5_urdf_agrees_with_pinocchio() {
    let data = reference();
    let import = robot::import_urdf(&robots_dir().join("ur5.urdf"), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<String> = data["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_owned())
        .collect();
    assert_eq!(import.joints, names, "joint names and order");
    assert_eq!(
        vector(&data["gravity"]),
        import
            .robot
            .gravity
            .iter()
            .map(|g| g.eval(&[]))
            .collect::<Vec<_>>()
    );
    let robot = &import.robot;
    let derived = derive(robot, Mode::Numeric);
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let states = data["states"].as_array().unwrap();
    assert_eq!(states.len(), 20);
    // Worst relative errors: derived D, C·qd, g, tau, Christoffel C; RNEA D, C·qd, g, tau.
    let mut worst = [0.0f64; 9];
    for s in states {
        let (q, qd, qdd) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]));
        let d = matrix(&s["M"]);
        let g = vector(&s["g"]);
        let tau = vector(&s["tau"]);
        let cqd: Vec<f64> = vector(&s["nle"])
            .iter()
            .zip(&g)
            .map(|(n, g)| n - g)
            .collect();
        let christoffel = matrix(&s["C_christoffel"]);
        let e = derived.evaluator.eval(&q, &qd, &qdd);
        let errors = [
            rel_err_mat(&e.mass_matrix, &d),
            rel_err(&e.coriolis_torque, &cqd),
            rel_err(&e.gravity, &g),
            rel_err(&e.tau, &tau),
            rel_err_mat(&e.coriolis, &christoffel),
            rel_err_mat(&rnea.mass_matrix(&q), &d),
            rel_err(&rnea.coriolis_torque(&q, &qd), &cqd),
            rel_err(&rnea.gravity_torque(&q), &g),
            rel_err(&rnea.torques(&q, &qd, &qdd), &tau),
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
    }
    let labels = [
        "derived D",
        "derived C qd",
        "derived g",
        "derived tau",
        "derived Christoffel C",
        "RNEA D",
        "RNEA C qd",
        "RNEA g",
        "RNEA tau",
    ];
    for (label, w) in labels.iter().zip(worst) {
        println!("UR5 vs Pinocchio, {label}: {w:.2e}");
        let tolerance = if label.contains("Christoffel") {
            CHRISTOFFEL_TOLERANCE
        } else {
            TOLERANCE
        };
        assert!(
            w <= tolerance,
            "{label} differs from Pinocchio by {w:e} (relative)"
        );
    }
}

/// The reference's lumped inertia of each joint (everything it carries, in its frame) equals the
/// imported link's: the fixed frames `ee_link` and `tool0` merge into `wrist_3_link`.
#[test]
fn ur5_lumped_inertias_agree_with_pinocchio() {
    let data = reference();
    let robot = robot::load(&robots_dir().join("ur5.urdf")).unwrap();
    let joints = data["joints"].as_array().unwrap();
    assert_eq!(joints.len(), robot.dof());
    for (j, link) in joints.iter().zip(&robot.links) {
        let inertia = &j["inertia"];
        let mass = inertia["mass"].as_f64().unwrap();
        assert!(
            (link.mass.eval(&[]) - mass).abs() <= 1e-12 * mass,
            "{}",
            link.name
        );
        let com = vector(&inertia["com"]);
        let ours: Vec<f64> = link.com.iter().map(|c| c.eval(&[])).collect();
        for (a, b) in ours.iter().zip(&com) {
            assert!(
                (a - b).abs() <= 1e-12,
                "{}: com {ours:?} vs {com:?}",
                link.name
            );
        }
        let tensor = matrix(&inertia["inertia_com"]);
        let ours: Vec<Vec<f64>> = link
            .inertia
            .matrix()
            .iter()
            .map(|row| row.iter().map(|x| x.eval(&[])).collect())
            .collect();
        assert!(rel_err_mat(&ours, &tensor) <= 1e-12, "{}", link.name);
    }
}
