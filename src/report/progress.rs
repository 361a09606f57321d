//! Progress of a report on stderr: a bar on a terminal, one plain line per step otherwise (CI
//! logs), nothing with `--quiet`.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// An indicatif bar (stderr is a terminal).
    Bar,
    /// `wishbone report: <step>` lines.
    Lines,
    /// Nothing.
    Quiet,
}

impl Mode {
    /// A bar when stderr is a terminal, lines otherwise, nothing when `quiet`.
    pub fn detect(quiet: bool) -> Mode {
        if quiet {
            Mode::Quiet
        } else if std::io::stderr().is_terminal() {
            Mode::Bar
        } else {
            Mode::Lines
        }
    }
}

/// The reporter a report build calls; shared by the threads that draw.
#[derive(Debug)]
pub struct Progress {
    mode: Mode,
    bar: Mutex<Option<ProgressBar>>,
    done: AtomicUsize,
}

impl Progress {
    pub fn new(mode: Mode) -> Progress {
        Progress { mode, bar: Mutex::new(None), done: AtomicUsize::new(0) }
    }

    /// Shows nothing (library use, tests).
    pub fn quiet() -> Progress {
        Progress::new(Mode::Quiet)
    }

    /// Starts counting `total` units of work.
    pub fn start(&self, total: usize) {
        if self.mode == Mode::Bar {
            let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template("{prefix:.bold} [{bar:32}] {pos}/{len} {wide_msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
            bar.set_style(style);
            bar.set_prefix("report");
            *self.bar.lock().unwrap_or_else(|e| e.into_inner()) = Some(bar);
        }
    }

    /// A step begins.
    pub fn step(&self, what: &str) {
        match self.mode {
            Mode::Bar => {
                if let Some(b) = &*self.bar.lock().unwrap_or_else(|e| e.into_inner()) {
                    b.set_message(what.to_string());
                }
            }
            Mode::Lines => say(what),
            Mode::Quiet => {}
        }
    }

    /// One unit of work is done.
    pub fn advance(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
        if let Some(b) = &*self.bar.lock().unwrap_or_else(|e| e.into_inner()) {
            b.inc(1);
        }
    }

    /// A closing line: `done` with where it went.
    pub fn finish(&self, message: &str) {
        match self.mode {
            Mode::Bar => {
                if let Some(b) = self.bar.lock().unwrap_or_else(|e| e.into_inner()).take() {
                    b.finish_and_clear();
                }
                say(message);
            }
            Mode::Lines => say(message),
            Mode::Quiet => {}
        }
    }

    /// Clears the bar (on an error, before the message is printed).
    pub fn abandon(&self) {
        if let Some(b) = self.bar.lock().unwrap_or_else(|e| e.into_inner()).take() {
            b.finish_and_clear();
        }
    }
}

/// A progress line on stderr; one that cannot be written (stderr on a full disk) is dropped, as
/// progress is not the command's output.
fn say(what: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "wishbone report: {what}");
}
