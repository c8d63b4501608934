//! The derive in a `#![no_std]` library crate, with `dynsym`'s `libm` feature and without std:
//! the crate is written to a temporary folder and built with `cargo build --offline`. (The
//! toolchain here has no target without std, so the crate is built for the host; `#![no_std]`
//! still refuses the std-only `f64::sin_cos` that the derive used to call.) The same builds check
//! that the base functions without the `base-parameters` feature are a clear compile error.

use std::path::{Path, PathBuf};
use std::process::Command;

fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Writes a crate using the derive on `robot` (`attr` after its path) with `dynsym`'s `features`
/// and default features off, and builds it; returns whether it built and the compiler's output.
fn build(dir: &Path, robot: &str, attr: &str, features: &[&str]) -> (bool, String) {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir.join("src")).unwrap();
    let dynsym = manifest_dir();
    let robot = manifest_dir().join("..").join("robots").join(robot);
    let features: Vec<String> = features.iter().map(|f| format!("{f:?}")).collect();
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"nostd-arm\"\nversion = \"0.1.0\"\nedition = \"2024\"\npublish = false\n\n[dependencies]\ndynsym = {{ path = {:?}, default-features = false, features = [{}] }}\n\n[workspace]\n",
            dynsym.display().to_string(),
            features.join(", ")
        ),
    )
    .unwrap();
    std::fs::write(
        dir.join("src/lib.rs"),
        format!(
            r#"#![no_std]
#![deny(warnings)]
//! An arm in a crate without std.

use dynsym::{{Dynamics, Gravity}};

/// The arm.
#[derive(Dynamics)]
#[dynsym(path = {:?}{attr})]
pub struct Arm;

const N: usize = Arm::DOF;

/// Gravity compensation, generic over robots.
pub fn hold<R: Gravity<N>>(q: &[f64; N], p: &R::Params) -> [f64; N] {{
    R::gravity(q, p)
}}

/// Every function, once.
pub fn all(q: &[f64; N]) -> f64 {{
    let p = ArmParams::default();
    let z = [0.0; N];
    let d = Arm::mass_matrix(q, &p);
    let c = Arm::coriolis_matrix(q, &z, &p);
    let t = Arm::forward_dynamics(q, &z, &hold::<Arm>(q, &p), &p);
    d[0][0] + c[1][0] + t[0] + Arm::inverse_dynamics(q, &z, &z, &p)[1]
        + Arm::nonlinear_effects(q, &z, &p)[0] + Arm::coriolis_torque(q, &z, &p)[0]
        + Arm::kinetic_energy(q, &z, &p) + Arm::potential_energy(q, &p)
}}
"#,
            robot.display().to_string()
        ),
    )
    .unwrap();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["build", "--offline", "--quiet"])
        .current_dir(dir)
        // Shared by the builds of this test and kept between runs, so that dynsym's
        // dependencies are built once.
        .env(
            "CARGO_TARGET_DIR",
            Path::new(env!("CARGO_TARGET_TMPDIR")).join("no_std-target"),
        )
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn derive_builds_in_a_no_std_crate_with_libm() {
    let tmp = tempfile::Builder::new()
        .prefix("dynsym-nostd-")
        .tempdir()
        .unwrap();
    let root = tmp.path();
    // Symbolic and numeric, each with every function.
    let (ok, log) = build(&root.join("symbolic"), "planar_rr.yaml", "", &["libm"]);
    assert!(ok, "the no_std crate did not build:\n{log}");
    let (ok, log) = build(
        &root.join("numeric"),
        "puma560.yaml",
        ", numeric",
        &["libm"],
    );
    assert!(
        ok,
        "the no_std crate (numeric PUMA 560) did not build:\n{log}"
    );
    // Without `libm` or `std`, dynsym itself says what is missing.
    let (ok, log) = build(&root.join("none"), "planar_rr.yaml", "", &[]);
    assert!(!ok, "built without a source of sin and cos");
    assert!(
        log.contains("dynsym needs the feature `std` (default) or `libm`"),
        "{log}"
    );
    // Without dynsym's `base-parameters` feature (the default), the derive's build holds no
    // nalgebra, and asking for a `base_*` function is a compile error that names the feature.
    // (In this test, not one of its own: the builds share a target folder and a package name.)
    let (ok, log) = build(
        &root.join("base"),
        "planar_rr.yaml",
        r#", functions = "gravity, base_regressor""#,
        &["libm"],
    );
    assert!(!ok, "built a base regressor without the feature");
    assert!(
        log.contains("`base_regressor` needs the robot's base parameters")
            && log.contains(r#"features = ["base-parameters"]"#),
        "{log}"
    );
    drop(tmp);
}
