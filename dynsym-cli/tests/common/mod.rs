//! Shared by the CLI's test files.

use std::path::Path;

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
