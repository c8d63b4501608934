//! `dynsym eval` on kinematic trees and the `joints` key: `eval` loads a URDF's whole tree (no
//! `--tip`); `--rnea` agrees with Pinocchio 4.1 on Solo12 (`tests/data/reference/`) and the
//! generated expressions with it; `joints` names the coordinates in q order; the commands that
//! take one chain yet say so.

use crate::common::{dynsym, json, numbers, scratch};
use serde_json::Value;

fn data(file: &str) -> String {
    format!("{}/../tests/data/{file}", env!("CARGO_MANIFEST_DIR"))
}

fn failure(args: &[&str]) -> String {
    let out = dynsym().args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{args:?}");
    assert!(out.stdout.is_empty(), "{args:?}: output on failure");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn list(v: &[f64]) -> String {
    v.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

/// Largest |a − b| over the largest |b|.
fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn rnea_takes_the_whole_tree_and_agrees_with_pinocchio() {
    let file = data("trees/solo12.urdf");
    let text = std::fs::read_to_string(data("reference/solo12_pinocchio_trees.json")).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let fixed = &reference["fixed"];
    for state in fixed["states"].as_array().unwrap() {
        let (q, qd, qdd) = (
            list(&numbers(&state["q"])),
            list(&numbers(&state["qd"])),
            list(&numbers(&state["qdd"])),
        );
        let out = json(&[
            "eval", &file, "--rnea", "--q", &q, "--qd", &qd, "--qdd", &qdd,
        ]);
        assert_eq!(out["dof"], 12);
        assert_eq!(out["joints"], fixed["joint_names"]);
        let nle: Vec<f64> = numbers(&out["Cqd"])
            .iter()
            .zip(numbers(&out["g"]))
            .map(|(c, g)| c + g)
            .collect();
        for (got, want) in [
            (numbers(&out["D"]), numbers(&state["M"])),
            (nle, numbers(&state["nle"])),
            (numbers(&out["g"]), numbers(&state["g"])),
            (numbers(&out["tau"]), numbers(&state["tau"])),
        ] {
            assert!(rel_err(&got, &want) < 1e-12, "{got:?}\n{want:?}");
        }
    }
    // `--tip` still cuts one leg, which is the tree's first block with the rest welded at 0.
    let zeros = list(&[0.0; 12]);
    let tree = json(&["eval", &file, "--rnea", "--q", &zeros]);
    let leg = json(&["eval", &file, "--rnea", "--tip", "FL_FOOT", "--q", "0,0,0"]);
    assert_eq!(
        leg["joints"],
        serde_json::json!(["FL_HAA", "FL_HFE", "FL_KFE"])
    );
    let block: Vec<f64> = tree["D"].as_array().unwrap()[..3]
        .iter()
        .flat_map(|row| numbers(row)[..3].to_vec())
        .collect();
    assert!(rel_err(&block, &numbers(&leg["D"])) < 1e-14);
}

#[test]
fn the_generated_expressions_take_the_tree_and_the_other_commands_a_chain() {
    let file = data("trees/solo12.urdf");
    let q = "0.1,-0.4,0.8,-0.2,0.5,-0.9,0.3,0.6,-1.1,-0.1,-0.7,1.2";
    let qd = "0.5,1,-1,0.2,-0.3,0.4,1,-0.5,0.6,0.1,0.2,-0.8";
    let rnea = json(&["eval", &file, "--rnea", "--q", q, "--qd", qd, "--qdd", qd]);
    let generated = json(&["eval", &file, "--q", q, "--qd", qd, "--qdd", qd]);
    assert_eq!(generated["joints"], rnea["joints"]);
    for key in ["D", "Cqd", "g", "tau"] {
        let e = rel_err(&numbers(&generated[key]), &numbers(&rnea[key]));
        assert!(e < 1e-12, "{key}: {e:e}");
    }
    // The regressor and the derivatives groups on the tree: Y π = tau.
    let with = json(&[
        "eval",
        &file,
        "--q",
        q,
        "--qd",
        qd,
        "--qdd",
        qd,
        "--with",
        "regressor,derivatives",
    ]);
    let (y, pi) = (numbers(&with["Y"]), numbers(&with["parameters"]));
    let tau: Vec<f64> = y
        .chunks(pi.len())
        .map(|row| row.iter().zip(&pi).map(|(a, b)| a * b).sum())
        .collect();
    assert!(rel_err(&tau, &numbers(&rnea["tau"])) < 1e-12);
    assert_eq!(with["base_parameters"], 68);
    assert_eq!(numbers(&with["Minv"]).len(), 144);
    // The other commands cut one chain yet, and say where the whole tree is taken.
    let err = failure(&["rust", &file]);
    assert!(
        err.contains("branches at link `base_link`")
            && err.contains("--tip FL_FOOT")
            && err.contains("`dynsym eval` takes the whole tree"),
        "{err}"
    );
}

#[test]
fn joints_name_the_coordinates_in_q_order() {
    let robots = |f: &str| format!("{}/../robots/{f}", env!("CARGO_MANIFEST_DIR"));
    let yaml = json(&["eval", &robots("planar_rr.yaml"), "--q", "0,0"]);
    assert_eq!(yaml["joints"], serde_json::json!(["link1", "link2"]));
    let urdf = json(&["eval", &robots("ur5.urdf"), "--rnea", "--q", "0,0,0,0,0,0"]);
    assert_eq!(
        urdf["joints"],
        serde_json::json!([
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ])
    );
    let functions = json(&[
        "eval",
        &robots("planar_rr.yaml"),
        "--q",
        "0,0",
        "--functions",
        "gravity",
    ]);
    assert_eq!(functions["joints"], yaml["joints"]);
}

/// A YAML tree (`parent:`) goes through every command: the generated module, the programs,
/// the closed forms and their LaTeX and text, a standalone crate; `eval` agrees with `--rnea`.
#[test]
fn a_yaml_tree_goes_through_every_command() {
    let file = data("trees/two_arms.yaml");
    for command in ["rust", "program", "derive", "latex", "text"] {
        let out = dynsym().args([command, &file]).output().unwrap();
        assert!(
            out.status.success() && !out.stdout.is_empty(),
            "{command}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let dir = scratch("tree-crate");
    let out = dynsym()
        .args(["crate", &file, "--output"])
        .arg(dir.join("two_arms"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let q = "0.1,-0.4,0.8,-0.2,0.5,0.05";
    let rnea = json(&["eval", &file, "--rnea", "--q", q, "--qd", q, "--qdd", q]);
    let generated = json(&["eval", &file, "--q", q, "--qd", q, "--qdd", q]);
    for key in ["D", "Cqd", "g", "tau"] {
        let e = rel_err(&numbers(&generated[key]), &numbers(&rnea[key]));
        assert!(e < 1e-12, "{key}: {e:e}");
    }
}
