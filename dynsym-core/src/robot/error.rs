//! Errors of the robot loaders: each names the file, the line and column, what is wrong and how
//! to fix it.

use std::fmt;
use std::path::PathBuf;

/// An error reading or validating a robot description.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be read. The message names the file; what the system said is the
    /// error's [`source`](std::error::Error::source) (`{:#}` in anyhow prints both, once each).
    #[error("{}: cannot read the file", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The file's extension names no format dynsym reads.
    #[error("{}: unknown description format; expected a .yaml, .yml or .urdf file (or a URDF document starting with <robot>)", path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The description is malformed or not physical.
    #[error("{0}")]
    Invalid(Box<Diagnostic>),
}

/// What is wrong with a description, and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// The file, as given.
    pub file: String,
    /// 1-based line, or 0 when unknown.
    pub line: u64,
    /// 1-based column, or 0 when unknown.
    pub column: u64,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub help: Option<String>,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(
                f,
                "{}:{}:{}: {}",
                self.file, self.line, self.column, self.message
            )?;
        } else {
            write!(f, "{}: {}", self.file, self.message)?;
        }
        if let Some(help) = &self.help {
            write!(f, "\n  help: {help}")?;
        }
        Ok(())
    }
}

impl Error {
    /// The diagnostic of an invalid description.
    pub fn diagnostic(&self) -> Option<&Diagnostic> {
        match self {
            Error::Invalid(d) => Some(d),
            _ => None,
        }
    }
}
