//! Angles near multiples of π/2: the file's values are the model by default, and the commands
//! say once per robot, on standard error, which angles `--snap-angles` would take as exact and
//! what that would save; `--snap-angles[=TOL]` snaps them (a note), `--exact-angles` keeps even
//! the decimals of π/2; `--quiet` and `--verbose`; no note on a command that fails.
#![allow(clippy::approx_constant)] // published approximations of π/2 and π are the point

use crate::common::dynsym;

fn robot(name: &str) -> String {
    format!("{}/../robots/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn run(args: &[&str]) -> (String, String) {
    let out = dynsym().args(args).output().expect("dynsym runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// The mass matrix's multiplications in `program`'s output.
fn mass_matrix_muls(program: &str) -> usize {
    let line = program
        .lines()
        .find(|l| l.starts_with("fn mass_matrix ("))
        .unwrap_or_else(|| panic!("{program}"));
    line["fn mass_matrix (".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn the_file_values_by_default_with_one_note_saying_what_snapping_would_save() {
    let gen3 = robot("gen3.urdf");
    let program = |extra: &[&str]| {
        let mut args = vec!["program", gen3.as_str(), "--functions", "mass_matrix"];
        args.extend_from_slice(extra);
        run(&args)
    };
    let (written, err) = program(&[]);
    let (snapped, snap_err) = program(&["--snap-angles"]);
    let (exact, _) = program(&["--exact-angles"]);
    let (muls, snapped_muls) = (mass_matrix_muls(&written), mass_matrix_muls(&snapped));
    assert!(snapped_muls < muls, "{snapped_muls} < {muls}");
    assert_eq!(
        mass_matrix_muls(&exact),
        muls,
        "--exact-angles keeps them too"
    );
    assert_eq!(err.lines().count(), 1, "one line per robot: {err}");
    assert_eq!(
        err.trim_end(),
        format!(
            "note: {gen3}: 7 angles within 1e-5 rad of a multiple of π/2 kept as written (the farthest: link `Shoulder_Link` rpy[0] = 3.1416 (7.3e-6 rad from π)); --snap-angles takes them as exact, a model that differs from the file (mass_matrix: {muls} mul as written, {snapped_muls} snapped)"
        )
    );
    assert_eq!(snap_err.lines().count(), 1, "{snap_err}");
    assert!(
        snap_err.contains("7 angles taken as exact multiples of π/2 (--snap-angles; the farthest: link `Shoulder_Link` rpy[0] = 3.1416 taken as π (7.3e-6 rad off))"),
        "{snap_err}"
    );
    // A tolerance below Kinova's 3.7e-6 snaps the π (7.3e-6 off)? No: neither.
    let (tight, tight_err) = program(&["--snap-angles=1e-6"]);
    assert_eq!(mass_matrix_muls(&tight), muls, "{tight_err}");
    // --quiet: nothing; --verbose: each angle on a line of its own, then the note.
    let (_, quiet) = program(&["--quiet"]);
    assert_eq!(quiet, "");
    let (_, verbose) = program(&["--verbose"]);
    assert_eq!(
        verbose
            .matches("kept as written (--snap-angles would take it as")
            .count(),
        7,
        "{verbose}"
    );
    assert!(
        verbose
            .contains("link `HalfArm1_Link` rpy[0] = 1.5708 (3.7e-6 rad from π/2) kept as written"),
        "{verbose}"
    );
    assert!(
        verbose.ends_with(&format!("{snapped_muls} snapped)\n")),
        "{verbose}"
    );
}

#[test]
fn decimals_of_right_angles_are_exact_silently_and_listed_with_verbose() {
    let iiwa = robot("iiwa14.urdf");
    let (out, err) = run(&["derive", &iiwa, "--numeric", "--counts"]);
    assert_eq!(err, "", "rounding goes unsaid");
    assert!(out.contains("nodes: D 511,"), "{out}");
    let (_, verbose) = run(&["derive", &iiwa, "--numeric", "--counts", "-v"]);
    assert_eq!(
        verbose
            .matches("taken as π/2 (4.9e-12 rad off): decimal rounding (within 1e-9 rad), exact")
            .count(),
        4,
        "{verbose}"
    );
    assert_eq!(
        verbose.matches("taken as -π/2 (4.9e-12 rad off)").count(),
        2,
        "{verbose}"
    );
    // --exact-angles: bit for bit, so the 1.57079632679 are kept, and said to be.
    let (exact, err) = run(&["derive", &iiwa, "--numeric", "--counts", "--exact-angles"]);
    assert!(
        exact.contains("nodes: D 2823,"),
        "the file's values: {exact}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("10 angles within 1e-5 rad of a multiple of π/2 kept as written"),
        "{err}"
    );
}

#[test]
fn a_command_that_fails_prints_its_error_alone() {
    let gen3 = robot("gen3.urdf");
    let out = dynsym()
        .args(["eval", &gen3, "--q", "1,2"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: --q has 2 values"), "{err}");
    // Contradicting options and bad tolerances are refused.
    for args in [
        vec![
            "eval",
            gen3.as_str(),
            "--q",
            "0,0,0,0,0,0,0",
            "--snap-angles",
            "--exact-angles",
        ],
        vec![
            "eval",
            gen3.as_str(),
            "--q",
            "0,0,0,0,0,0,0",
            "--snap-angles=0.5",
        ],
        vec![
            "eval",
            gen3.as_str(),
            "--q",
            "0,0,0,0,0,0,0",
            "--snap-angles=nan",
        ],
        vec![
            "eval",
            gen3.as_str(),
            "--q",
            "0,0,0,0,0,0,0",
            "--quiet",
            "--verbose",
        ],
    ] {
        let out = dynsym().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty());
    }
    let out = dynsym()
        .args(["eval", &gen3, "--q", "0,0,0,0,0,0,0", "--snap-angles=0.5"])
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("`0.5` is not a tolerance in rad between 0 and 0.01"),
        "{err}"
    );
}

#[test]
fn convert_writes_the_file_values_with_comments_or_snaps_with_snap_angles() {
    let dir = crate::common::scratch("cli-snap");
    let snapped = dir.join("snapped.yaml");
    let kept = dir.join("kept.yaml");
    let gen3 = robot("gen3.urdf");
    run(&[
        "convert",
        &gen3,
        "-o",
        snapped.to_str().unwrap(),
        "--snap-angles",
    ]);
    let (_, note) = run(&["convert", &gen3, "-o", kept.to_str().unwrap()]);
    assert_eq!(note.lines().count(), 1, "{note}");
    assert!(
        note.contains("7 angles within 1e-5 rad of a multiple of π/2 kept as written"),
        "{note}"
    );
    let snapped = std::fs::read_to_string(&snapped).unwrap();
    let kept = std::fs::read_to_string(&kept).unwrap();
    // Comments may wrap; join the lines of the header.
    let header = |text: &str| -> String {
        text.lines()
            .take_while(|l| l.starts_with('#'))
            .map(|l| l.trim_start_matches('#').trim())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let (snapped_header, kept_header) = (header(&snapped), header(&kept));
    assert_eq!(
        snapped_header.matches("Snapped: link `").count(),
        7,
        "{snapped_header}"
    );
    assert!(
        snapped_header.contains(
            "Snapped: link `HalfArm2_Link` rpy[0] = -1.5708 taken as -π/2 (3.7e-6 rad off) by --snap-angles"
        ),
        "{snapped_header}"
    );
    assert!(snapped.contains("rpy: [\"pi\", 0, 0]"), "{snapped}");
    assert!(snapped.contains("rpy: [\"pi/2\", 0, 0]"), "{snapped}");
    let body = |text: &str| -> String {
        text.lines()
            .filter(|l| !l.trim_start().starts_with('#'))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert!(
        !body(&snapped).contains("1.5708") && !body(&snapped).contains("3.1416"),
        "every 1.5708 written as pi/2, every 3.1416 as pi"
    );
    assert!(!kept.contains("Snapped"), "{kept}");
    assert_eq!(
        kept_header.matches("Kept as written: link `").count(),
        7,
        "{kept_header}"
    );
    assert!(kept.contains("rpy: [1.5708, "), "{kept}");
    assert!(kept.contains("rpy: [3.1416, "), "{kept}");
    // The bundled conversion is today's default conversion of the bundled URDF.
    let bundled = std::fs::read_to_string(robot("gen3.yaml")).unwrap();
    assert_eq!(body(&bundled), body(&kept));
}

#[test]
fn derive_notes_fallbacks_from_exact_rationals() {
    // The Panda's numbers overflow i128 in a few products.
    let panda = robot("panda.urdf");
    let (_, err) = run(&["derive", &panda, "--numeric", "--counts"]);
    assert!(
        err.contains("operations on exact rationals overflowed i128 and fell back to f64"),
        "{err}"
    );
    let (_, quiet) = run(&["derive", &panda, "--numeric", "--counts", "-q"]);
    assert_eq!(quiet, "");
    let iiwa = robot("iiwa14.urdf");
    let (_, err) = run(&["derive", &iiwa, "--numeric", "--counts"]);
    assert!(!err.contains("fell back"), "{err}");
}

#[test]
fn quiet_silences_every_note_and_the_default_prints_one_line() {
    let dir = crate::common::scratch("cli-quiet");
    let out = dir.join("rr");
    let rr = robot("planar_rr.yaml");
    let (_, err) = run(&[
        "crate",
        &rr,
        "-o",
        out.to_str().unwrap(),
        "--functions",
        "gravity",
    ]);
    let (_, quiet) = run(&[
        "crate",
        &rr,
        "-o",
        out.to_str().unwrap(),
        "--force",
        "--functions",
        "gravity",
        "-q",
    ]);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("wrote crate `"), "{err}");
    assert_eq!(quiet, "");
}
