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

/// The most names an error lists before "and N more".
pub(crate) const MAX_LISTED: usize = 12;

/// The longest name (in characters) an error lists whole; a longer one is cut with `…`.
const MAX_LISTED_NAME: usize = 60;

/// `names` as an error lists them: each in backticks, comma-separated, at most [`MAX_LISTED`]
/// of them and then "and N more", each cut to 60 characters (a file of 10⁵ root links made a
/// 1 MB message).
pub(crate) fn name_list<S: AsRef<str>>(names: &[S]) -> String {
    let mut out: Vec<String> = names
        .iter()
        .take(MAX_LISTED)
        .map(|n| {
            let n = n.as_ref();
            if n.chars().count() <= MAX_LISTED_NAME {
                format!("`{n}`")
            } else {
                let head: String = n.chars().take(MAX_LISTED_NAME - 1).collect();
                format!("`{head}…`")
            }
        })
        .collect();
    if names.len() > MAX_LISTED {
        out.push(format!("and {} more", names.len() - MAX_LISTED));
    }
    out.join(", ")
}

/// Bytes per checkpoint of a [`TextIndex`].
pub(crate) const BLOCK: usize = 1024;

/// What a [`TextIndex`] knows at the start of one block.
#[derive(Clone, Copy, Debug)]
struct Checkpoint {
    /// Newlines before the block.
    newlines: u64,
    /// Characters before the block.
    chars: u64,
    /// The byte offset where the line the block begins in starts.
    line_start: usize,
    /// Characters before that line start.
    line_start_chars: u64,
}

/// The 1-based line and column (in characters) of any byte offset of a text, each found by
/// looking at one block of at most [`BLOCK`] bytes: built in one pass over the text (32 bytes
/// per block), so that locating any number of places costs time linear in the text and their
/// number (counting from the start for each place made a loader's errors and warnings
/// quadratic in the file).
/// It holds no reference to the text: [`TextIndex::line_column`] takes the text it was built
/// from.
#[derive(Debug)]
pub(crate) struct TextIndex {
    blocks: Vec<Checkpoint>,
}

/// Whether a byte starts a character (is not a UTF-8 continuation byte).
fn starts_char(b: u8) -> bool {
    b & 0xC0 != 0x80
}

impl TextIndex {
    /// The index of `text`.
    pub(crate) fn new(text: &str) -> Self {
        let bytes = text.as_bytes();
        let mut blocks = Vec::with_capacity(bytes.len() / BLOCK + 1);
        let mut at = Checkpoint {
            newlines: 0,
            chars: 0,
            line_start: 0,
            line_start_chars: 0,
        };
        for (k, block) in bytes.chunks(BLOCK).enumerate() {
            blocks.push(at);
            for (i, &b) in block.iter().enumerate() {
                if starts_char(b) {
                    at.chars += 1;
                }
                if b == b'\n' {
                    at.newlines += 1;
                    at.line_start = k * BLOCK + i + 1;
                    at.line_start_chars = at.chars;
                }
            }
        }
        blocks.push(at);
        #[cfg(test)]
        SCANNED.with(|s| s.set(s.get() + bytes.len() as u64));
        TextIndex { blocks }
    }

    /// The 1-based line and column of byte `at` of `text`, the text the index was built from
    /// (its end past it).
    pub(crate) fn line_column(&self, text: &str, at: usize) -> (u64, u64) {
        let text = text.as_bytes();
        let at = at.min(text.len());
        let k = at / BLOCK;
        let cp = self.blocks[k];
        let block_start = k * BLOCK;
        let seg = &text[block_start..at];
        #[cfg(test)]
        SCANNED.with(|s| s.set(s.get() + seg.len() as u64));
        let newlines = cp.newlines + seg.iter().filter(|&&b| b == b'\n').count() as u64;
        let chars_at = cp.chars + seg.iter().filter(|&&b| starts_char(b)).count() as u64;
        let line_start_chars = match seg.iter().rposition(|&b| b == b'\n') {
            Some(i) => cp.chars + seg[..=i].iter().filter(|&&b| starts_char(b)).count() as u64,
            None => cp.line_start_chars,
        };
        (newlines + 1, chars_at - line_start_chars + 1)
    }
}

#[cfg(test)]
thread_local! {
    /// Bytes a [`TextIndex`] looked at on this thread: its build and its lookups.
    pub(crate) static SCANNED: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The line and column of `at` counted from the start (what the index must agree with).
    fn counted(text: &str, at: usize) -> (u64, u64) {
        let before = &text[..at];
        let line = before.matches('\n').count() as u64 + 1;
        let start = before.rfind('\n').map_or(0, |i| i + 1);
        (line, before[start..].chars().count() as u64 + 1)
    }

    #[test]
    fn the_index_agrees_with_counting_from_the_start() {
        // Short and long lines (one of 10,000 bytes spans blocks), multi-byte characters
        // across block edges, a final line without a newline, and the end of the text.
        let mut text = String::new();
        for i in 0..3000 {
            match i % 7 {
                0 => text.push_str(&"é".repeat(i % 50)),
                3 => text.push_str(&"x".repeat(10_000)),
                5 => text.push_str("\u{1F600} ünï\r"),
                _ => text.push_str("<link name=\"a\"/>"),
            }
            text.push('\n');
        }
        text.push_str("last ü");
        let index = TextIndex::new(&text);
        let offsets: Vec<usize> = (0..text.len())
            .step_by(997)
            .chain([0, text.len()])
            .chain((BLOCK - 3..BLOCK + 3).chain(3 * BLOCK - 2..3 * BLOCK + 2))
            .filter(|&at| text.is_char_boundary(at))
            .collect();
        assert!(offsets.len() > 1000);
        for at in offsets {
            assert_eq!(
                index.line_column(&text, at),
                counted(&text, at),
                "at byte {at}"
            );
        }
        assert_eq!(TextIndex::new("").line_column("", 0), (1, 1));
    }
}
