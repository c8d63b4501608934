#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod expr;
pub mod kinematics;
pub mod lagrange;
pub mod rnea;
pub mod robot;
