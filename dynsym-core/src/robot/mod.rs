//! Robot descriptions: the validated model and the loaders that build it.

pub mod model;

pub use model::*;
