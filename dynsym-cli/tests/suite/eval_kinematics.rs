//! `dynsym eval --with kinematics` as scripts use it: the keys it adds and where, the old keys
//! unchanged, the Newton–Euler path agreeing, `--frame` and `--frame-point`, the Panda cut at its
//! hand, and the errors of a bad frame, point or group.

use crate::common::{dynsym, numbers};
use serde_json::Value;

fn robots(file: &str) -> String {
    format!("{}/../robots/{file}", env!("CARGO_MANIFEST_DIR"))
}

/// Standard output of a successful run.
fn stdout(args: &[&str]) -> String {
    let out = dynsym().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&stdout(args)).expect("one JSON object")
}

/// Standard error of a failing run, asserting an exit status of 1 (a bad robot or state) or 2
/// (a bad flag, from the argument parser), no signal, and nothing on standard output.
fn failure(args: &[&str]) -> String {
    let out = dynsym().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        matches!(out.status.code(), Some(1 | 2)),
        "{args:?}: {:?} {err}",
        out.status
    );
    assert!(
        out.stdout.is_empty(),
        "{args:?}: stdout {:?}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    err
}

/// The top-level keys of a JSON object in the order printed (the values hold no strings).
fn keys(text: &str) -> Vec<String> {
    let (mut depth, mut out) = (0, Vec::new());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '{' | '[' => depth += 1,
            '}' | ']' => depth -= 1,
            '"' if depth == 1 => {
                let key: String = chars.by_ref().take_while(|&c| c != '"').collect();
                assert_eq!(chars.peek(), Some(&':'), "a key: {text}");
                out.push(key);
            }
            _ => {}
        }
    }
    out
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap_or_else(|| panic!("not rows: {v}"))
        .iter()
        .map(numbers)
        .collect()
}

/// `max |a − b| / max(‖b‖∞, 1)`.
fn err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

const UR5_Q: &str = "0.3,-0.9,1.2,-0.4,0.7,-1.1";
const UR5_QD: &str = "0.5,-1,0.8,0.3,-0.6,1.2";

/// The kinematics keys of `eval` on the UR5 with `extra` flags.
fn ur5(extra: &[&str]) -> Value {
    let file = robots("ur5.urdf");
    let mut args = vec![
        "eval",
        &file,
        "--q",
        UR5_Q,
        "--qd",
        UR5_QD,
        "--with",
        "kinematics",
    ];
    args.extend_from_slice(extra);
    json(&args)
}

#[test]
fn with_kinematics_appends_three_keys_after_the_unchanged_ones() {
    for (file, n, q, qd) in [
        (
            robots("puma560.yaml"),
            6,
            "0.1,-0.2,0.3,0.4,-0.5,0.6",
            "1,2,-1,0.5,0.2,-0.3",
        ),
        (robots("ur5.urdf"), 6, UR5_Q, UR5_QD),
        (robots("planar_rr.yaml"), 2, "0.4,-0.3", "1.5,-0.5"),
    ] {
        for rnea in [false, true] {
            let mut base = vec!["eval", &file, "--q", q, "--qd", qd];
            if n == 2 {
                base.extend_from_slice(&["--qdd", "0.1,0.2"]);
            }
            if rnea {
                base.push("--rnea");
            }
            let without = stdout(&base);
            let mut args = base.clone();
            args.extend_from_slice(&["--with", "kinematics"]);
            let with = stdout(&args);
            let old = keys(&without);
            let want: &[&str] = if rnea {
                &["dof", "joints", "D", "Cqd", "g", "tau"]
            } else {
                &["dof", "joints", "D", "C", "Cqd", "g", "tau"]
            };
            assert_eq!(old, want, "{file} rnea {rnea}");
            let mut all = old.clone();
            all.extend(["T_tip", "J_tip", "Jdot_qd"].map(String::from));
            assert_eq!(keys(&with), all, "{file} rnea {rnea}: {with}");
            // The old keys print exactly as without `--with`, the new ones after them.
            let head = without.trim_end().strip_suffix('}').unwrap();
            assert!(
                with.starts_with(head) && with[head.len()..].starts_with(",\"T_tip\":"),
                "{file}:\n{without}\n{with}"
            );
            let (a, b): (Value, Value) = (
                serde_json::from_str(&without).unwrap(),
                serde_json::from_str(&with).unwrap(),
            );
            for key in want {
                assert_eq!(a[key], b[key], "{file}: {key}");
            }
            let t = matrix(&b["T_tip"]);
            assert_eq!(t.len(), 4);
            assert!(t.iter().all(|r| r.len() == 4));
            assert_eq!(t[3], [0.0, 0.0, 0.0, 1.0]);
            let j = matrix(&b["J_tip"]);
            assert_eq!(j.len(), 6);
            assert!(j.iter().all(|r| r.len() == n), "{file}: {j:?}");
            assert_eq!(numbers(&b["Jdot_qd"]).len(), 6);
            assert!(numbers(&b["Jdot_qd"]).iter().any(|x| x.abs() > 1e-3));
        }
    }
}

