//! Robot descriptions: the validated model and the loaders that build it.

mod error;
pub mod model;
mod quantity;
pub mod yaml;

pub use error::{Diagnostic, Error};
pub use model::*;

use std::path::Path;

/// Reads and validates a robot description, choosing the format by the file's extension.
pub fn load(path: &Path) -> Result<Robot, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })?;
    let file = path.display().to_string();
    match path.extension().and_then(|e| e.to_str()) {
        Some("yaml" | "yml") => yaml::parse(&text, &file),
        _ => Err(Error::UnknownFormat {
            path: path.to_owned(),
        }),
    }
}
