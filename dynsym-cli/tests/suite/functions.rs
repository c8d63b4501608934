//! Generating some of the functions (issue 9): `--functions` on `rust`, `program`, `crate` and
//! `eval`; an unknown name lists the valid ones; a singular `D` refuses only what divides by it.

use crate::common;

use crate::common::dynsym;
use serde_json::Value;

fn robot(name: &str) -> String {
    format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"))
}

fn run(args: &[&str]) -> (bool, String, String) {
    let out = dynsym().args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn rust_and_program_emit_only_the_functions_asked_for() {
    let (ok, text, err) = run(&["rust", &robot("puma560"), "--functions", "gravity"]);
    assert!(ok, "{err}");
    assert!(text.contains("pub fn gravity(q: &[f64; 6], p: &Params) -> [f64; 6]"));
    for absent in [
        "fn mass_matrix",
        "fn forward_dynamics",
        "fn coriolis_matrix",
    ] {
        assert!(!text.contains(absent), "{absent}");
    }
    // The forward-dynamics paragraph of the docs only where that function is emitted.
    assert!(!text.contains("`forward_dynamics` divides"));
    let (ok, text, err) = run(&[
        "program",
        &robot("puma560"),
        "--functions",
        "inverse_dynamics, nonlinear_effects",
        "--counts",
    ]);
    assert!(ok, "{err}");
    let names: Vec<&str> = text
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    // Catalogue order, whatever the order asked.
    assert_eq!(names, ["nonlinear_effects", "inverse_dynamics"]);
    let (ok, text, _) = run(&[
        "program",
        &robot("puma560"),
        "--functions",
        "all",
        "--counts",
    ]);
    assert!(ok);
    // Every function but `friction`, which a rigid-body model does not have.
    assert_eq!(
        text.lines().count(),
        dynsym_core::codegen::CATALOGUE.len() - 1
    );
    assert!(!text.contains("friction"));
    let (ok, text, _) = run(&[
        "program",
        &robot("puma560_drives"),
        "--functions",
        "all",
        "--counts",
    ]);
    assert!(ok);
    assert_eq!(text.lines().count(), dynsym_core::codegen::CATALOGUE.len());
}

#[test]
fn program_and_the_generated_docs_name_the_form_each_function_was_built_in() {
    // Issue 23: the chosen form was stored and read nowhere, and every module said
    // `forward_dynamics` was "an unrolled LDLᵀ solve" even where another form was chosen.
    // `program --counts` ends each line with the form, one of that entry's, and the generated
    // function's doc says the same.
    for file in ["ur5", "planar_rr", "puma560_drives"] {
        let (ok, counts, err) = run(&["program", &robot(file), "--functions", "all", "--counts"]);
        assert!(ok, "{err}");
        let (ok, source, err) = run(&["rust", &robot(file), "--functions", "all"]);
        assert!(ok, "{err}");
        // After `Params::new` (symbolic mode: what the parameters alone give), the functions.
        for line in counts.lines().filter(|l| !l.starts_with("Params::new")) {
            let name = line.split_whitespace().next().unwrap();
            let (_, form) = line
                .split_once("  form: ")
                .unwrap_or_else(|| panic!("{line}"));
            let spec = dynsym_core::codegen::catalogue::spec(name).unwrap();
            assert!(
                spec.forms.iter().any(|f| f.name == form),
                "{file} {name}: `{form}` is not one of its forms"
            );
            let doc = format!(" Form: {form}.\n");
            let at = source
                .find(&format!("pub fn {name}("))
                .unwrap_or_else(|| panic!("{file}: no {name}"));
            let before = &source[..at];
            let last_doc = before.rfind(" Form: ").unwrap();
            assert!(before[last_doc..].starts_with(&doc), "{file} {name}");
        }
    }
    // A 20-link chain has no LDLᵀ form of `forward_dynamics`: neither its doc nor the
    // entry's claims one.
    let fd = dynsym_core::codegen::catalogue::spec("forward_dynamics").unwrap();
    assert!(!fd.doc.contains("LDL"), "{}", fd.doc);
}

#[test]
fn an_unknown_function_is_an_error_listing_the_valid_ones() {
    for command in ["rust", "program", "crate", "eval"] {
        let mut args = vec![command, "x.yaml", "--functions", "gravity,inertia"];
        if command == "crate" {
            args.extend(["-o", "never-written"]);
        }
        if command == "eval" {
            args.extend(["--q", "0"]);
        }
        let (ok, text, err) = run(&args);
        assert!(!ok && text.is_empty(), "{command}");
        for part in [
            "no generated function `inertia`",
            "the functions are mass_matrix, coriolis_matrix, coriolis_torque, gravity, friction, nonlinear_effects",
        ] {
            assert!(err.contains(part), "{command}: {part}: {err}");
        }
        assert!(!std::path::Path::new("never-written").exists());
    }
}

#[test]
fn eval_prints_named_functions_that_agree_with_the_default_keys() {
    let state = [
        "--q",
        "0.1,-0.4,0.3,0.2,0.5,-0.6",
        "--qd",
        "0.3,0.2,-0.1,0.4,0.1,0.2",
    ];
    let (ok, text, err) = run(&[&["eval", &robot("puma560")][..], &state].concat());
    assert!(ok, "{err}");
    let all: Value = serde_json::from_str(&text).unwrap();
    let (ok, text, err) = run(&[
        &["eval", &robot("puma560")][..],
        &state,
        &[
            "--functions",
            "nonlinear_effects,coriolis_matrix,kinetic_energy,forward_dynamics",
        ],
        &["--tau", "1,2,3,0.1,0.2,0.3"],
    ]
    .concat());
    assert!(ok, "{err}");
    let some: Value = serde_json::from_str(&text).unwrap();
    let keys: Vec<&String> = some.as_object().unwrap().keys().collect();
    assert_eq!(keys.len(), 6, "{keys:?}");
    assert_eq!(some["dof"], 6);
    assert_eq!(some["coriolis_matrix"], all["C"]);
    let v = |x: &Value| -> Vec<f64> {
        x.as_array()
            .unwrap()
            .iter()
            .map(|y| y.as_f64().unwrap())
            .collect()
    };
    let h = v(&some["nonlinear_effects"]);
    let cg: Vec<f64> = v(&all["Cqd"])
        .iter()
        .zip(v(&all["g"]))
        .map(|(a, b)| a + b)
        .collect();
    for (a, b) in h.iter().zip(&cg) {
        assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} {b}");
    }
    // D qdd = tau − h at the forward-dynamics result.
    let qdd = v(&some["forward_dynamics"]);
    let d: Vec<Vec<f64>> = all["D"].as_array().unwrap().iter().map(v).collect();
    let tau = [1.0, 2.0, 3.0, 0.1, 0.2, 0.3];
    for k in 0..6 {
        let lhs: f64 = (0..6).map(|j| d[k][j] * qdd[j]).sum();
        assert!(
            (lhs - (tau[k] - h[k])).abs() <= 1e-9 * (1.0 + tau[k].abs()),
            "row {k}"
        );
    }
    assert!(some["kinetic_energy"].as_f64().unwrap() > 0.0);
    // --rnea computes the default keys only.
    let (ok, _, err) = run(&[
        "eval",
        &robot("puma560"),
        "--q",
        "0,0,0,0,0,0",
        "--rnea",
        "--functions",
        "gravity",
    ]);
    assert!(!ok && err.contains("--rnea"), "{err}");
}

