//! Long text on a terminal: `derive`, `text` and `latex` print a summary instead of flooding it.
//!
//! The full text goes to standard output when it is not a terminal (a pipe, a file: scripts
//! rely on it), to `-o FILE`, or with `--full`. On a terminal, a text of more than
//! [`MAX_LINES`] lines or [`MAX_BYTES`] bytes is replaced by a summary: the robot, the size of
//! each part, the node counts, and the commands that give the whole (`-o FILE`, `--full | less`)
//! or code instead (`dynsym program`, `dynsym rust`). `--summary` prints the summary anywhere.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};

/// A text longer than this many lines is summarised on a terminal (a few dozen screens).
pub(crate) const MAX_LINES: usize = 1000;
/// A text longer than this many bytes (64 KiB) is summarised on a terminal.
pub(crate) const MAX_BYTES: usize = 64 * 1024;

/// Where the text goes, and whether in full: shared by `derive`, `text` and `latex`.
#[derive(Debug, clap::Args)]
pub(crate) struct Printed {
    /// Write the full text to this file (a regular file atomically: a temporary file beside it,
    /// renamed into place; a symlink's target the same way; a FIFO or device directly).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub(crate) output: Option<PathBuf>,
    /// Print the full text on a terminal too (by default a text of more than 1000 lines or
    /// 64 KiB is summarised there).
    #[arg(long, conflicts_with = "summary")]
    full: bool,
    /// Print only a summary (sizes, node counts, how to get the rest), even when standard
    /// output is not a terminal; with -o, the file gets the full text and the summary is printed.
    #[arg(long)]
    summary: bool,
}

/// Whether a text of `bytes` bytes in `lines` lines floods a terminal.
fn is_large(bytes: usize, lines: usize) -> bool {
    bytes > MAX_BYTES || lines > MAX_LINES
}

impl Printed {
    /// Whether standard output gets the summary rather than the text.
    fn summarises(&self, text: &str, stdout_is_terminal: bool) -> bool {
        if self.summary {
            return true;
        }
        if self.full || self.output.is_some() {
            return false;
        }
        stdout_is_terminal && is_large(text.len(), text.lines().count())
    }

    /// Writes `text` to `-o FILE`, and to standard output the text or its summary (built by
    /// `summary` only if needed).
    pub(crate) fn emit(
        &self,
        text: &str,
        summary: impl FnOnce(Option<&Path>) -> String,
    ) -> anyhow::Result<()> {
        if let Some(path) = &self.output {
            crate::output::write_file(path, text.as_bytes())?;
        }
        if self.summarises(text, std::io::stdout().is_terminal()) {
            crate::output::print(summary(self.output.as_deref()).as_bytes())
        } else if self.output.is_none() {
            crate::output::print(text.as_bytes())
        } else {
            Ok(())
        }
    }
}

/// A size in bytes as people read it: `812 B`, `64.2 kB`, `5.1 MB` (powers of 1000).
pub(crate) fn size(bytes: usize) -> String {
    const UNITS: [&str; 4] = ["kB", "MB", "GB", "TB"];
    if bytes < 1000 {
        return format!("{bytes} B");
    }
    let mut x = bytes as f64 / 1000.0;
    let mut unit = 0;
    while x >= 999.95 && unit + 1 < UNITS.len() {
        x /= 1000.0;
        unit += 1;
    }
    format!("{x:.1} {}", UNITS[unit])
}

/// A count with thousands separated: `12,345`.
pub(crate) fn count(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// One part of a printed text: its title and how much of the text it takes.
#[derive(Debug, PartialEq)]
pub(crate) struct Part {
    /// As `mass matrix D(q)`.
    pub(crate) title: String,
    /// What it holds, as `28 entries` or `1,204 lines`.
    pub(crate) holds: String,
    /// Its bytes in the text.
    pub(crate) bytes: usize,
}

/// A summary's text. `heading` is its first line (the robot); `command` is the subcommand and
/// its arguments other than `-o` (`derive robots/panda.yaml --numeric`); `extension` the
/// suggested file's (`txt`, `tex`); `extra` lines after the parts (node counts, short entries).
pub(crate) struct Summary<'a> {
    pub(crate) heading: String,
    pub(crate) text: &'a str,
    pub(crate) parts: Vec<Part>,
    pub(crate) extra: Vec<String>,
    pub(crate) command: String,
    pub(crate) file: &'a Path,
    pub(crate) robot: &'a str,
    pub(crate) extension: &'a str,
}

