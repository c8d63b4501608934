//! The `dynsym` command's tests, one binary: a module per subject. Run one with
//! `cargo test -p dynsym-cli --test suite MODULE::`, e.g. `cargo test -p dynsym-cli --test suite cli::`.

mod budget;
mod cli;
mod common;
mod docs;
mod eval_kinematics;
mod eval_trees;
mod functions;
mod nostd;
mod snapping;

/// The tests' temporary folders go away with their contents, also when a test panics.
#[test]
fn a_scratch_folder_is_removed_also_when_its_test_panics() {
    let mut path = None;
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let dir = common::scratch("panics");
        std::fs::write(dir.join("file"), "x").unwrap();
        path = Some(dir.to_path_buf());
        panic!("a failing test");
    }));
    assert!(result.is_err());
    let path = path.expect("the folder was made");
    assert!(!path.exists(), "{} is left", path.display());
}
