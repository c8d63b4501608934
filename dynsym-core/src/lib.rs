#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod codegen;
pub mod expr;
pub mod forward_kinematics;
pub mod identification;
pub mod kinematics;
pub mod lagrange;
pub mod latex;
pub mod newton_euler;
pub mod regressor;
pub mod rnea;
pub mod robot;
mod spatial;
pub mod text;