impl Summary<'_> {
    /// The summary as printed; `written` is the file that got the full text, if any.
    pub(crate) fn render(&self, written: Option<&Path>) -> String {
        let mut out = String::new();
        for line in self.heading.lines() {
            out.push_str(&shortened(line, MAX_HEADING));
            out.push('\n');
        }
        let lines = self.text.lines().count();
        out.push_str(&format!(
            "summary: the full text is {} in {} lines{}\n",
            size(self.text.len()),
            count(lines),
            if is_large(self.text.len(), lines) {
                ", too long for a terminal"
            } else {
                ""
            }
        ));
        let width = self.parts.iter().map(|p| p.title.len()).max().unwrap_or(0);
        let holds = self.parts.iter().map(|p| p.holds.len()).max().unwrap_or(0);
        for p in &self.parts {
            out.push_str(&format!(
                "  {:width$}  {:>holds$}, {} of text\n",
                p.title,
                p.holds,
                size(p.bytes)
            ));
        }
        for line in &self.extra {
            out.push_str(line);
            out.push('\n');
        }
        let file = self.file.display();
        match written {
            Some(path) => out.push_str(&format!("the full text is in {}\n", path.display())),
            None => {
                let name = suggested_name(self.robot, self.extension);
                out.push_str(&format!(
                    "the full text: `dynsym {} -o {name}` writes it to a file; `dynsym {} --full | less` pages it\n",
                    self.command, self.command
                ));
            }
        }
        out.push_str(&format!(
            "as code instead: `dynsym program {file}` (straight-line programs with operation counts), `dynsym rust {file}` (a Rust module)\n"
        ));
        out
    }
}

/// The longest heading line a summary prints (a long list of parameters is cut).
const MAX_HEADING: usize = 160;

/// `line` cut to `max` characters, `…` marking a cut.
fn shortened(line: &str, max: usize) -> String {
    if line.chars().count() <= max {
        return line.to_owned();
    }
    let mut s: String = line.chars().take(max - 1).collect();
    s.push('…');
    s
}

/// A file name for the robot's text: its name with letters, digits, `-` and `_` kept.
fn suggested_name(robot: &str, extension: &str) -> String {
    let stem: String = robot
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
        .take(64)
        .collect();
    let stem = if stem.is_empty() { "robot" } else { &stem };
    format!("{stem}.{extension}")
}

/// A section's heading shortened to its name: `mass matrix D(q), symmetric …:` → `mass matrix
/// D(q)`; `gravity g(q) = dP/dq:` → `gravity g(q)`.
pub(crate) fn short_title(line: &str) -> String {
    let mut t = line.trim().trim_end_matches(':');
    for cut in [", ", " = ", " $", ":"] {
        if let Some(i) = t.find(cut) {
            t = &t[..i];
        }
    }
    shortened(t.trim(), 40)
}

/// The parts of a text split at the lines `starts` accepts (a section's heading), each titled
/// by its shortened heading and sized in lines and bytes; what precedes the first heading is
/// left out. Used on the `text` and `latex` output, whose sections are not otherwise marked.
pub(crate) fn parts_by_headings(text: &str, starts: impl Fn(&str) -> Option<String>) -> Vec<Part> {
    let mut parts: Vec<(String, usize, usize)> = Vec::new();
    for line in text.split_inclusive('\n') {
        if let Some(title) = starts(line) {
            parts.push((title, 0, 0));
        }
        if let Some(p) = parts.last_mut() {
            p.1 += 1;
            p.2 += line.len();
        }
    }
    parts
        .into_iter()
        .map(|(title, lines, bytes)| Part {
            title,
            holds: format!("{} line{}", count(lines), if lines == 1 { "" } else { "s" }),
            bytes,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn printed(output: Option<&str>, full: bool, summary: bool) -> Printed {
        Printed {
            output: output.map(PathBuf::from),
            full,
            summary,
        }
    }

    #[test]
    fn a_large_text_is_summarised_only_on_a_terminal_without_full_or_o() {
        let small = "x\n".repeat(MAX_LINES);
        let long = "x\n".repeat(MAX_LINES + 1);
        let wide = "x".repeat(MAX_BYTES + 1);
        let default = printed(None, false, false);
        assert!(!default.summarises(&small, true));
        assert!(default.summarises(&long, true));
        assert!(default.summarises(&wide, true));
        // Not a terminal: the full text, always (scripts and tests rely on it).
        assert!(!default.summarises(&long, false));
        assert!(!default.summarises(&wide, false));
        // --full, or -o (the file gets the text): no summary on the terminal.
        assert!(!printed(None, true, false).summarises(&wide, true));
        assert!(!printed(Some("x.txt"), false, false).summarises(&wide, true));
        // --summary: anywhere, even a small text, even with -o.
        assert!(printed(None, false, true).summarises(&small, false));
        assert!(printed(Some("x.txt"), false, true).summarises("x\n", false));
    }

    #[test]
    fn sizes_and_counts_read_as_people_write_them() {
        assert_eq!(size(812), "812 B");
        assert_eq!(size(64_200), "64.2 kB");
        assert_eq!(size(5_113_130), "5.1 MB");
        assert_eq!(size(999_999), "1.0 MB");
        assert_eq!(size(167_000_000), "167.0 MB");
        assert_eq!(count(7), "7");
        assert_eq!(count(1234), "1,234");
        assert_eq!(count(12_345_678), "12,345,678");
    }

    #[test]
    fn headings_shorten_to_their_names() {
        assert_eq!(
            short_title("mass matrix D(q), symmetric (d_ji = d_ij):"),
            "mass matrix D(q)"
        );
        assert_eq!(short_title("gravity g(q) = dP/dq:"), "gravity g(q)");
        assert_eq!(
            short_title("Christoffel symbols $c_{ijk} = \\frac{1}{2}$, equal ones together"),
            "Christoffel symbols"
        );
        assert_eq!(suggested_name("my arm/2", "txt"), "myarm2.txt");
        assert_eq!(suggested_name("§", "tex"), "robot.tex");
    }
}
