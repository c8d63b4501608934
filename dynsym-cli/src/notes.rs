//! What a command notes on standard error besides its result: at most one line per robot for
//! the notes (each in full with `--verbose`, none with `--quiet`), printed when the command
//! succeeds — a command that fails prints its error alone.

use dynsym_core::kinematics::Mode;
use dynsym_core::robot::{Loaded, ROUNDING_TOLERANCE};
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU8, Ordering};

const NORMAL: u8 = 0;
const QUIET: u8 = 1;
const VERBOSE: u8 = 2;

static LEVEL: AtomicU8 = AtomicU8::new(NORMAL);
static PENDING: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// `--quiet` and `--verbose` of the command.
pub(crate) fn set_level(quiet: bool, verbose: bool) {
    let level = if quiet {
        QUIET
    } else if verbose {
        VERBOSE
    } else {
        NORMAL
    };
    LEVEL.store(level, Ordering::Relaxed);
}

fn level() -> u8 {
    LEVEL.load(Ordering::Relaxed)
}

/// A line to print when the command succeeds (unless `--quiet`).
pub(crate) fn defer(line: String) {
    if level() != QUIET {
        PENDING.lock().unwrap_or_else(|e| e.into_inner()).push(line);
    }
}

/// Prints the deferred lines, once.
pub(crate) fn flush() {
    let lines = std::mem::take(&mut *PENDING.lock().unwrap_or_else(|e| e.into_inner()));
    for line in lines {
        crate::output::note(&line);
    }
}

/// The notes and warnings of a loaded description: its warnings (one line, or each with
/// `--verbose`), and one note on its angles near multiples of π/2 — those taken as exact by
/// `--snap-angles`, or those kept as written that it would snap, with what that would save
/// (each, and the decimals of π/2 taken as exact, with `--verbose`).
pub(crate) fn loaded(file: &Path, loaded: &Loaded, mode: Mode) {
    if level() == QUIET {
        return;
    }
    let verbose = level() == VERBOSE;
    let file = file.display();
    match loaded.warnings.as_slice() {
        [] => {}
        [w] => defer(format!("warning: {w}")),
        all if verbose => all.iter().for_each(|w| defer(format!("warning: {w}"))),
        [first, rest @ ..] => defer(format!(
            "warning: {first}; and {} more warnings (--verbose lists each)",
            rest.len()
        )),
    }
    let angles = &loaded.angles;
    if verbose {
        for s in &angles.rounded {
            defer(format!(
                "note: {file}: {s}: decimal rounding (within {ROUNDING_TOLERANCE:.0e} rad), exact"
            ));
        }
        for s in &angles.snapped {
            defer(format!("note: {file}: {s} (--snap-angles)"));
        }
        for s in &angles.kept {
            defer(format!(
                "note: {file}: {} kept as written (--snap-angles would take it as {})",
                s.describe_kept(),
                s.used_text()
            ));
        }
    }
    if let Some(note) =
        dynsym_core::codegen::angles::snapped_angles_note(&angles.snapped, "--snap-angles")
    {
        defer(format!("note: {file}: {note}"));
    } else if let Some(note) = dynsym_core::codegen::angles::kept_angles_note(
        &loaded.robot,
        &angles.kept,
        mode,
        "--snap-angles",
    ) {
        defer(format!("note: {file}: {note}"));
    }
}
