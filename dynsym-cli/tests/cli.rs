//! The `dynsym` command as a user runs it.

use assert_cmd::Command;
use serde_json::Value;

fn robot(name: &str) -> String {
    format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"))
}

fn dynsym() -> Command {
    Command::cargo_bin("dynsym").expect("the dynsym binary is built")
}

fn json(args: &[&str]) -> Value {
    let out = dynsym().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        _ => panic!("not numeric: {v}"),
    }
}

#[test]
fn derive_prints_the_planar_rr_closed_forms() {
    let out = dynsym()
        .args(["derive", &robot("planar_rr")])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for line in [
        "d22 = Izz2 + m2*ac2^2",
        "c112 = a1*m2*ac2*sin(q2)",
        "g2 = m2*ac2*g*cos(q1 + q2)",
        "nodes: D 16,",
    ] {
        assert!(text.contains(line), "missing `{line}` in:\n{text}");
    }
}

#[test]
fn derive_output_is_byte_identical_across_runs() {
    for name in ["planar_rr", "puma560"] {
        let a = dynsym()
            .args(["derive", &robot(name)])
            .output()
            .unwrap()
            .stdout;
        let b = dynsym()
            .args(["derive", &robot(name)])
            .output()
            .unwrap()
            .stdout;
        assert!(!a.is_empty());
        assert_eq!(a, b, "{name}");
    }
}

#[test]
fn eval_prints_the_documented_json_and_agrees_with_rnea() {
    let args = [
        "eval",
        &robot("puma560"),
        "--q",
        "0.1,-0.2,0.3,0.4,-0.5,0.6",
        "--qd",
        "1,2,-1,0.5,0.2,-0.3",
        "--qdd",
        "0.3,0.2,0.1,-0.1,-0.2,-0.3",
    ];
    let el = json(&args);
    let keys: Vec<&str> = el.as_object().unwrap().keys().map(String::as_str).collect();
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, ["C", "Cqd", "D", "dof", "g", "tau"]);
    assert_eq!(el["dof"], 6);
    assert_eq!(el["D"].as_array().unwrap().len(), 6);
    assert_eq!(el["C"][0].as_array().unwrap().len(), 6);
    let mut rnea_args = args.to_vec();
    rnea_args.push("--rnea");
    let ne = json(&rnea_args);
    assert!(ne.get("C").is_none(), "--rnea omits C");
    for key in ["D", "Cqd", "g", "tau"] {
        let (a, b) = (numbers(&el[key]), numbers(&ne[key]));
        let scale = b.iter().fold(1e-12f64, |m, x| m.max(x.abs()));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-9 * scale, "{key}: {x} vs {y}");
        }
    }
    // tau = D qdd + C qd + g, from the printed numbers.
    let qdd = [0.3, 0.2, 0.1, -0.1, -0.2, -0.3];
    for k in 0..6 {
        let d = numbers(&el["D"][k]);
        let want: f64 = d.iter().zip(qdd).map(|(a, b)| a * b).sum::<f64>()
            + el["Cqd"][k].as_f64().unwrap()
            + el["g"][k].as_f64().unwrap();
        assert!((want - el["tau"][k].as_f64().unwrap()).abs() < 1e-12);
    }
}

#[test]
fn eval_rejects_a_state_of_the_wrong_size() {
    let out = dynsym()
        .args(["eval", &robot("planar_rr"), "--q", "0.1,0.2,0.3"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--q has 3 values; the robot has 2 joints"),
        "{err}"
    );
    let out = dynsym()
        .args(["eval", &robot("planar_rr"), "--q", "0.1,abc"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("`abc` is not a finite number"));
}

#[test]
fn a_bad_description_is_reported_with_its_place_and_no_output() {
    let dir = std::env::temp_dir().join(format!("dynsym-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.yaml");
    std::fs::write(&file, "name: x\ngravity: [0, 0, -9.81]\nlinks:\n  - name: a\n    joint: revolute\n    dh: { a: 1 }\n    mass: -2\n    com: [0, 0, 0]\n").unwrap();
    let out = dynsym()
        .args(["derive", file.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(out.stdout.is_empty(), "no partial output");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.yaml:7:11: link `a` has a negative mass (-2)"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rust_prints_the_module_and_program_the_straight_line_form() {
    let out = dynsym()
        .args(["rust", &robot("planar_rr")])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with(
        "//! Equations of motion of `planar_rr`, generated by dynsym from `planar_rr.yaml`."
    ));
    for item in [
        "pub struct Params",
        "pub fn mass_matrix(q: &[f64; 2], p: &Params) -> [[f64; 2]; 2]",
        "pub fn forward_dynamics(",
    ] {
        assert!(text.contains(item), "missing `{item}`");
    }
    let out = dynsym()
        .args(["program", &robot("planar_rr"), "--function", "mass_matrix"])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("fn mass_matrix ("), "{text}");
    assert!(text.contains("t0 = cos(q2)"), "{text}");
    let out = dynsym()
        .args(["program", &robot("planar_rr"), "--function", "nope"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("no function `nope`; the functions are mass_matrix")
    );
}

#[test]
fn generated_crate_builds_and_passes_its_own_tests() {
    let dir = std::env::temp_dir().join(format!("dynsym-crate-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let krate = dir.join("planar-rr");
    let out = dynsym()
        .args(["crate", &robot("planar_rr"), "-o", krate.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "Cargo.toml",
        "README.md",
        "src/lib.rs",
        "tests/reference.rs",
    ] {
        assert!(krate.join(f).is_file(), "missing {f}");
    }
    // A second run refuses to overwrite without --force, and leaves the crate intact.
    let again = dynsym()
        .args(["crate", &robot("planar_rr"), "-o", krate.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("already exists"));
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let test = std::process::Command::new(cargo)
        .args(["test", "--offline", "--quiet"])
        .current_dir(&krate)
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&test.stdout);
    assert!(
        test.status.success(),
        "the generated crate's tests failed:\n{log}\n{}",
        String::from_utf8_lossy(&test.stderr)
    );
    assert!(log.contains("1 passed"), "{log}");
    // An invalid description writes nothing.
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, "name: x\ngravity: [0, 0]\nlinks: []\n").unwrap();
    let out = dynsym()
        .args([
            "crate",
            bad.to_str().unwrap(),
            "-o",
            dir.join("bad-crate").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(!dir.join("bad-crate").exists());
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(
        leftovers.is_empty(),
        "temporary folders left: {leftovers:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
