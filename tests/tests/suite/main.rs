//! The cross-crate tests, one binary (one link of the workspace instead of one per file): a
//! module per subject. Run one with `cargo test -p dynsym-tests --test suite MODULE::`, e.g.
//! `cargo test -p dynsym-tests --test suite bad_input::`.

mod bad_input;
mod budget;
mod closed_forms;
mod codegen;
mod derivatives;
mod determinism;
mod fixed_frames;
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
mod trig;
mod urdf;