#[test]
fn rnea_with_kinematics_agrees_with_the_generated_functions() {
    let mut worst = 0.0f64;
    for extra in [
        &[][..],
        &["--frame", "forearm_link"],
        &["--frame", "wrist_2_link", "--frame-point", "0.1,-0.05,0.2"],
        &["--frame-point", "0,0,0.0823"],
    ] {
        let generated = ur5(extra);
        let mut args = extra.to_vec();
        args.push("--rnea");
        let rnea = ur5(&args);
        for key in ["T_tip", "J_tip", "Jdot_qd"] {
            let e = err(&numbers(&generated[key]), &numbers(&rnea[key]));
            assert!(e <= 1e-12, "{extra:?}: {key} off by {e:e}");
            worst = worst.max(e);
        }
    }
    println!("eval --with kinematics, generated vs --rnea: worst {worst:.1e}");
}

#[test]
fn frame_picks_a_middle_link_and_frame_point_a_point_of_it() {
    let tip = ur5(&[]);
    let forearm = ur5(&["--frame", "forearm_link"]);
    let j = matrix(&forearm["J_tip"]);
    // Joints 4–6 do not move the forearm; joints 1–3 do.
    for row in &j {
        assert_eq!(row[3..], [0.0; 3], "{j:?}");
    }
    assert!((0..3).all(|c| j.iter().any(|r| r[c] != 0.0)), "{j:?}");
    assert!(matrix(&tip["J_tip"]).iter().any(|r| r[3..] != [0.0; 3]));
    assert_ne!(tip["T_tip"], forearm["T_tip"]);
    // The tip is the last link's frame: `--frame wrist_3_link` is the default.
    assert_eq!(ur5(&["--frame", "wrist_3_link"]), tip);
    // A point: the same rotation, the origin moved by R p, the angular rows unchanged.
    let point = [0.1, -0.05, 0.2];
    let moved = ur5(&["--frame", "forearm_link", "--frame-point", "0.1,-0.05,0.2"]);
    let (t, m) = (matrix(&forearm["T_tip"]), matrix(&moved["T_tip"]));
    for r in 0..3 {
        assert_eq!(t[r][..3], m[r][..3]);
        let want = t[r][3] + (0..3).map(|c| t[r][c] * point[c]).sum::<f64>();
        assert!((m[r][3] - want).abs() < 1e-12, "{t:?} {m:?}");
    }
    let jm = matrix(&moved["J_tip"]);
    assert_eq!(jm[3..], j[3..]);
    assert_ne!(jm[..3], j[..3]);
}

