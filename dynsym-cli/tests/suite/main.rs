//! The `dynsym` command's tests, one binary: a module per subject. Run one with
//! `cargo test -p dynsym-cli --test suite MODULE::`, e.g. `cargo test -p dynsym-cli --test suite cli::`.

mod budget;
mod cli;
mod common;
mod eval_kinematics;
mod functions;
mod nostd;
mod snapping;
