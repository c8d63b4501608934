//! The derive's tests, one binary: a module per subject. Run one with
//! `cargo test -p dynsym --test suite MODULE::`, e.g. `cargo test -p dynsym --test suite no_std::`.

mod compile_fail;
mod docs;
mod nalgebra;
mod no_std;
mod robot_value;