#[test]
fn the_panda_cut_at_its_hand_defaults_to_panda_link7() {
    let file = robots("panda.urdf");
    let q = "0.1,-0.4,0.2,-1.8,0.3,1.5,0.6";
    let base = [
        "eval",
        &file,
        "--tip",
        "panda_hand",
        "--q",
        q,
        "--qd",
        "0.2,0.1,-0.3,0.4,-0.2,0.5,0.1",
        "--with",
        "kinematics",
    ];
    let default = json(&base);
    let mut args = base.to_vec();
    args.extend_from_slice(&["--frame", "panda_link7"]);
    let link7 = json(&args);
    assert_eq!(default["T_tip"], link7["T_tip"]);
    assert_eq!(default, link7);
    let mut args = base.to_vec();
    args.extend_from_slice(&["--frame", "panda_link6"]);
    assert_ne!(default["T_tip"], json(&args)["T_tip"]);
    // The hand sits behind fixed joints: it is a frame fixed to `panda_link7`, 0.107 m along
    // its z axis and turned by −π/4 about it (the URDF's `panda_hand_joint`).
    let mut args = base.to_vec();
    args.extend_from_slice(&["--frame", "panda_hand"]);
    let hand = json(&args);
    args.push("--rnea");
    let hand_rnea = json(&args);
    let m = |v: &Value| -> Vec<Vec<f64>> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            })
            .collect()
    };
    let (t7, th, tr) = (
        m(&link7["T_tip"]),
        m(&hand["T_tip"]),
        m(&hand_rnea["T_tip"]),
    );
    for i in 0..4 {
        for j in 0..4 {
            assert!((th[i][j] - tr[i][j]).abs() < 1e-12, "T_tip {i} {j}");
        }
    }
    // R7ᵀ R_hand = Rz(−π/4), p_hand = p7 + 0.107 z7.
    // The URDF's yaw as written (not π/4: fixed frames keep the file's angles).
    #[allow(clippy::approx_constant)]
    let yaw: f64 = -0.785_398_163_397;
    let (c, s) = (yaw.cos(), yaw.sin());
    let rz = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
    for i in 0..3 {
        for j in 0..3 {
            let rel: f64 = (0..3).map(|k| t7[k][i] * th[k][j]).sum();
            assert!((rel - rz[i][j]).abs() < 1e-12, "R7ᵀ R_hand {i} {j}");
        }
        assert!(
            (th[i][3] - t7[i][3] - 0.107 * t7[i][2]).abs() < 1e-12,
            "p_hand {i}"
        );
    }
    // Its Jacobian: the same angular rows as link 7's, agreeing with the Newton–Euler's.
    let (j7, jh, jr) = (
        m(&link7["J_tip"]),
        m(&hand["J_tip"]),
        m(&hand_rnea["J_tip"]),
    );
    for r in 0..6 {
        for c in 0..7 {
            assert!((jh[r][c] - jr[r][c]).abs() < 1e-12, "J_tip {r} {c}");
            if r >= 3 {
                assert!((jh[r][c] - j7[r][c]).abs() < 1e-12, "angular {r} {c}");
            }
        }
    }
    assert_ne!(j7[0], jh[0]);
    // A frame fixed to the base has no Jacobian: the error says so and lists the frames.
    let mut args = base.to_vec();
    args.extend_from_slice(&["--frame", "panda_link0"]);
    let e = failure(&args);
    assert!(
        e.contains("panda.urdf") && e.contains("immobile base") && e.contains("`panda_hand_tcp`"),
        "{e}"
    );
}

