//! The derive's errors are compile errors at the right span (`tests/ui/*.rs` beside their
//! `.stderr`; regenerate with
//! `TRYBUILD=overwrite cargo test -p dynsym --test suite compile_fail::`).
//!
//! trybuild builds each case as a crate in `target/tests/trybuild/dynsym`, whose
//! `CARGO_MANIFEST_DIR` is that folder: the cases name their descriptions from there
//! (`../../../../dynsym/tests/ui/…`, with the default target directory).

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
