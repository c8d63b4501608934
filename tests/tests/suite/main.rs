//! The cross-crate tests, one binary (one link of the workspace instead of one per file): a
//! module per subject. Run one with `cargo test -p dynsym-tests --test suite MODULE::`, e.g.
//! `cargo test -p dynsym-tests --test suite bad_input::`.

mod architecture;
mod bad_input;
mod budget;
mod census;
mod closed_forms;
mod codegen;
mod derivatives;
mod determinism;
mod facade;
mod fixed_frames;
mod forms;
mod fuzz;
mod generated;
mod kinematics_generated;
mod kinematics_oracle;
mod latex;
mod pinocchio;
mod properties;
mod regressor;
mod rnea_agreement;
mod scale;
mod snapping;
mod spatial_algorithms;
mod trees;
mod trig;
mod urdf;

/// The tests' temporary folders go away with their contents, also when a test panics.
#[test]
fn a_scratch_folder_is_removed_also_when_its_test_panics() {
    let mut path = None;
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let dir = dynsym_tests::scratch("panics");
        std::fs::create_dir(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub").join("file"), "x").unwrap();
        path = Some(dir.to_path_buf());
        panic!("a failing test");
    }));
    assert!(result.is_err());
    let path = path.expect("the folder was made");
    assert!(path.starts_with(std::env::temp_dir()), "{}", path.display());
    assert!(!path.exists(), "{} is left", path.display());
}