#[test]
fn a_frame_not_in_the_chain_is_an_error_listing_the_links() {
    let file = robots("ur5.urdf");
    let links = [
        "shoulder_link",
        "upper_arm_link",
        "forearm_link",
        "wrist_1_link",
        "wrist_2_link",
        "wrist_3_link",
    ];
    let eval = [
        "eval",
        &file,
        "--q",
        UR5_Q,
        "--with",
        "kinematics",
        "--frame",
        "nosuch",
    ];
    let rnea = [&eval[..], &["--rnea"]].concat();
    let rust = [
        "rust",
        &file,
        "--functions",
        "jacobian",
        "--frame",
        "nosuch",
    ];
    let program = [
        "program",
        &file,
        "--functions",
        "jacobian",
        "--frame",
        "nosuch",
    ];
    for args in [&eval[..], &rnea, &rust, &program] {
        let e = failure(args);
        assert!(e.contains("ur5.urdf"), "{args:?}: {e}");
        assert!(e.contains("nosuch"), "{args:?}: {e}");
        for link in links {
            assert!(e.contains(&format!("`{link}`")), "{args:?}: {e}");
        }
        assert!(e.contains("help:"), "{args:?}: {e}");
    }
    // The same message from eval and rust.
    assert_eq!(failure(&eval), failure(&rust));
    // The YAML names its links too.
    let puma = robots("puma560.yaml");
    let e = failure(&[
        "eval",
        &puma,
        "--q",
        "0,0,0,0,0,0",
        "--with",
        "kinematics",
        "--frame",
        "link7",
    ]);
    assert!(
        e.contains("puma560.yaml") && e.contains("`link7`") && e.contains("`link6`"),
        "{e}"
    );
}

#[test]
fn bad_groups_points_and_conflicts_are_clear_errors() {
    let file = robots("planar_rr.yaml");
    let eval = ["eval", &file, "--q", "0.1,0.2"];
    let run = |extra: &[&str]| failure(&[&eval[..], extra].concat());
    let e = run(&["--with", "nosuch"]);
    assert!(
        e.contains("no group `nosuch`") && e.contains("kinematics"),
        "{e}"
    );
    let e = run(&["--with", "kinematics,nosuch"]);
    assert!(e.contains("no group `nosuch`"), "{e}");
    let e = run(&["--with", "kinematics", "--frame-point", "1,2"]);
    assert!(
        e.contains("`1,2` is not a point") && e.contains("three numbers"),
        "{e}"
    );
    let e = run(&["--with", "kinematics", "--frame-point", "1,2,inf"]);
    assert!(e.contains("`inf`") && e.contains("finite"), "{e}");
    let e = run(&["--with", "kinematics", "--frame-point", "1,2,nan"]);
    assert!(e.contains("`nan`"), "{e}");
    let e = run(&["--with", "kinematics", "--frame-point", "1,2,x"]);
    assert!(e.contains("is not a point"), "{e}");
    let e = run(&["--with", "kinematics", "--functions", "gravity"]);
    assert!(
        e.contains("--with") && e.contains("--functions") && e.contains("cannot be used"),
        "{e}"
    );
    // The same point errors from `dynsym rust`.
    let e = failure(&[
        "rust",
        &file,
        "--functions",
        "jacobian",
        "--frame-point",
        "1,2,inf",
    ]);
    assert!(e.contains("`inf`"), "{e}");
}

/// `--frame` or `--frame-point` where no function of the frame is computed would change
/// nothing: an error, not a flag silently ignored.
#[test]
fn a_frame_without_a_function_of_it_is_an_error() {
    let file = robots("ur5.urdf");
    for args in [
        vec!["eval", &file, "--q", UR5_Q, "--frame", "forearm_link"],
        vec!["eval", &file, "--q", UR5_Q, "--frame-point", "0,0,0.1"],
        vec![
            "eval",
            &file,
            "--q",
            UR5_Q,
            "--functions",
            "gravity",
            "--frame",
            "tool0",
        ],
        vec!["rust", &file, "--functions", "gravity", "--frame", "tool0"],
        vec![
            "program",
            &file,
            "--functions",
            "mass_matrix",
            "--frame-point",
            "0,0,1",
        ],
    ] {
        let e = failure(&args);
        assert!(
            e.contains("--frame") && e.contains("jacobian"),
            "{args:?}: {e}"
        );
    }
    // With a function of the frame, the same flags work.
    let out = stdout(&[
        "eval",
        &file,
        "--q",
        UR5_Q,
        "--functions",
        "jacobian",
        "--frame",
        "tool0",
    ]);
    assert!(out.contains("\"jacobian\""), "{out}");
}