#[test]
fn a_singular_mass_matrix_refuses_only_forward_dynamics() {
    let dir = common::scratch("functions");
    let file = dir.join("massless_tip.yaml");
    std::fs::write(
        &file,
        "name: massless_tip\ngravity: [0, -9.81, 0]\nlinks:\n  - name: l1\n    joint: revolute\n    dh: { a: 1, alpha: 0, d: 0 }\n    mass: 1\n    com: [-0.5, 0, 0]\n    inertia: { iyy: 0.1, izz: 0.1 }\n  - name: l2\n    joint: revolute\n    dh: { a: 1, alpha: 0, d: 0 }\n    mass: 0\n    com: [0, 0, 0]\n",
    )
    .unwrap();
    let path = file.to_str().unwrap();
    let (ok, _, err) = run(&["rust", path]);
    assert!(!ok && err.contains("singular"), "{err}");
    let (ok, text, err) = run(&[
        "rust",
        path,
        "--functions",
        "gravity,mass_matrix,inverse_dynamics",
    ]);
    assert!(ok, "{err}");
    assert!(text.contains("pub fn inverse_dynamics("));
    let (ok, _, err) = run(&[
        "eval",
        path,
        "--q",
        "0.1,0.2",
        "--functions",
        "forward_dynamics",
    ]);
    assert!(!ok && err.contains("singular"), "{err}");
    let (ok, _, err) = run(&["eval", path, "--q", "0.1,0.2"]);
    assert!(ok, "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_crate_of_some_functions_passes_its_recorded_checks() {
    // The PUMA (a C that is not symmetric): the recorded C by the Christoffel definition over
    // the Newton–Euler's D, P by forward kinematics.
    let dir = common::scratch("functions-crate");
    let krate = dir.join("puma");
    let (ok, _, err) = run(&[
        "crate",
        &robot("puma560"),
        "-o",
        krate.to_str().unwrap(),
        "--functions",
        "coriolis_matrix,potential_energy,mass_matrix,regressor,standard_parameters,base_regressor,base_parameters",
    ]);
    assert!(ok, "{err}");
    let tests = std::fs::read_to_string(krate.join("tests/reference.rs")).unwrap();
    for part in [
        "coriolis_matrix (per entry)",
        "potential_energy",
        "mass_matrix (per entry)",
        // Y π = tau, with π recorded from the description's fields.
        "regressor · standard parameters",
        "check(i, \"standard_parameters\"",
        "base_regressor · base parameters",
    ] {
        assert!(tests.contains(part), "{part}");
    }
    assert!(!tests.contains("check(i, \"gravity\""));
    common::assert_crate_tests_pass(&krate, &dir.join("target"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A file of the workspace, from its root.
fn workspace_file(relative: &str) -> String {
    format!("{}/../{relative}", env!("CARGO_MANIFEST_DIR"))
}

/// The keys of a JSON object, in order.
fn keys(text: &str) -> Vec<String> {
    let v: Value = serde_json::from_str(text).unwrap();
    v.as_object().unwrap().keys().cloned().collect()
}

#[test]
fn every_catalogue_function_alone_runs_through_program_rust_eval_and_crate() {
    // `--functions base_inverse_dynamics` alone panicked in all four: its `beta` was sized
    // before the base parameters were found. Each name alone, so that a function that needs
    // another's pieces fails here. A robot with joint friction, so that `friction` exists.
    let file = workspace_file("tests/data/synthetic/planar_rr_drives.yaml");
    for spec in dynsym_core::codegen::CATALOGUE {
        let name = spec.name;
        let (ok, text, err) = run(&["program", &file, "--functions", name]);
        assert!(ok, "program {name}: {err}");
        let head = format!("fn {name} (");
        assert!(
            text.lines().any(|l| l.starts_with(&head)),
            "program {name}: {text}"
        );
        let (ok, text, err) = run(&["rust", &file, "--functions", name]);
        assert!(ok, "rust {name}: {err}");
        assert!(text.contains(&format!("pub fn {name}(")), "rust {name}");
        let mut args = vec!["eval", &file, "--functions", name, "--q", "0.3,-0.6"];
        args.extend(["--qd", "0.4,0.9", "--qdd", "-1,2"]);
        if spec.args.contains(&dynsym_core::codegen::Arg::Tau) {
            args.extend(["--tau", "1.5,-0.5"]);
        }
        let (ok, text, err) = run(&args);
        assert!(ok, "eval {name}: {err}");
        let mut want = vec!["dof".to_owned(), "joints".to_owned(), name.to_owned()];
        want.sort();
        assert_eq!(keys(&text), want, "eval {name}");
    }
    // The base parameters' torques agree with the inverse dynamics (beta = the description's).
    let state = ["--q", "0.3,-0.6", "--qd", "0.4,0.9", "--qdd", "-1,2"];
    let value = |name: &str| -> Vec<f64> {
        let (ok, text, err) = run(&[&["eval", &file, "--functions", name][..], &state].concat());
        assert!(ok, "{err}");
        let v: Value = serde_json::from_str(&text).unwrap();
        v[name]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (base, tau) = (value("base_inverse_dynamics"), value("inverse_dynamics"));
    for (a, b) in base.iter().zip(&tau) {
        assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()), "{base:?} {tau:?}");
    }
    let dir = common::scratch("functions-alone");
    let krate = dir.join("base");
    let (ok, _, err) = run(&[
        "crate",
        &file,
        "-o",
        krate.to_str().unwrap(),
        "--functions",
        "base_inverse_dynamics",
    ]);
    assert!(ok, "{err}");
    let lib = std::fs::read_to_string(krate.join("src/lib.rs")).unwrap();
    assert!(lib.contains("pub fn base_inverse_dynamics("), "{lib}");
    let tests = std::fs::read_to_string(krate.join("tests/reference.rs")).unwrap();
    assert!(tests.contains("base_inverse_dynamics"), "{tests}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn parameters_named_as_the_generated_inputs_do_not_replace_them() {
    // A parameter `tau1` was the same symbol as forward_dynamics' torque `tau[0]`, `beta1` as
    // base_inverse_dynamics' `beta[0]`, `pi1_m` as the regressor's standard parameter: the
    // functions read the parameters instead of their arguments (or panicked).
    let file = workspace_file("dynsym/tests/data/colliding_names.yaml");
    let (ok, text, err) = run(&[
        "rust",
        &file,
        "--functions",
        "forward_dynamics,base_inverse_dynamics",
    ]);
    assert!(ok, "{err}");
    let body = |name: &str| {
        let start = text.find(&format!("pub fn {name}(")).unwrap();
        let end = text[start..].find("\n}\n").unwrap();
        &text[start..start + end]
    };
    for arg in ["tau[0]", "tau[1]"] {
        assert!(body("forward_dynamics").contains(arg), "{arg}");
    }
    for arg in ["beta[0]", "beta[2]"] {
        assert!(body("base_inverse_dynamics").contains(arg), "{arg}");
    }
    // `program`'s text tells them apart: the torque `tau1`, the parameter `p.tau2`.
    let (ok, text, err) = run(&["program", &file, "--functions", "forward_dynamics"]);
    assert!(ok, "{err}");
    let words: Vec<&str> = text
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.'))
        .collect();
    for word in ["tau1", "tau2", "p.tau2", "p.beta1"] {
        assert!(words.contains(&word), "{word}: {text}");
    }
    // The crate's recorded checks (values of the numeric Newton–Euler) pass.
    let dir = common::scratch("functions-names");
    let krate = dir.join("names");
    let (ok, _, err) = run(&[
        "crate",
        &file,
        "-o",
        krate.to_str().unwrap(),
        "--functions",
        "inverse_dynamics,forward_dynamics,regressor,standard_parameters,base_regressor,base_parameters,base_inverse_dynamics",
    ]);
    assert!(ok, "{err}");
    common::assert_crate_tests_pass(&krate, &dir.join("target"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn friction_asked_for_a_robot_without_friction_is_an_error_saying_how_to_add_it() {
    let rr = robot("planar_rr");
    for command in ["rust", "program", "crate", "eval"] {
        let mut args = vec![command, rr.as_str(), "--functions", "gravity,friction"];
        if command == "crate" {
            args.extend(["-o", "never-written"]);
        }
        if command == "eval" {
            args.extend(["--q", "0,0"]);
        }
        let (ok, text, err) = run(&args);
        assert!(!ok && text.is_empty(), "{command}");
        for part in [
            "planar_rr.yaml: `friction` was asked for, and robot `planar_rr` has no joint friction",
            "give joints `viscous:` and/or `coulomb:`",
            "--urdf-friction",
        ] {
            assert!(err.contains(part), "{command}: {part}: {err}");
        }
        assert!(!std::path::Path::new("never-written").exists());
    }
    // `all` is every function the robot has.
    let (ok, text, err) = run(&["rust", &rr, "--functions", "all"]);
    assert!(ok && !text.contains("fn friction("), "{err}");
}

#[test]
fn eval_refuses_torques_that_nothing_it_prints_reads() {
    let rr = robot("planar_rr");
    for extra in [
        &["--rnea"][..],
        &[][..],
        &["--functions", "gravity,inverse_dynamics"][..],
    ] {
        let args = [
            &["eval", rr.as_str(), "--q", "0.1,0.2", "--tau", "1,2"][..],
            extra,
        ]
        .concat();
        let (ok, text, err) = run(&args);
        assert!(!ok && text.is_empty(), "{extra:?}");
        assert!(
            err.contains(
                "--tau is read only by `forward_dynamics` and `forward_dynamics_derivatives`"
            ),
            "{extra:?}: {err}"
        );
    }
    let (ok, text, err) = run(&[
        "eval",
        &rr,
        "--q",
        "0.1,0.2",
        "--tau",
        "1,2",
        "--functions",
        "forward_dynamics",
    ]);
    assert!(ok && text.contains("forward_dynamics"), "{err}");
}

#[test]
fn help_lists_every_catalogue_function_and_the_groups_of_with() {
    for command in ["rust", "program", "crate", "eval"] {
        let (ok, text, err) = run(&[command, "--help"]);
        assert!(ok, "{err}");
        let words: Vec<&str> = text
            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .collect();
        for name in dynsym_core::codegen::catalogue::names() {
            assert!(
                words.contains(&name),
                "{command} --help lacks {name}: {text}"
            );
        }
    }
    let (_, text, _) = run(&["eval", "--help"]);
    let flat = text.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        flat.contains(
            "the groups are kinematics, regressor, derivatives (group names, not key names)"
        ),
        "{flat}"
    );
    let (ok, _, err) = run(&[
        "eval",
        &robot("planar_rr"),
        "--q",
        "0,0",
        "--with",
        "regressor,parameters",
    ]);
    assert!(!ok);
    assert!(
        err.contains("`parameters` is a key, not a group: the group `regressor` adds it"),
        "{err}"
    );
}
