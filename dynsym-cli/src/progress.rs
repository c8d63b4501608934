//! Progress of long work, on a terminal: a spinner on standard error with what is being done and
//! the time so far, ticking in the background (indicatif).
//!
//! Drawn only when standard error is a terminal (and `TERM` is not `dumb`): when it is a file, a
//! pipe or a test's capture, nothing at all is written. The line is cleared when the stage ends,
//! so nothing of it remains above the command's output or its error. One spinner at a time: a
//! stage begun inside another changes the spinner's message, and puts the outer one back when
//! it ends. Lines written to standard error meanwhile go through [`suspend`] (as
//! [`crate::output::note`] does), so that they are not drawn over.
//!
//! ```ignore
//! let _stage = progress::stage("generating code");
//! ... // the long work; the spinner goes when `_stage` is dropped
//! ```

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal as _;
use std::sync::{Mutex, MutexGuard};
use std::time::Duration;

/// The spinner on screen, if any.
static ACTIVE: Mutex<Option<ProgressBar>> = Mutex::new(None);

fn active() -> MutexGuard<'static, Option<ProgressBar>> {
    ACTIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// A stage of long work, shown while it lives (see the module's documentation).
#[must_use = "the spinner goes away when the stage is dropped"]
pub(crate) struct Stage {
    /// The spinner and, for a stage inside another, the outer stage's message to put back.
    shown: Option<(ProgressBar, Option<String>)>,
}

/// Whether progress is drawn: standard error is a terminal that can redraw a line.
fn enabled() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("TERM").is_none_or(|t| t != "dumb")
}

/// Begins a stage: `msg` (e.g. "deriving robots/panda.yaml") with a spinner and the elapsed
/// time on standard error, if it is a terminal; nothing otherwise.
pub(crate) fn stage(msg: &str) -> Stage {
    begin(msg, enabled().then(ProgressDrawTarget::stderr))
}

/// [`stage`], drawn on `target` (none: not shown).
fn begin(msg: &str, target: Option<ProgressDrawTarget>) -> Stage {
    let Some(target) = target else {
        return Stage { shown: None };
    };
    let mut slot = active();
    if let Some(bar) = slot.as_ref() {
        let outer = bar.message();
        bar.set_message(msg.to_owned());
        return Stage {
            shown: Some((bar.clone(), Some(outer))),
        };
    }
    let bar = ProgressBar::with_draw_target(None, target);
    let style = ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
        .unwrap_or_else(|_| ProgressStyle::default_spinner());
    bar.set_style(style);
    bar.set_message(msg.to_owned());
    bar.enable_steady_tick(Duration::from_millis(100));
    *slot = Some(bar.clone());
    Stage {
        shown: Some((bar, None)),
    }
}

impl Drop for Stage {
    fn drop(&mut self) {
        let Some((bar, outer)) = self.shown.take() else {
            return;
        };
        match outer {
            Some(msg) => bar.set_message(msg),
            None => {
                bar.finish_and_clear();
                *active() = None;
            }
        }
    }
}

/// Runs `f` (which writes to standard error) with the spinner, if one is shown, taken off the
/// screen meanwhile and drawn again after.
pub(crate) fn suspend<R>(f: impl FnOnce() -> R) -> R {
    let bar = active().clone();
    match bar {
        Some(bar) => bar.suspend(f),
        None => f(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stage_inside_another_changes_the_message_and_puts_it_back() {
        // A hidden target: the bookkeeping of a terminal's spinner, drawn nowhere.
        let outer = begin("deriving", Some(ProgressDrawTarget::hidden()));
        let bar = active().clone().expect("the outer stage's spinner");
        assert_eq!(bar.message(), "deriving");
        {
            let _inner = begin("rendering", Some(ProgressDrawTarget::hidden()));
            assert_eq!(bar.message(), "rendering");
            assert_eq!(suspend(|| 7), 7);
        }
        assert_eq!(bar.message(), "deriving");
        assert!(!bar.is_finished());
        drop(outer);
        assert!(bar.is_finished());
        assert!(active().is_none());
        // No target (standard error is not a terminal): nothing is kept or drawn.
        let quiet = begin("deriving", None);
        assert!(quiet.shown.is_none());
        assert!(active().is_none());
    }
}
