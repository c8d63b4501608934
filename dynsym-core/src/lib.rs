#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod chain;
pub mod codegen;
pub mod expr;
#[cfg(feature = "identification")]
pub mod identification;
pub mod kinematics;
pub mod lagrange;
#[cfg(feature = "latex")]
pub mod latex;
mod linalg;
pub mod regressor;
pub mod rnea;
pub mod robot;
mod text;
mod vecmath;
