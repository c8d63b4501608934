//! Shared by the modules of the CLI's tests.

use assert_cmd::Command;
use serde_json::Value;
use std::path::Path;

/// The `dynsym` binary of this build.
pub(crate) fn dynsym() -> Command {
    Command::cargo_bin("dynsym").expect("the dynsym binary is built")
}

/// The JSON object a successful run prints (its standard error in the failure message).
pub(crate) fn json(args: &[&str]) -> Value {
    let out = dynsym().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// Every number of a JSON value, arrays flattened in order.
pub(crate) fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        _ => panic!("not numeric: {v}"),
    }
}

/// Runs `cargo test --offline` in a generated crate (build files under `target`) and asserts
/// that its one recorded-values test passed.
pub(crate) fn assert_crate_tests_pass(krate: &Path, target: &Path) {
    assert_crate_tests_pass_with(krate, target, &[]);
}

/// [`assert_crate_tests_pass`] with these environment variables set for Cargo.
pub(crate) fn assert_crate_tests_pass_with(krate: &Path, target: &Path, env: &[(&str, &str)]) {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let test = std::process::Command::new(cargo)
        .args(["test", "--offline", "--quiet"])
        .current_dir(krate)
        .env("CARGO_TARGET_DIR", target)
        .envs(env.iter().copied())
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&test.stdout);
    assert!(
        test.status.success(),
        "the generated crate's tests failed:\n{log}\n{}",
        String::from_utf8_lossy(&test.stderr)
    );
    assert!(log.contains("1 passed"), "{log}");
}

/// A temporary folder of a test, removed with its contents when dropped, also when the test
/// panics; it dereferences to its path.
pub(crate) struct Scratch(tempfile::TempDir);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}

/// A new, empty temporary folder `dynsym-NAME-…` (see [`Scratch`]).
pub(crate) fn scratch(name: &str) -> Scratch {
    Scratch(
        tempfile::Builder::new()
            .prefix(&format!("dynsym-{name}-"))
            .tempdir()
            .expect("a temporary folder"),
    )
}
