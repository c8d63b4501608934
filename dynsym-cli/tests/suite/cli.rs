//! The `dynsym` command as a user runs it.

use crate::common;

use assert_cmd::Command;
use serde_json::Value;
use std::path::Path;

fn robot(name: &str) -> String {
    format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"))
}

fn dynsym() -> Command {
    Command::cargo_bin("dynsym").expect("the dynsym binary is built")
}

/// The binary as a plain `std::process::Command`, to give it any standard output.
fn raw() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_dynsym"))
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
    assert_eq!(sorted, ["C", "Cqd", "D", "dof", "g", "joints", "tau"]);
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
    let dir = common::scratch("cli-test");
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
        .args(["program", &robot("planar_rr"), "--functions", "mass_matrix"])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    // What Params::new prepares from the parameters first, then the function reading it.
    assert!(text.starts_with("fn Params::new ("), "{text}");
    assert!(text.contains("\nfn mass_matrix ("), "{text}");
    assert!(text.contains("k0"), "{text}");
    assert!(text.contains("t0 = cos(q2)"), "{text}");
    let out = dynsym()
        .args(["program", &robot("planar_rr"), "--function", "nope"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("no generated function `nope`; the functions are mass_matrix")
    );
}

#[test]
fn generated_crate_builds_and_passes_its_own_tests() {
    let dir = common::scratch("crate-test");
    let krate = dir.join("planar-rr");
    write_crate("planar_rr", &krate);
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
    common::assert_crate_tests_pass(&krate, &dir.join("target"));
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

/// The generated code fuses `a·b + c` where the target has FMA instructions: a crate built so
/// passes the same recorded checks (1e-9). Skipped where the machine has no FMA.
#[test]
fn generated_crate_with_fused_multiply_adds_passes_its_own_tests() {
    #[cfg(target_arch = "x86_64")]
    let fma = std::arch::is_x86_feature_detected!("fma");
    #[cfg(not(target_arch = "x86_64"))]
    let fma = false;
    if !fma {
        eprintln!("skipped: this machine has no FMA instructions");
        return;
    }
    // The PUMA with its drives and every function: the friction, the joint terms' regressor
    // columns and the regrouped model in a crate too.
    let dir = scratch("fma");
    let krate = dir.join("puma");
    let out = dynsym()
        .args([
            "crate",
            &robot("puma560_drives"),
            "--functions",
            "all",
            "-o",
        ])
        .arg(&krate)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lib = std::fs::read_to_string(krate.join("src/lib.rs")).unwrap();
    assert!(lib.contains("a.mul_add(b, c)") && lib.matches("fma(").count() > 100);
    for f in [
        "pub fn friction(",
        "pub fn base_inverse_dynamics(",
        "fn sgn(x: f64)",
    ] {
        assert!(lib.contains(f), "{f}");
    }
    // Its `forward_dynamics_derivatives` is over `MAX_STATEMENTS`: split for builds with debug
    // assertions, whole without. The other crate tests and the derives build the split one;
    // this build, without debug assertions, builds and checks the whole one.
    let whole =
        lib.find("#[cfg(not(debug_assertions))]\n/// The derivatives of `forward_dynamics`");
    assert!(whole.is_some_and(|at| lib[at..].contains("pub fn forward_dynamics_derivatives(")));
    assert!(lib.contains("fn forward_dynamics_derivatives_part1("));
    common::assert_crate_tests_pass_with(
        &krate,
        &dir.join("target"),
        &[
            // No warning either: a user's `-D warnings` build must pass.
            ("RUSTFLAGS", "-C target-feature=+fma -D warnings"),
            ("CARGO_PROFILE_DEV_DEBUG_ASSERTIONS", "false"),
        ],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `dynsym crate` of a bundled robot into `krate`, which must succeed.
fn write_crate(name: &str, krate: &std::path::Path) {
    let out = dynsym()
        .args(["crate", &robot(name), "-o", krate.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A fresh scratch folder for one test, removed when dropped.
fn scratch(name: &str) -> common::Scratch {
    common::scratch(&format!("cli-{name}"))
}

/// The names in a folder, sorted.
fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// One invocation of every subcommand that prints to standard output, and of help and version.
fn printing_commands() -> Vec<Vec<String>> {
    let puma = robot("puma560");
    [
        vec!["derive", &puma],
        vec!["eval", &puma, "--q", "0,0,0,0,0,0"],
        vec!["latex", &puma],
        vec!["text", &puma],
        vec!["rust", &puma],
        vec!["program", &puma],
        vec!["--help"],
        vec!["eval", "--help"],
        vec!["--version"],
    ]
    .into_iter()
    .map(|v| v.into_iter().map(String::from).collect())
    .collect()
}

#[test]
fn eval_refuses_a_state_whose_results_overflow() {
    // Row 2 of issue 8: this printed `null` for Cqd and tau, with status 0.
    let rr = robot("planar_rr");
    let cases: [(&[&str], &str); 4] = [
        (
            &["--q", "0,0", "--qd", "1e200,1e200"],
            "the Coriolis torque `Cqd` overflows at this state: entry 1 is NaN",
        ),
        (
            &["--q", "0,0", "--qd", "1e200,1e200", "--rnea"],
            "the Coriolis torque `Cqd` overflows at this state",
        ),
        (
            &["--q", "0,0", "--qdd", "1e308,1e308"],
            "the joint torque `tau` overflows at this state: entry 1 is inf",
        ),
        (
            &["--q", "0,0", "--qdd", "1e308,1e308", "--rnea"],
            "the joint torque `tau` overflows at this state",
        ),
    ];
    for (state, want) in cases {
        let out = dynsym().arg("eval").arg(&rr).args(state).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{state:?}: {err}");
        assert!(out.stdout.is_empty(), "{state:?}: nothing on stdout");
        assert!(err.contains(want), "{state:?}: {err}");
        assert!(err.contains("pass smaller --qd"), "{state:?}: {err}");
    }
    // Large but representable results still print, as numbers.
    let el = json(&["eval", &rr, "--q", "0,0", "--qd", "1e100,1e100"]);
    assert!(numbers(&el["tau"]).iter().all(|x| x.is_finite()));
}

#[test]
fn every_printing_subcommand_reports_a_full_disk() {
    // Row 5 of issue 8: `eval > /dev/full` panicked in println!.
    for args in printing_commands() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = raw().args(&args).stdout(full).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(
            err, "error: cannot write to standard output: No space left on device (os error 28)\n",
            "{args:?}"
        );
    }
    // And `-o /dev/full` (written directly: a device).
    let puma = robot("puma560");
    for args in [
        vec!["rust", &puma, "-o", "/dev/full"],
        vec!["latex", &puma, "-o", "/dev/full"],
        vec!["convert", &puma, "-o", "/dev/full"],
    ] {
        let out = dynsym().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(
            err, "error: cannot write /dev/full: No space left on device (os error 28)\n",
            "{args:?}"
        );
    }
}

#[test]
fn a_closed_pipe_ends_the_command_quietly_with_status_141() {
    // Row 13 of issue 8: `dynsym derive … | head` printed `error: Broken pipe`, status 1.
    for args in printing_commands() {
        // The reader is gone before the command writes: every write gets EPIPE.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = raw().args(&args).stdout(writer).output().unwrap();
        assert_eq!(out.status.code(), Some(141), "{args:?}");
        assert!(
            out.stderr.is_empty(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // As `| head -c 100` does it: read a little, then close. The Panda's derive output (5 MB)
    // is larger than a pipe's buffer, so the command is still writing when the pipe closes.
    let mut child = raw()
        .args(["derive", &robot("panda")])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let mut head = [0u8; 100];
    std::io::Read::read_exact(&mut stdout, &mut head).unwrap();
    drop(stdout);
    let out = child.wait_with_output().unwrap();
    assert!(head.starts_with(b"robot panda"));
    assert_eq!(out.status.code(), Some(141));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn crate_force_replaces_only_a_generated_crate_and_leaves_no_strays() {
    // Row 9 of issue 8: `crate -o EXISTING_FILE --force` replaced the file, exited 1 and left
    // `.FILE.old-PID`.
    let dir = scratch("force");
    let rr = robot("planar_rr");
    let krate = |out: &std::path::Path, force: bool| {
        let mut cmd = dynsym();
        cmd.args(["crate", &rr, "-o", out.to_str().unwrap()]);
        if force {
            cmd.arg("--force");
        }
        cmd.output().unwrap()
    };
    let file = dir.join("notes.txt");
    std::fs::write(&file, "mine").unwrap();
    let out = krate(&file, true);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("notes.txt exists and is a regular file, not a folder"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
    // A folder dynsym did not write.
    let mine = dir.join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("keep.txt"), "keep").unwrap();
    let out = krate(&mine, true);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("is a folder that `dynsym crate` did not write"),
        "{err}"
    );
    assert_eq!(entries(&mine), ["keep.txt"]);
    // A parent that is a file, and one that does not exist.
    for (out, want) in [
        (file.join("krate"), "Not a directory"),
        (dir.join("no/such/krate"), "the folder"),
    ] {
        let run = krate(&out, true);
        let err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{err}");
        assert!(err.contains(want), "{err}");
    }
    // A read-only parent (where the permission holds: not as root).
    let locked = dir.join("locked");
    std::fs::create_dir(&locked).unwrap();
    let mut perms = std::fs::metadata(&locked).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o555);
    std::fs::set_permissions(&locked, perms.clone()).unwrap();
    let enforced = std::fs::create_dir(locked.join("probe")).is_err();
    if enforced {
        let run = krate(&locked.join("krate"), false);
        let err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{err}");
        assert!(err.contains("Permission denied"), "{err}");
        assert!(entries(&locked).is_empty());
    } else {
        std::fs::remove_dir(locked.join("probe")).unwrap();
    }
    // A parent not even root may write into (sysfs), for -o of a file and of a folder.
    if std::path::Path::new("/sys/kernel").is_dir() {
        for args in [
            vec!["crate", rr.as_str(), "-o", "/sys/dynsym-krate"],
            vec!["rust", rr.as_str(), "-o", "/sys/dynsym.rs"],
        ] {
            let run = dynsym().args(&args).output().unwrap();
            let err = String::from_utf8_lossy(&run.stderr);
            assert_eq!(run.status.code(), Some(1), "{err}");
            assert!(
                err.contains("cannot create the temporary /sys/.dynsym"),
                "{err}"
            );
        }
    }
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o755);
    std::fs::set_permissions(&locked, perms).unwrap();
    // A generated crate is replaced, in place.
    let generated = dir.join("planar-rr");
    assert!(krate(&generated, false).status.success());
    std::fs::write(generated.join("Cargo.lock"), "# built once").unwrap();
    let out = krate(&generated, true);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        !generated.join("Cargo.lock").exists(),
        "replaced as a whole"
    );
    assert!(generated.join("src/lib.rs").is_file());
    assert_eq!(
        entries(&dir),
        ["locked", "mine", "notes.txt", "planar-rr"],
        "no strays"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn o_writes_through_symlinks_and_into_fifos_and_devices() {
    // Row 10 of issue 8: `-o` onto a symlink, FIFO or device replaced it by a regular file.
    use std::os::unix::fs::FileTypeExt as _;
    let dir = scratch("o");
    let rr = robot("planar_rr");
    let module = dynsym().args(["rust", &rr]).output().unwrap().stdout;
    let run = |args: &[&str]| {
        let out = dynsym().args(args).output().unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        out.stdout
    };
    let is_link = |p: &std::path::Path| {
        std::fs::symlink_metadata(p)
            .unwrap()
            .file_type()
            .is_symlink()
    };
    // A symlink to a file: the target is replaced, the link stays.
    let target = dir.join("target.rs");
    std::fs::write(&target, "old").unwrap();
    let link = dir.join("link.rs");
    std::os::unix::fs::symlink("target.rs", &link).unwrap();
    run(&["rust", &rr, "-o", link.to_str().unwrap()]);
    assert!(is_link(&link));
    assert_eq!(std::fs::read(&target).unwrap(), module);
    // A dangling symlink: its target is created.
    let dangling = dir.join("dangling.yaml");
    std::os::unix::fs::symlink("created.yaml", &dangling).unwrap();
    run(&["convert", &rr, "-o", dangling.to_str().unwrap()]);
    assert!(is_link(&dangling));
    assert!(
        std::fs::read_to_string(dir.join("created.yaml"))
            .unwrap()
            .contains("name: planar_rr")
    );
    // A FIFO: written directly, and still a FIFO.
    let fifo = dir.join("fifo.tex");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    run(&["latex", &rr, "-o", fifo.to_str().unwrap()]);
    let tex = reader.join().unwrap();
    assert_eq!(tex, run(&["latex", &rr]));
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    // Devices: /dev/null takes the output, /dev/stdout is standard output.
    assert!(run(&["rust", &rr, "-o", "/dev/null"]).is_empty());
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    assert_eq!(run(&["rust", &rr, "-o", "/dev/stdout"]), module);
    assert!(is_link(std::path::Path::new("/dev/stdout")));
    let to_stderr = dynsym()
        .args(["rust", &rr, "-o", "/dev/stderr"])
        .output()
        .unwrap();
    assert!(to_stderr.status.success() && to_stderr.stdout.is_empty());
    assert_eq!(to_stderr.stderr, module);
    // A symlink to a generated crate's folder: the folder is replaced, the link stays.
    let real = dir.join("real-crate");
    run(&["crate", &rr, "-o", real.to_str().unwrap()]);
    let crate_link = dir.join("crate-link");
    std::os::unix::fs::symlink("real-crate", &crate_link).unwrap();
    let lib = std::fs::read_to_string(real.join("src/lib.rs")).unwrap();
    std::fs::write(real.join("src/lib.rs"), format!("{lib}// edited\n")).unwrap();
    run(&["crate", &rr, "-o", crate_link.to_str().unwrap(), "--force"]);
    assert!(is_link(&crate_link));
    assert_eq!(
        std::fs::read_to_string(real.join("src/lib.rs")).unwrap(),
        lib
    );
    // A file the generator does not write is not deleted through the link either.
    std::fs::write(real.join("stale.txt"), "").unwrap();
    let out = dynsym()
        .args(["crate", &rr, "-o", crate_link.to_str().unwrap(), "--force"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("which --force would delete: stale.txt"));
    assert!(is_link(&crate_link) && real.join("stale.txt").is_file());
    std::fs::remove_file(real.join("stale.txt")).unwrap();
    // -o onto a folder is an error.
    let out = dynsym()
        .args(["rust", &rr, "-o", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("is a folder; -o names the file to write")
    );
    assert_eq!(
        entries(&dir),
        [
            "crate-link",
            "created.yaml",
            "dangling.yaml",
            "fifo.tex",
            "link.rs",
            "real-crate",
            "target.rs"
        ],
        "no strays"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn read_errors_say_the_os_error_once_and_invalid_utf8_its_place() {
    // Row 12 of issue 8: `No such file or directory (os error 2): No such file or directory
    // (os error 2)`, and invalid UTF-8 without a place.
    let dir = scratch("read");
    let missing = dir.join("missing.yaml");
    for sub in ["derive", "convert"] {
        let mut cmd = dynsym();
        cmd.args([sub, missing.to_str().unwrap()]);
        if sub == "convert" {
            cmd.args(["-o", dir.join("out.yaml").to_str().unwrap()]);
        }
        let out = cmd.output().unwrap();
        assert_eq!(out.status.code(), Some(1));
        assert_eq!(
            String::from_utf8_lossy(&out.stderr),
            format!(
                "error: {}: cannot read the file: No such file or directory (os error 2)\n",
                missing.display()
            ),
            "{sub}"
        );
    }
    let out = dynsym()
        .args(["derive", dir.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        err.lines().filter(|l| l.starts_with("error: ")).count(),
        1,
        "{err}"
    );
    assert!(
        err.contains("the path is a directory; a description is read from a regular file"),
        "{err}"
    );
    // Invalid UTF-8: line 3, after `# é` (column 4 in characters; byte offset 27).
    for (name, text) in [
        (
            "latin1.yaml",
            &b"name: x\ngravity: [0, 0, 1]\n# \xc3\xa9\xff\n"[..],
        ),
        (
            "latin1.urdf",
            &b"<robot name=\"x\">\n<link name=\"a\"/>\n# \xc3\xa9\xff\n</robot>\n"[..],
        ),
    ] {
        let file = dir.join(name);
        std::fs::write(&file, text).unwrap();
        let at = text.iter().position(|&b| b == 0xff).unwrap();
        for sub in ["derive", "convert"] {
            let mut cmd = dynsym();
            cmd.args([sub, file.to_str().unwrap()]);
            if sub == "convert" {
                cmd.args(["-o", dir.join("out.yaml").to_str().unwrap()]);
            }
            let out = cmd.output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{err}");
            assert!(
                err.contains(&format!(
                    "{name}:3:4: invalid UTF-8 at byte offset {at} (byte 0xff)"
                )),
                "{sub} {name}: {err}"
            );
        }
    }
    assert!(!dir.join("out.yaml").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn o_writes_the_full_text_of_derive_text_and_latex() {
    // Issue 9: `derive` and `text` gain `-o`; with it nothing is printed unless `--summary`.
    let dir = scratch("o-text");
    let puma = robot("puma560");
    for (command, name) in [("derive", "d.txt"), ("text", "t.txt"), ("latex", "l.tex")] {
        let printed = dynsym().args([command, &puma]).output().unwrap();
        assert!(printed.status.success());
        assert!(printed.stdout.len() > 10_000, "{command}");
        let file = dir.join(name);
        let out = dynsym()
            .args([command, &puma, "-o", file.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(out.status.success(), "{command}");
        assert!(out.stdout.is_empty(), "{command}");
        assert_eq!(std::fs::read(&file).unwrap(), printed.stdout, "{command}");
        // With --summary the file still gets everything, and the summary says where it is.
        std::fs::remove_file(&file).unwrap();
        let out = dynsym()
            .args([command, &puma, "-o", file.to_str().unwrap(), "--summary"])
            .output()
            .unwrap();
        assert!(out.status.success(), "{command}");
        assert_eq!(std::fs::read(&file).unwrap(), printed.stdout, "{command}");
        let summary = String::from_utf8(out.stdout).unwrap();
        assert!(
            summary.contains(&format!("the full text is in {}", file.display())),
            "{command}: {summary}"
        );
    }
    assert_eq!(entries(&dir), ["d.txt", "l.tex", "t.txt"], "no strays");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_summary_of_a_large_text_is_short_with_sizes_counts_and_hints() {
    // Issue 9: the Panda's `derive` is 5.1 MB of text; on a terminal (here: --summary) it is a
    // summary of a few lines instead.
    let panda = robot("panda");
    let out = dynsym()
        .args(["derive", &panda, "--summary"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.len() < 2000 && text.lines().count() < 20, "{text}");
    for part in [
        "robot panda: 7 joints\n",
        "the full text is 5.0 MB in 265 lines, too long for a terminal",
        "mass matrix D(q)",
        "28 entries",
        "Christoffel symbols c_ijk",
        "Coriolis matrix C(q, qd)",
        "49 entries",
        "gravity g(q)",
        "7 entries",
        "MB of text",
        "nodes: D ",
        "the shortest non-zero entries:\n  d77 = ",
        &format!("`dynsym derive {panda} -o panda.txt` writes it to a file"),
        &format!("`dynsym derive {panda} --full | less` pages it"),
        &format!("`dynsym program {panda}`"),
        &format!("`dynsym rust {panda}`"),
    ] {
        assert!(text.contains(part), "missing `{part}` in:\n{text}");
    }
    // `text` and `latex`: the sections' sizes, the node counts, the hints with their flags.
    for (args, file) in [
        (vec!["text", &panda, "--digits", "3"], "panda.txt"),
        (vec!["latex", &panda, "--standalone"], "panda.tex"),
    ] {
        let mut with = args.clone();
        with.push("--summary");
        let out = dynsym().args(&with).output().unwrap();
        assert!(out.status.success(), "{args:?}");
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.len() < 2000 && text.lines().count() < 20, "{text}");
        let command = args.join(" ");
        for part in [
            "robot panda: 7 joints\n",
            "too long for a terminal",
            "lines, ",
            "kB of text",
            "nodes: D ",
            &format!("`dynsym {command} -o {file}`"),
            &format!("`dynsym {command} --full | less`"),
            "`dynsym program ",
        ] {
            assert!(
                text.contains(part),
                "{args:?}: missing `{part}` in:\n{text}"
            );
        }
        assert!(
            text.to_lowercase().contains("mass matrix"),
            "{args:?}: {text}"
        );
    }
    // --full and --summary contradict each other: a usage error.
    let out = dynsym()
        .args(["derive", &panda, "--full", "--summary"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
}

/// An `n`-joint spatial chain (standard DH, twists of ±90° and 0 in turn, one joint in five
/// prismatic): its closed forms grow exponentially with `n`.
fn spatial_chain(n: usize) -> String {
    let mut s = format!("name: spatial{n}\ngravity: [0, 0, -9.81]\nlinks:\n");
    for i in 1..=n {
        let alpha = ["1.5707963267948966", "-1.5707963267948966", "0"][i % 3];
        let prismatic = i % 5 == 3;
        s.push_str(&format!(
            "  - name: link{i}\n    joint: {}\n    dh: {{ a: {}, alpha: {alpha}, {}: {} }}\n    mass: {}\n    com: [{}, {}, 0.03]\n    inertia: {{ ixx: {}, iyy: 0.025, izz: 0.03, ixy: 0.001, ixz: 0, iyz: 0.0005 }}\n",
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
fn a_long_chain_stops_at_the_budget_saying_how_large_and_what_to_use() {
    // Issue 9: the closed forms of a 14-joint spatial chain are past the budget (planar chains
    // now fit to 40 links); the command stops within seconds, prints nothing, and says the size
    // and the commands that work instead.
    let dir = scratch("budget14");
    let file = dir.join("s14.yaml");
    std::fs::write(&file, spatial_chain(14)).unwrap();
    let path = file.to_str().unwrap();
    for args in [
        vec!["derive", path, "--numeric"],
        vec!["latex", path, "--numeric"],
        vec!["derive", path],
    ] {
        // Stopped by the budget (its limit named below), not by the time it took.
        let out = dynsym().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
        for part in [
            &format!("error: {path} (14 joints): the expanded closed form of "),
            "grows too large: ",
            "`dynsym program` or `dynsym rust`",
            "`dynsym crate`",
            "`dynsym eval` for numbers",
        ] {
            assert!(err.contains(part), "{args:?}: missing `{part}` in {err}");
        }
        assert!(
            err.contains("units of work") || err.contains("terms (the limit is"),
            "{args:?}: {err}"
        );
        // --numeric is suggested only where it is not given.
        let numeric = args.contains(&"--numeric");
        assert_eq!(err.contains("derive with --numeric"), !numeric, "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn standard_error_gets_no_progress_when_it_is_not_a_terminal() {
    // Issue 9: the spinner is drawn only on a terminal; captured, standard error stays empty.
    let puma = robot("puma560");
    for command in ["derive", "text", "latex"] {
        let out = dynsym().args([command, &puma]).output().unwrap();
        assert!(out.status.success(), "{command}");
        assert!(
            out.stderr.is_empty(),
            "{command}: {:?}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!out.stdout.contains(&b'\r') && !out.stdout.contains(&0x1b));
    }
}

/// Runs the binary with standard output and standard error on a new pseudo-terminal, as in a
/// user's terminal; returns the status and everything the terminal received.
fn on_a_terminal(args: &[&str]) -> (std::process::ExitStatus, String) {
    use std::io::Read as _;
    use std::os::fd::{FromRawFd as _, OwnedFd};
    let (mut master, mut slave) = (0, 0);
    // SAFETY: openpty writes two new descriptors into the integers given; the null pointers
    // ask for no name and the default terminal settings and size.
    let r = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            std::ptr::null_mut(),
            std::ptr::null(),
            std::ptr::null(),
        )
    };
    assert_eq!(r, 0, "openpty: {}", std::io::Error::last_os_error());
    // SAFETY: both descriptors are new and owned here alone.
    let (master, slave) = unsafe { (OwnedFd::from_raw_fd(master), OwnedFd::from_raw_fd(slave)) };
    let mut child = raw()
        .args(args)
        .stdin(std::process::Stdio::null())
        .stdout(slave.try_clone().unwrap())
        .stderr(slave)
        .env_remove("TERM")
        .spawn()
        .unwrap();
    // The parent's copies of the terminal's other end are closed (moved into the Command,
    // dropped with it): reading ends with EIO once the child has exited.
    let reader = std::thread::spawn(move || {
        let mut file = std::fs::File::from(master);
        let mut all = Vec::new();
        let mut buf = [0u8; 65536];
        loop {
            match file.read(&mut buf) {
                Ok(0) | Err(_) => break,
                Ok(n) => all.extend_from_slice(&buf[..n]),
            }
        }
        all
    });
    let status = child.wait().unwrap();
    let bytes = reader.join().unwrap();
    (status, String::from_utf8_lossy(&bytes).into_owned())
}

#[test]
fn on_a_terminal_a_large_text_is_summarised_and_the_spinner_cleared() {
    // Issue 9: the Panda's 5.1 MB `derive` is a summary on a terminal; `--full` prints it all;
    // the spinner, if it was drawn, is cleared before the output (a line erased: ESC [2K).
    let panda = robot("panda");
    let (status, shown) = on_a_terminal(&["derive", &panda]);
    assert!(status.success(), "{shown}");
    assert!(shown.len() < 4000, "{} bytes: {shown}", shown.len());
    let text = shown.rsplit("\x1b[2K").next().unwrap();
    assert!(text.starts_with("robot panda: 7 joints"), "{shown:?}");
    assert!(text.contains("too long for a terminal"), "{text}");
    assert!(text.contains("--full | less"), "{text}");
    assert!(!text.contains('\x1b'), "{text:?}");
    let (status, shown) = on_a_terminal(&["derive", &panda, "--full"]);
    assert!(status.success());
    assert!(shown.len() > 5_000_000, "{}", shown.len());
    // A small text is printed in full.
    let (status, shown) = on_a_terminal(&["derive", &robot("planar_rr")]);
    assert!(status.success());
    assert!(shown.contains("d22 = Izz2 + m2*ac2^2"), "{shown}");
    // An error: the spinner gone, the message on a line of its own.
    let (status, shown) = on_a_terminal(&["derive", "no/such.yaml"]);
    assert_eq!(status.code(), Some(1));
    let text = shown.rsplit("\x1b[2K").next().unwrap();
    assert!(text.starts_with("error: "), "{shown:?}");
}

/// [`spatial_chain`] with `ixx` cycling over ten values (physical at any length).
fn long_spatial_chain(n: usize) -> String {
    let mut s = spatial_chain(n);
    for i in (10..=n).rev() {
        s = s.replace(
            &format!("ixx: {}, iyy", 0.02 + 0.001 * i as f64),
            &format!("ixx: {}, iyy", 0.02 + 0.001 * (i % 10) as f64),
        );
    }
    s
}

#[test]
fn base_parameters_past_the_rank_limit_are_refused_up_front() {
    // Issue 22, row 6: the rank analysis of a 1,000-link chain (1,000 joints × 10,000 standard
    // parameters) is past `MAX_RANK_SIZE`; every command that would run it refuses before
    // deriving anything, naming the file, the joints, the size and the limit, and what works.
    let dir = scratch("rank1000");
    let file = dir.join("s1000.yaml");
    std::fs::write(&file, long_spatial_chain(1000)).unwrap();
    let path = file.to_str().unwrap();
    let q = vec!["0"; 1000].join(",");
    for args in [
        vec!["identify", path],
        vec!["eval", path, "--q", &q, "--with", "regressor"],
        vec!["eval", path, "--q", &q, "--functions", "base_parameters"],
        vec!["rust", path, "--functions", "base_regressor"],
        vec!["rust", path, "--functions", "base_inverse_dynamics"],
    ] {
        let out = dynsym().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
        for part in [
            &format!(
                "error: {path}: the base parameters of this 1000-joint chain are out of reach"
            ),
            "1000 joints × 10000 parameters = 10000000, more than the 225000 it takes on",
            "help: find the base parameters of a chain of at most 150 links",
        ] {
            assert!(err.contains(part), "{args:?}: missing `{part}` in {err}");
        }
    }
    // A 30-link chain is within it, its regressor stacked over fewer states than asked for.
    let small = dir.join("s30.yaml");
    std::fs::write(&small, long_spatial_chain(30)).unwrap();
    let out = dynsym()
        .args(["identify", small.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // 30 joints: 80 states make the 2,400 rows, more than four per regrouped parameter.
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("stacked over 80 random states"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn code_whose_results_alone_pass_the_emitted_size_is_refused_before_it_is_built() {
    // Issue 22, row 6: `rust`, `program` and `crate` on a 1,000-link chain built for minutes
    // and gigabytes before the statement limit refused them. Its default functions return
    // 6,028,024 numbers, each an assignment of the emitted code: refused at once, nothing
    // built. `program --counts` emits nothing, so it is not refused by that count.
    let dir = scratch("results1000");
    let file = dir.join("s1000.yaml");
    std::fs::write(&file, long_spatial_chain(1000)).unwrap();
    let path = file.to_str().unwrap();
    let out_dir = dir.join("crate");
    for args in [
        vec!["rust", path],
        vec!["program", path],
        vec!["crate", path, "-o", out_dir.to_str().unwrap()],
        vec!["rust", path, "--functions", "mass_matrix"],
    ] {
        let out = dynsym().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
        for part in [
            &format!(
                "error: {path}: the generated code of this 1000-joint chain is too large: its functions return "
            ),
            "more than the 800000 statements that are emitted; nothing was built",
            "help: ask for fewer functions",
            "dynsym eval",
        ] {
            assert!(err.contains(part), "{args:?}: missing `{part}` in {err}");
        }
    }
    assert!(!out_dir.exists(), "crate wrote {}", out_dir.display());
    // The mass matrix alone returns 10⁶ numbers; the Newton–Euler torques 1,000.
    let out = dynsym()
        .args(["rust", path, "--functions", "mass_matrix"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("return 1000000 numbers"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn identify_prints_the_base_parameters() {
    let out = dynsym()
        .args(["identify", &robot("planar_rr")])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("20 standard parameters"), "{text}");
    assert!(text.contains("base parameters (6, the rank"), "{text}");
    assert!(
        text.contains("  b1 = a1·m1 + mx1 + a1·m2   (= 1.5)"),
        "{text}"
    );
    assert!(
        text.contains("  b3 = a1^2·m1 + 2·a1·mx1 + izz1 + a1^2·m2   (= 1.35)"),
        "{text}"
    );
    assert!(!text.contains("note:"), "exact: {text}");
    assert!(
        text.contains("not in the dynamics at all (12): mz1, ixx1"),
        "{text}"
    );
    // The same text twice (a fixed seed).
    let again = dynsym()
        .args(["identify", &robot("planar_rr")])
        .output()
        .unwrap();
    assert_eq!(again.stdout, text.as_bytes());
    let out = dynsym()
        .args(["identify", "no/such/file.yaml"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/file.yaml"));
}

/// `dynsym identify ROBOT --data DATA`.
fn identify_data(robot: &str, data: &std::path::Path) -> std::process::Output {
    dynsym()
        .args(["identify", robot, "--data", data.to_str().unwrap()])
        .output()
        .unwrap()
}

#[test]
fn identify_estimates_the_base_parameters_from_samples() {
    let dir = scratch("identify");
    let robot_path = robot("planar_rr");
    let arm = dynsym_core::robot::load(std::path::Path::new(&robot_path)).unwrap();
    let rnea = dynsym_core::rnea::Rnea::new(&arm, &arm.parameter_values());
    let mut csv = String::from("t, q1, q2, qd1, qd2, qdd1, qdd2, tau1, tau2\n");
    for k in 0..80 {
        let t = k as f64 * 0.1;
        let q = [0.8 * (0.7 * t).sin() + 0.3, 1.1 * (1.3 * t).cos()];
        let qd = [0.56 * (0.7 * t).cos(), -1.43 * (1.3 * t).sin()];
        let qdd = [-0.392 * (0.7 * t).sin(), -1.859 * (1.3 * t).cos()];
        let tau = rnea.torques(&q, &qd, &qdd);
        csv.push_str(&format!(
            "{t}, {}, {}, {}, {}, {}, {}, {}, {}\n",
            q[0], q[1], qd[0], qd[1], qdd[0], qdd[1], tau[0], tau[1]
        ));
    }
    let data = dir.join("samples.csv");
    std::fs::write(&data, &csv).unwrap();
    let out = identify_data(&robot_path, &data);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("least squares over 80 samples (160 equations)"),
        "{text}"
    );
    // b1 = mx1 + m1 + m2 = 1.5: the estimate from exact torques is the same number.
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("b1 ") && !l.contains('='))
        .unwrap();
    let fields: Vec<f64> = row
        .split_whitespace()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(
        (fields[0] - 1.5).abs() < 1e-12 && (fields[1] - 1.5).abs() < 1e-8,
        "{row}"
    );
    // A missing column and a bad number are errors naming the file and the place.
    std::fs::write(&data, "q1, q2, qd1, qd2, qdd1, qdd2, tau1\n").unwrap();
    let out = identify_data(&robot_path, &data);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(err.contains("samples.csv:1: no column `tau2`"), "{err}");
    std::fs::write(
        &data,
        "q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n0,0,0,0,0,0,0,0\n0,0,x,0,0,0,0,0\n",
    )
    .unwrap();
    let out = identify_data(&robot_path, &data);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(
        err.contains("samples.csv:3: `x` in column `qd1` is not a finite number"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The planar RR's samples along a smooth trajectory as CSV (with a time column), the torques
/// of `arm` plus a deterministic ripple of amplitude `noise`.
fn planar_csv(arm: &dynsym_core::robot::Robot, count: usize, noise: f64) -> String {
    let rnea = dynsym_core::rnea::Rnea::new(arm, &arm.parameter_values());
    let mut csv = String::from("t, q1, q2, qd1, qd2, qdd1, qdd2, tau1, tau2\n");
    for k in 0..count {
        let t = k as f64 * 0.1;
        let q = [0.8 * (0.7 * t).sin() + 0.3, 1.1 * (1.3 * t).cos()];
        let qd = [0.56 * (0.7 * t).cos(), -1.43 * (1.3 * t).sin()];
        let qdd = [-0.392 * (0.7 * t).sin(), -1.859 * (1.3 * t).cos()];
        let tau = rnea.torques(&q, &qd, &qdd);
        let ripple = |j: f64| noise * (7.3 * t + j).sin() * (3.1 * t * j).cos();
        csv.push_str(&format!(
            "{t}, {}, {}, {}, {}, {}, {}, {}, {}\n",
            q[0],
            q[1],
            qd[0],
            qd[1],
            qdd[0],
            qdd[1],
            tau[0] + ripple(1.0),
            tau[1] + ripple(2.0)
        ));
    }
    csv
}

/// `csv` with the field of `column` (0-based, the time first) on data row `row` (1-based)
/// replaced by `text`.
fn with_field(csv: &str, row: usize, column: usize, text: &str) -> String {
    let mut lines: Vec<String> = csv.lines().map(str::to_owned).collect();
    let mut fields: Vec<&str> = lines[row].split(", ").collect();
    fields[column] = text;
    lines[row] = fields.join(", ");
    lines.join("\n") + "\n"
}

/// Bad samples are errors at their line, naming the column, with exit status 1 and nothing on
/// standard output: torques of 1e300 (which gave `inf` estimates), values of 1e155 (which hung
/// the SVD), a duplicate column, a megabyte field (quoted to 60 characters), and an outlier
/// that ruins the fit (which was reported as a trajectory that does not excite).
#[test]
fn identify_refuses_bad_samples_at_their_line() {
    let dir = scratch("identify-bad");
    let robot_path = robot("planar_rr");
    let arm = dynsym_core::robot::load(std::path::Path::new(&robot_path)).unwrap();
    let good = planar_csv(&arm, 60, 0.0);
    let data = dir.join("samples.csv");
    let long = "7".repeat(1 << 20);
    let cases: [(String, &str); 5] = [
        (
            with_field(&good, 5, 7, "1e300"),
            "samples.csv:6: `tau1` = 1e300 is beyond ±1e12: samples are in SI units",
        ),
        (
            with_field(&good, 9, 4, "1e155"),
            "samples.csv:10: `qd2` = 1e155 is beyond ±1e12",
        ),
        (
            good.replacen("t, q1,", "qdd2, q1,", 1),
            "samples.csv:1: the header names `qdd2` twice, as columns 1 and 7: keep one",
        ),
        (
            with_field(&good, 3, 3, &format!("{long}x")),
            &format!(
                "samples.csv:4: `{}…` in column `qd1` is not a finite number",
                &long[..60]
            ),
        ),
        (
            with_field(&good, 12, 4, "3e8"),
            "samples.csv:13: `qd2` = 3e8 is ",
        ),
    ];
    for (csv, want) in &cases {
        std::fs::write(&data, csv).unwrap();
        let out = identify_data(&robot_path, &data);
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(
            out.stdout.is_empty(),
            "{}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(err.contains(want), "want `{want}` in {err}");
        assert!(err.len() < 1000, "{} bytes of error", err.len());
    }
    let err = {
        std::fs::write(&data, &cases[4].0).unwrap();
        String::from_utf8(identify_data(&robot_path, &data).stderr).unwrap()
    };
    assert!(
        err.contains("an outlier") && !err.contains("do not excite"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The estimates' table: right-aligned columns, each estimate to the digits its standard
/// deviation justifies plus one (the deviation to the same place, two significant digits).
#[test]
fn identify_prints_estimates_to_their_deviations_digits() {
    let dir = scratch("identify-table");
    let robot_path = robot("planar_rr");
    let arm = dynsym_core::robot::load(std::path::Path::new(&robot_path)).unwrap();
    let data = dir.join("samples.csv");
    std::fs::write(&data, planar_csv(&arm, 200, 0.02)).unwrap();
    let out = identify_data(&robot_path, &data);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let table: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.contains("std. deviation"))
        .take(7)
        .collect();
    assert_eq!(table.len(), 7, "{text}");
    let width = table[0].chars().count();
    for row in &table {
        assert_eq!(row.chars().count(), width, "aligned: {text}");
    }
    for row in &table[1..] {
        let f: Vec<&str> = row.split_whitespace().collect();
        let (e, s) = (f[2], f[3]);
        let decimals = |x: &str| x.split('.').nth(1).map_or(0, str::len);
        assert_eq!(decimals(e), decimals(s), "{row}");
        let sd: f64 = s.parse().unwrap();
        assert!(sd > 0.0, "{row}");
        let significant = s.trim_start_matches(['0', '.']).replace('.', "");
        assert_eq!(significant.len(), 2, "two digits of {s}: {row}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--write` onto the `--data` file (by its path, another path, a symlink or a hard link) is
/// refused before any work, naming the samples that would be lost, and the file stays as it
/// was; onto a folder, it says so and what to give instead.
#[test]
fn identify_write_refuses_its_own_data_and_a_folder() {
    let dir = scratch("identify-own");
    let robot_path = robot("planar_rr");
    let arm = dynsym_core::robot::load(std::path::Path::new(&robot_path)).unwrap();
    let data = dir.join("samples.csv");
    let csv = planar_csv(&arm, 40, 0.0);
    std::fs::write(&data, &csv).unwrap();
    std::os::unix::fs::symlink(&data, dir.join("link.csv")).unwrap();
    std::fs::hard_link(&data, dir.join("hard.csv")).unwrap();
    let other = dir.join("sub/../samples.csv");
    std::fs::create_dir(dir.join("sub")).unwrap();
    for target in [
        data.clone(),
        other,
        dir.join("link.csv"),
        dir.join("hard.csv"),
    ] {
        let out = dynsym()
            .args(["identify", &robot_path, "--data"])
            .arg(&data)
            .arg("--write")
            .arg(&target)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(
            err.contains("is the samples file that --data reads")
                && err.contains(&format!("{} bytes", csv.len()))
                && err.contains("would destroy the samples"),
            "{err}"
        );
        assert_eq!(std::fs::read_to_string(&data).unwrap(), csv);
    }
    let out = dynsym()
        .args(["identify", &robot_path, "--data"])
        .arg(&data)
        .arg("--write")
        .arg(dir.join("sub"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("sub is a folder; --write names the YAML file to write, such as")
            && err.contains("identified.yaml"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `dynsym` with `args` (an `eval`) and `--with group`, which must succeed and print the
/// existing keys unchanged, the group's after them; its JSON.
fn eval_with(args: &[&str], group: &str) -> Value {
    let plain = dynsym().args(args).output().unwrap();
    let out = dynsym()
        .args(args)
        .args(["--with", group])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (plain, text) = (
        String::from_utf8(plain.stdout).unwrap(),
        String::from_utf8(out.stdout).unwrap(),
    );
    assert!(
        text.starts_with(plain.trim_end().trim_end_matches('}')),
        "{text}"
    );
    serde_json::from_str(&text).unwrap()
}

#[test]
fn eval_with_regressor_adds_y_parameters_and_base_parameters() {
    let state = [
        "--q",
        "0.1,-0.4,0.7,0.2,-0.3,0.5",
        "--qd",
        "0.9,0.1,-0.6,0.4,0.3,-0.2",
        "--qdd",
        "0.3,-0.2,0.1,0.5,-0.4,0.6",
    ];
    for rnea in [false, true] {
        let mut args = vec!["eval", "../robots/ur5.urdf"];
        args.extend(state);
        if rnea {
            args.push("--rnea");
        }
        let v = eval_with(&args, "regressor");
        assert_eq!(v["base_parameters"], 36);
        let p: Vec<f64> = v["parameters"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(p.len(), 60);
        let tau: Vec<f64> = v["tau"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        for (i, row) in v["Y"].as_array().unwrap().iter().enumerate() {
            let row: Vec<f64> = row
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let y_p: f64 = row.iter().zip(&p).map(|(a, b)| a * b).sum();
            assert!(
                (y_p - tau[i]).abs() <= 1e-9 * (1.0 + tau[i].abs()),
                "row {i}: {y_p} vs {}",
                tau[i]
            );
        }
    }
}

/// `identify --write`: torques of a PUMA 560 whose last link carries a 1 kg payload and whose
/// wrist has more Coulomb friction than the description says; the written description, read
/// back, gives the true torques (its base parameters are the estimates), and the file is
/// refused, with nothing written, where the estimates are not a physical body.
#[test]
fn identify_writes_the_identified_description() {
    use dynsym_core::regressor;
    let dir = scratch("identify-write");
    let nominal_path = robot("puma560_drives");
    let nominal_text = std::fs::read_to_string(&nominal_path).unwrap();
    let truth_text = nominal_text
        .replacen(
            "mass: 0.09\n    com: [0, 0, 0.032]",
            "mass: 1.09\n    com: [0.01, 0, 0.06]",
            1,
        )
        .replacen("coulomb: 0.55444", "coulomb: 0.9", 1);
    assert_ne!(truth_text, nominal_text);
    let truth_path = dir.join("truth.yaml");
    std::fs::write(&truth_path, &truth_text).unwrap();
    let truth = dynsym_core::robot::load(&truth_path).unwrap();
    let rnea = dynsym_core::rnea::Rnea::new(&truth, &truth.parameter_values());
    let mut csv = String::from(
        "q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,qdd1,qdd2,qdd3,qdd4,qdd5,qdd6,tau1,tau2,tau3,tau4,tau5,tau6\n",
    );
    for k in 0..300 {
        let t = k as f64 * 0.05;
        let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
        for i in 0..6 {
            for h in 1..=3 {
                let w = 0.3 * h as f64 + 0.17 * i as f64;
                let a = 0.5 / h as f64;
                let phase = 0.7 * (i * h) as f64;
                q[i] += a * (w * t + phase).sin();
                qd[i] += a * w * (w * t + phase).cos();
                qdd[i] -= a * w * w * (w * t + phase).sin();
            }
        }
        let tau = rnea.torques(&q, &qd, &qdd);
        let row: Vec<String> = q
            .iter()
            .chain(&qd)
            .chain(&qdd)
            .chain(&tau)
            .map(|x| format!("{x:e}"))
            .collect();
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    let data = dir.join("samples.csv");
    std::fs::write(&data, &csv).unwrap();
    let written = dir.join("identified.yaml");
    let out = dynsym()
        .args(["identify", &nominal_path, "--data"])
        .arg(&data)
        .arg("--write")
        .arg(&written)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(!text.contains("wrote"), "{text}");
    let note = String::from_utf8(out.stderr).unwrap();
    assert!(
        note.contains(&format!(
            "wrote the identified description to {}",
            written.display()
        )),
        "{note}"
    );
    let identified = dynsym_core::robot::load(&written).unwrap();
    let header = std::fs::read_to_string(&written).unwrap();
    assert!(
        header.starts_with("# Identified by `dynsym identify --data"),
        "{header}"
    );
    // The identified model's torques are the true ones.
    let model = dynsym_core::rnea::Rnea::new(&identified, &identified.parameter_values());
    let nominal = dynsym_core::robot::load(std::path::Path::new(&nominal_path)).unwrap();
    let nominal = dynsym_core::rnea::Rnea::new(&nominal, &nominal.parameter_values());
    for k in 0..20 {
        let s = k as f64;
        let q: Vec<f64> = (0..6).map(|i| (0.3 * s + i as f64).sin()).collect();
        let qd: Vec<f64> = (0..6).map(|i| (0.7 * s - i as f64).cos()).collect();
        let qdd: Vec<f64> = (0..6).map(|i| (1.1 * s + 2.0 * i as f64).sin()).collect();
        let want = rnea.torques(&q, &qd, &qdd);
        let got = model.torques(&q, &qd, &qdd);
        let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for i in 0..6 {
            assert!(
                (got[i] - want[i]).abs() <= 1e-7 * scale,
                "state {k} joint {i}: {got:?} vs {want:?}"
            );
        }
        // Blind: the description's own torques are off.
        let before = nominal.torques(&q, &qd, &qdd);
        assert!(
            before
                .iter()
                .zip(&want)
                .any(|(a, b)| (a - b).abs() > 1e-3 * scale)
        );
    }
    // Its base parameters are the truth's.
    let base = regressor::base_parameters(&identified, 100);
    let got = base.values(&regressor::standard_numbers(&identified));
    let want = base.values(&regressor::standard_numbers(&truth));
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() <= 1e-7 * w.abs().max(1.0), "{g} vs {w}");
    }
    // Estimates that are not a body: nothing written. With joint 6's torques reversed, its
    // friction (and link 6's inertia about its axis) come out negative.
    let bad = dir.join("bad.yaml");
    let zero_csv: String = csv
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k == 0 {
                l.to_owned()
            } else {
                // The torques of joint 6 reversed: its friction comes out negative.
                let mut f: Vec<String> = l.split(',').map(str::to_owned).collect();
                let last = f.len() - 1;
                let v: f64 = f[last].parse().unwrap();
                f[last] = format!("{:e}", -v);
                f.join(",")
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&data, zero_csv).unwrap();
    let out = dynsym()
        .args(["identify", &nominal_path, "--data"])
        .arg(&data)
        .arg("--write")
        .arg(&bad)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(
            "bad.yaml: not written: no physically consistent body reproduces base parameter b"
        ) && err.contains("; b"),
        "{err}"
    );
    assert!(!bad.exists());
}

/// `dynsym eval` of a description with joint friction: a `friction` key (`Fv qd + Fc sgn(qd)`,
/// 0 for a joint at rest), part of `tau`, the same from the generated code and `--rnea`; the
/// regressor's columns include the joint terms. A rigid-body description has no such key.
#[test]
fn eval_prints_the_friction_of_a_description_with_joint_terms() {
    let state = [
        "--q",
        "0.1,-0.4,0.7,0.2,-0.3,0.5",
        "--qd",
        "0.9,0,-0.6,0.4,0.3,-0.2",
        "--qdd",
        "0.3,-0.2,0.1,0.5,-0.4,0.6",
    ];
    let nums = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let mut seen = Vec::new();
    for rnea in [false, true] {
        let mut args = vec![
            "eval",
            "../robots/puma560_drives.yaml",
            "--with",
            "regressor",
        ];
        args.extend(state);
        if rnea {
            args.push("--rnea");
        }
        let out = dynsym().args(&args).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let f = nums(&v["friction"]);
        // Joint 1: Fv = 5.80182, Fc = 25.9836 at qd = 0.9; joint 2 at rest.
        assert!((f[0] - (5.80182 * 0.9 + 25.9836)).abs() < 1e-9, "{f:?}");
        assert_eq!(f[1], 0.0);
        let p = nums(&v["parameters"]);
        assert_eq!(p.len(), 78);
        let tau = nums(&v["tau"]);
        for (i, row) in v["Y"].as_array().unwrap().iter().enumerate() {
            let y_pi: f64 = nums(row).iter().zip(&p).map(|(a, b)| a * b).sum();
            assert!(
                (y_pi - tau[i]).abs() <= 1e-9 * (1.0 + tau[i].abs()),
                "row {i}"
            );
        }
        assert_eq!(v["base_parameters"], 52);
        seen.push(f);
    }
    assert!(
        seen[0]
            .iter()
            .zip(&seen[1])
            .all(|(a, b)| (a - b).abs() < 1e-12)
    );
    let mut args = vec!["eval", "../robots/puma560.yaml"];
    args.extend(state);
    let out = dynsym().args(&args).output().unwrap();
    assert!(!String::from_utf8_lossy(&out.stdout).contains("friction"));
}

/// `eval --with derivatives` of the UR5 at one of Pinocchio's recorded states: the existing
/// keys unchanged, then the five matrices, each within 1e-9 of Pinocchio's.
#[test]
fn eval_with_derivatives_adds_pinocchios_five_matrices() {
    let data: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../tests/data/reference/ur5_pinocchio_ext.json"
        ))
        .unwrap(),
    )
    .unwrap();
    let s = &data["states"][3];
    let list = |v: &serde_json::Value| -> String {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| format!("{:e}", x.as_f64().unwrap()))
            .collect::<Vec<_>>()
            .join(",")
    };
    let (q, qd, qdd) = (list(&s["q"]), list(&s["qd"]), list(&s["qdd"]));
    let args = [
        "eval",
        "../robots/ur5.urdf",
        "--q",
        &q,
        "--qd",
        &qd,
        "--qdd",
        &qdd,
    ];
    let v = eval_with(&args, "derivatives");
    for key in ["dtau_dq", "dtau_dqd", "dqdd_dq", "dqdd_dqd", "Minv"] {
        let flat = |m: &serde_json::Value| -> Vec<f64> {
            m.as_array()
                .unwrap()
                .iter()
                .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
                .collect()
        };
        let (got, want) = (flat(&v[key]), flat(&s[key]));
        assert_eq!(got.len(), 36, "{key}");
        let top = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let e = got
            .iter()
            .zip(&want)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / top;
        assert!(e <= 1e-9, "{key} off Pinocchio's by {e:e}");
    }
}

#[test]
fn crate_force_refuses_to_delete_what_a_user_added_to_a_generated_crate() {
    let dir = scratch("force-added");
    let rr = robot("planar_rr");
    let krate = dir.join("krate");
    write_crate("planar_rr", &krate);
    let lib = std::fs::read_to_string(krate.join("src/lib.rs")).unwrap();
    std::fs::create_dir_all(krate.join("examples")).unwrap();
    std::fs::write(krate.join("examples/run.rs"), "fn main() {}").unwrap();
    std::fs::create_dir_all(krate.join(".git/objects")).unwrap();
    std::fs::write(krate.join("src/extra.rs"), "// mine").unwrap();
    for k in 0..10 {
        std::fs::write(krate.join(format!("note{k:02}.txt")), "mine").unwrap();
    }
    let force = || {
        dynsym()
            .args(["crate", &rr, "-o", krate.to_str().unwrap(), "--force"])
            .output()
            .unwrap()
    };
    let out = force();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("holds entries that `dynsym crate` did not write, which --force would delete: .git/, examples/, note00.txt,"),
        "{err}"
    );
    // Thirteen entries, ten listed; `src/extra.rs` is the last, left off.
    assert!(err.contains("note07.txt and 3 more\n"), "{err}");
    assert!(err.contains("help: move them out of the folder"), "{err}");
    // Nothing changed, nothing beside it.
    assert_eq!(
        std::fs::read_to_string(krate.join("src/lib.rs")).unwrap(),
        lib
    );
    assert!(krate.join("examples/run.rs").is_file() && krate.join(".git/objects").is_dir());
    assert_eq!(entries(&dir), ["krate"]);
    // What building the crate adds (Cargo.lock, Cargo's target/) may go.
    for extra in ["examples", ".git"] {
        std::fs::remove_dir_all(krate.join(extra)).unwrap();
    }
    std::fs::remove_file(krate.join("src/extra.rs")).unwrap();
    for k in 0..10 {
        std::fs::remove_file(krate.join(format!("note{k:02}.txt"))).unwrap();
    }
    std::fs::create_dir_all(krate.join("target/debug")).unwrap();
    std::fs::write(
        krate.join("target/CACHEDIR.TAG"),
        "Signature: 8a477f597d28d172789f06886806bc55",
    )
    .unwrap();
    std::fs::write(krate.join("Cargo.lock"), "# built").unwrap();
    let out = force();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(entries(&krate), ["Cargo.toml", "README.md", "src", "tests"]);
    // A `target` without Cargo's tag is the user's.
    std::fs::create_dir_all(krate.join("target")).unwrap();
    let out = force();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("holds an entry that `dynsym crate` did not write, which --force would delete: target/\n"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn concurrent_crate_force_onto_one_folder_leaves_one_complete_crate_and_nothing_else() {
    // Each run's two renames interleaved with another's: `.krate.old-PID` folders were left.
    let dir = scratch("force-race");
    let rr = robot("planar_rr");
    let krate = dir.join("krate");
    write_crate("planar_rr", &krate);
    for round in 0..3 {
        let children: Vec<std::process::Child> = (0..4)
            .map(|_| {
                raw()
                    .args(["crate", &rr, "-o", krate.to_str().unwrap(), "--force"])
                    .stdout(std::process::Stdio::null())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for child in children {
            let out = child.wait_with_output().unwrap();
            assert!(
                out.status.success(),
                "round {round}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        assert_eq!(entries(&dir), ["krate"], "round {round}: no strays");
        assert_eq!(entries(&krate), ["Cargo.toml", "README.md", "src", "tests"]);
        assert_eq!(entries(&krate.join("src")), ["lib.rs"]);
        assert_eq!(entries(&krate.join("tests")), ["reference.rs"]);
        let lib = std::fs::read_to_string(krate.join("src/lib.rs")).unwrap();
        assert!(lib.contains("pub fn forward_dynamics("), "round {round}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn o_takes_any_name_of_up_to_255_bytes_and_says_the_limit_past_it() {
    // A 250-byte name failed: the temporary sibling `.NAME.tmp-PID` was past 255 bytes.
    let dir = scratch("long-name");
    let rr = robot("planar_rr");
    let long = "a".repeat(250);
    let file = dir.join(format!("{long}.rs"));
    let out = dynsym()
        .args(["rust", &rr, "-o", file.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        std::fs::read_to_string(&file)
            .unwrap()
            .contains("pub fn gravity(")
    );
    let folder = dir.join(&long);
    for force in [false, true] {
        let mut cmd = dynsym();
        cmd.args(["crate", &rr, "-o", folder.to_str().unwrap()]);
        if force {
            cmd.arg("--force");
        }
        let out = cmd.output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert!(folder.join("src/lib.rs").is_file());
    assert_eq!(entries(&dir), [long.clone(), format!("{long}.rs")]);
    // Past 255 bytes: said before anything is written.
    let too_long = "b".repeat(256);
    for args in [
        vec!["rust", rr.as_str(), "-o"],
        vec!["crate", rr.as_str(), "-o"],
        vec!["derive", rr.as_str(), "-o"],
    ] {
        let target = dir.join(&too_long);
        let out = dynsym().args(&args).arg(&target).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(
            err.contains("is 256 bytes long, and a file or folder name may have at most 255 bytes (NAME_MAX on Linux)"),
            "{args:?}: {err}"
        );
        assert!(err.contains("help: choose a shorter name for -o"), "{err}");
    }
    assert_eq!(entries(&dir), [long.clone(), format!("{long}.rs")]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_field_whose_powers_overflow_an_exponent_is_refused_at_its_place() {
    // (((m1^16)^16)…)^16, eight levels: m1^(2^32), |value| 1.54. Exponents were i32 and wrapped
    // to 0, so `derive`, `rust` and the derive dropped m1 from d11; seven levels ran `rust` for
    // minutes and gigabytes, multiplying the power out one factor at a time.
    let dir = common::scratch("cli-degree");
    let planar = std::fs::read_to_string(robot("planar_rr")).unwrap();
    let with_mass = |mass: &str| {
        planar
            .replacen("  m1: 1.0\n", "  m1: 1.0000000001\n", 1)
            .replacen("    mass: m1\n", &format!("    mass: \"{mass}\"\n"), 1)
    };
    let line = with_mass("X")
        .lines()
        .position(|l| l.contains("mass: \"X\""))
        .unwrap()
        + 1;
    for (levels, degree) in [(8, "4294967296"), (7, "268435456")] {
        let mass = format!("{}m1{}", "(".repeat(levels), ")^16".repeat(levels));
        let file = dir.join(format!("overflow{levels}.yaml"));
        std::fs::write(&file, with_mass(&mass)).unwrap();
        let path = file.to_str().unwrap();
        for args in [
            vec!["derive", path],
            vec!["rust", path],
            vec!["rust", "--functions", "gravity", path],
            vec!["eval", path, "--q", "0.3,0.4"],
            vec!["eval", "--rnea", path, "--q", "0.3,0.4"],
        ] {
            let out = dynsym().args(&args).output().unwrap();
            assert!(!out.status.success(), "{args:?}");
            assert!(out.stdout.is_empty(), "{args:?}: no partial output");
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(
                err.contains(&format!(
                    "overflow{levels}.yaml:{line}:11: link `link1` mass has monomials of degree {degree} in its parameters"
                )) && err.contains("the most a field may have is 64")
                    && err.contains("as a parameter of its own"),
                "{args:?}: {err}"
            );
        }
    }
    // At the bound, every path agrees with the numeric Newton–Euler.
    let file = dir.join("degree64.yaml");
    std::fs::write(&file, with_mass("(m1^16)^4")).unwrap();
    let path = file.to_str().unwrap();
    let closed = json(&["eval", path, "--q", "0.3,0.4"]);
    let rnea = json(&["eval", "--rnea", path, "--q", "0.3,0.4"]);
    let generated = json(&["eval", path, "--q", "0.3,0.4", "--functions", "mass_matrix"]);
    let reference = numbers(&rnea["D"]);
    assert_eq!(reference.len(), 4);
    for d in [numbers(&closed["D"]), numbers(&generated["mass_matrix"])] {
        assert_eq!(d.len(), 4);
        for (x, y) in d.iter().zip(&reference) {
            assert!((x - y).abs() <= 1e-9 * y.abs(), "{x} vs {y}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_description_is_read_from_a_regular_file_of_bounded_size() {
    // `eval /dev/zero` read until memory ran out; a pipe without a writer waited forever.
    let dir = common::scratch("cli-read");
    let fifo = dir.join("pipe.urdf");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    // 1 byte past the limit, sparse: no disk space used.
    let big = dir.join("big.urdf");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(dynsym_core::robot::MAX_FILE_BYTES + 1)
        .unwrap();
    let cases = [
        ("/dev/zero".to_owned(), "the path is not a regular file"),
        (fifo.display().to_string(), "the path is not a regular file"),
        (dir.display().to_string(), "the path is a directory"),
        (
            big.display().to_string(),
            "the file is 268435457 bytes long: a description may have at most 256 MiB (268435456 bytes)",
        ),
    ];
    let converted = dir.join("out.yaml");
    let converted = converted.to_str().unwrap();
    for (path, message) in &cases {
        for command in ["eval", "derive", "convert"] {
            let mut args = vec![command, path.as_str()];
            match command {
                "eval" => args.extend(["--q", "0"]),
                "convert" => args.extend(["-o", converted]),
                _ => {}
            }
            let out = dynsym().args(&args).output().unwrap();
            assert!(!out.status.success(), "{args:?}");
            assert!(out.stdout.is_empty(), "{args:?}");
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(
                err.starts_with(&format!("error: {path}: {message}")) && err.contains("help: "),
                "{args:?}: {err}"
            );
        }
    }
    assert!(!Path::new(converted).exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
