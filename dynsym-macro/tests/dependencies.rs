//! What the derive costs every crate that uses it to build: its proc macro, the core and their
//! dependencies, compiled unoptimised in the user's build (no profile setting of this workspace
//! reaches it). The command's and the tests' dependencies, the core's optional parts and a
//! second syn must stay off that path; `cargo tree` (offline, from the lock file) resolves the
//! features as `cargo build -p` would.

use std::process::Command;

/// `(name, version, features)` of every package that `cargo build -p package` builds as a
/// normal dependency (proc macros included, build scripts' dependencies not).
fn tree(package: &str, features: &[&str]) -> Vec<(String, String, String)> {
    let out = Command::new(env!("CARGO"))
        .args([
            "tree",
            "--offline",
            "--locked",
            "-p",
            package,
            "-e",
            "normal",
        ])
        .args(features.iter().flat_map(|f| ["--features", f]))
        .args(["--prefix", "none", "--format", "{p} [{f}]"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "cargo tree: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut packages: Vec<(String, String, String)> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut words = l.split_whitespace();
            let name = words.next().unwrap().to_owned();
            let version = words.next().unwrap().to_owned();
            let features = l[l.rfind('[').unwrap() + 1..l.rfind(']').unwrap()].to_owned();
            (name, version, features)
        })
        .collect();
    packages.sort();
    packages.dedup();
    packages
}

/// Packages the derive's path must not hold: the command's (`clap`, `serde_json`, …), the
/// formatting of generated source (`prettyplease`), and what nalgebra's `std` and `macros`
/// features bring (SIMD types through `wide`, `matrixmultiply`, `nalgebra-macros` with a
/// second syn). Without the `base-parameters` feature, nalgebra itself ([`WITH_BASE_PARAMETERS`]).
const OFF_THE_PATH: [&str; 13] = [
    "prettyplease",
    "clap",
    "clap_builder",
    "anyhow",
    "serde_json",
    "csv",
    "indicatif",
    "criterion",
    "wide",
    "matrixmultiply",
    "nalgebra-macros",
    "trybuild",
    "insta",
];

/// What the `base-parameters` feature adds: nalgebra (and simba under it), without `std`.
const WITH_BASE_PARAMETERS: [&str; 2] = ["nalgebra", "simba"];

fn check(package: &str, features: &[&str]) {
    let packages = tree(package, features);
    let base_parameters = !features.is_empty();
    assert!(
        packages.iter().any(|(n, ..)| n == "dynsym-core"),
        "{package}: no dynsym-core in {packages:?}"
    );
    for (name, version, _) in &packages {
        assert!(
            !OFF_THE_PATH.contains(&name.as_str())
                && (base_parameters || !WITH_BASE_PARAMETERS.contains(&name.as_str())),
            "{package} {features:?} builds {name} {version}"
        );
    }
    for name in WITH_BASE_PARAMETERS {
        assert_eq!(
            packages.iter().any(|(n, ..)| n == name),
            base_parameters,
            "{package} {features:?} and {name}"
        );
    }
    let syns: Vec<&String> = packages
        .iter()
        .filter(|(n, ..)| n == "syn")
        .map(|(_, v, _)| v)
        .collect();
    assert_eq!(syns.len(), 1, "{package} builds syn {syns:?}");
    // syn's `full` (items, statements, expressions) is what prettyplease needs; the derive
    // parses its input and attribute, and lexes the trigonometry kernel.
    for (n, _, f) in &packages {
        if n == "syn" {
            assert!(
                !f.split(',').any(|f| f == "full"),
                "{package} builds syn with [{f}]"
            );
        }
    }
    let core = if base_parameters {
        "base-parameters"
    } else {
        ""
    };
    for (name, want) in [("dynsym-core", core), ("nalgebra", "alloc,libm")] {
        for (n, _, f) in &packages {
            if n == name {
                assert_eq!(f, want, "{package} builds {name} with features [{f}]");
            }
        }
    }
}

#[test]
fn the_proc_macro_builds_only_what_the_derive_needs() {
    check("dynsym-macro", &[]);
}

#[test]
fn the_user_facing_crate_adds_nothing_to_it() {
    check("dynsym", &[]);
}

#[test]
fn the_base_parameters_add_nalgebra_without_std() {
    check("dynsym-macro", &["base-parameters"]);
    check("dynsym", &["base-parameters"]);
}
