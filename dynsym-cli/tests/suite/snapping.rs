//! Angles snapped to multiples of π/2 are reported: `derive` lists them as notes on standard
//! error, `convert` as comments in the YAML it writes; `--exact-angles` keeps the file's values.
#![allow(clippy::approx_constant)] // published approximations of π/2 and π are the point

use assert_cmd::Command;

fn dynsym() -> Command {
    Command::cargo_bin("dynsym").expect("the dynsym binary is built")
}

fn gen3() -> String {
    format!("{}/../robots/gen3.urdf", env!("CARGO_MANIFEST_DIR"))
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

#[test]
fn derive_notes_every_snap_and_exact_angles_keeps_the_values() {
    let file = gen3();
    let (out, err) = run(&["derive", &file, "--numeric", "--counts"]);
    let notes: Vec<&str> = err.lines().filter(|l| l.contains("taken as")).collect();
    assert_eq!(notes.len(), 7, "{err}");
    assert!(
        err.contains("note: link `Shoulder_Link` rpy[0] = 3.1416 taken as π (7.3e-6 rad off); --exact-angles keeps the file's values"),
        "{err}"
    );
    assert!(
        err.contains("note: link `HalfArm1_Link` rpy[0] = 1.5708 taken as π/2 (3.7e-6 rad off)"),
        "{err}"
    );
    assert!(out.contains("nodes: D 2459,"), "{out}");
    // The iiwa's `1.57079632679` (4.9e-12 off): the same, and quicker to derive unsnapped.
    let iiwa = format!("{}/../robots/iiwa14.urdf", env!("CARGO_MANIFEST_DIR"));
    let (out, err) = run(&["derive", &iiwa, "--numeric", "--counts"]);
    assert_eq!(
        err.matches("taken as π/2 (4.9e-12 rad off)").count(),
        4,
        "{err}"
    );
    assert_eq!(
        err.matches("taken as -π/2 (4.9e-12 rad off)").count(),
        2,
        "{err}"
    );
    let (exact, err) = run(&["derive", &iiwa, "--numeric", "--counts", "--exact-angles"]);
    assert!(!err.contains("taken as"), "{err}");
    assert!(out.contains("nodes: D 511,"), "{out}");
    assert!(
        exact.contains("nodes: D 2823,"),
        "the file's values: {exact}"
    );
}

#[test]
fn convert_comments_every_snap_and_writes_exact_angles() {
    let dir = crate::common::scratch("cli-snap");
    let snapped = dir.join("snapped.yaml");
    let kept = dir.join("kept.yaml");
    run(&["convert", &gen3(), "-o", snapped.to_str().unwrap()]);
    run(&[
        "convert",
        &gen3(),
        "-o",
        kept.to_str().unwrap(),
        "--exact-angles",
    ]);
    let snapped = std::fs::read_to_string(&snapped).unwrap();
    let kept = std::fs::read_to_string(&kept).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    // Comments may wrap; join the lines of the header.
    let header: String = snapped
        .lines()
        .take_while(|l| l.starts_with('#'))
        .map(|l| l.trim_start_matches('#').trim())
        .collect::<Vec<_>>()
        .join(" ");
    assert_eq!(header.matches("Snapped: link `").count(), 7, "{header}");
    assert!(
        header.contains(
            "Snapped: link `HalfArm2_Link` rpy[0] = -1.5708 taken as -π/2 (3.7e-6 rad off)"
        ),
        "{header}"
    );
    assert!(snapped.contains("rpy: [\"pi\", 0, 0]"), "{snapped}");
    assert!(snapped.contains("rpy: [\"pi/2\", 0, 0]"), "{snapped}");
    let body: Vec<&str> = snapped
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .collect();
    assert!(
        !body
            .iter()
            .any(|l| l.contains("1.5708") || l.contains("3.1416")),
        "every 1.5708 written as pi/2, every 3.1416 as pi"
    );
    assert!(!kept.contains("Snapped"), "{kept}");
    assert!(kept.contains("rpy: [1.5708, "), "{kept}");
    assert!(kept.contains("rpy: [3.1416, "), "{kept}");
}

#[test]
fn derive_notes_fallbacks_from_exact_rationals() {
    // The Panda's numbers overflow i128 in a few products.
    let panda = format!("{}/../robots/panda.urdf", env!("CARGO_MANIFEST_DIR"));
    let (_, err) = run(&["derive", &panda, "--numeric", "--counts"]);
    assert!(
        err.contains("operations on exact rationals overflowed i128 and fell back to f64"),
        "{err}"
    );
    let iiwa = format!("{}/../robots/iiwa14.urdf", env!("CARGO_MANIFEST_DIR"));
    let (_, err) = run(&["derive", &iiwa, "--numeric", "--counts"]);
    assert!(!err.contains("fell back"), "{err}");
}
