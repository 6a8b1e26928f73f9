//! What a long command is doing, on a terminal: a spinner with the stage's
//! name and the time it has taken, one line, erased when the command ends.
//! Hidden when standard error is not a terminal (piped, redirected, CI) and
//! with `--quiet`: indicatif draws nothing then.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// `--quiet`, set once by `main`.
static QUIET: AtomicBool = AtomicBool::new(false);

pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// The spinner of one command; each [`Progress::stage`] renames it.
pub struct Progress {
    bar: ProgressBar,
}

impl Progress {
    /// A spinner showing `stage`.
    pub fn start(stage: &str) -> Progress {
        let target = if QUIET.load(Ordering::Relaxed) {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let bar = ProgressBar::with_draw_target(None, target);
        bar.set_style(
            ProgressStyle::with_template("{spinner} {msg} ({elapsed})").expect("a valid template"),
        );
        bar.set_message(stage.to_string());
        bar.enable_steady_tick(Duration::from_millis(120));
        Progress { bar }
    }

    /// Moves on to `stage`.
    pub fn stage(&self, stage: &str) {
        self.bar.set_message(stage.to_string());
    }

    /// Prints `line` above the spinner (a report line as it happens).
    pub fn println(&self, line: &str) {
        if self.bar.is_hidden() {
            eprintln!("{line}");
        } else {
            self.bar.println(line);
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
