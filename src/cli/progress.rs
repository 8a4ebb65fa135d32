//! The terminal renderer of the library's progress interface ([`ProgressSink`]): one
//! indicatif bar per open task (stage, and the work inside it), steps/s and ETA, drawn only
//! when stderr is a terminal, `CI` is unset and `-q` was not given; silent otherwise. Bars
//! fit the terminal width (80 columns at least). Every bar lives in one process-wide
//! [`MultiProgress`] ([`bars`]); the log writer prints through it ([`suspend`]) so log
//! lines appear above the bars instead of breaking them.

use crate::sim::ProgressSink;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, OnceLock};

/// Set by `-q`: no bars at all.
static QUIET: AtomicBool = AtomicBool::new(false);

/// Silence every bar of this process (`-q`).
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// True when bars are drawn: stderr is a terminal, `CI` is unset and not quiet.
pub fn visible() -> bool {
    !QUIET.load(Ordering::Relaxed)
        && std::io::stderr().is_terminal()
        && std::env::var_os("CI").is_none()
}

/// The process-wide bar set on stderr (hidden when not [`visible`]).
pub fn bars() -> &'static MultiProgress {
    static BARS: OnceLock<MultiProgress> = OnceLock::new();
    BARS.get_or_init(|| {
        MultiProgress::with_draw_target(if visible() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        })
    })
}

/// Run `f` (which prints to stderr) with the bars cleared, then redraw them.
pub fn suspend<R>(f: impl FnOnce() -> R) -> R {
    bars().suspend(f)
}

/// Bars on stderr, nested like the tasks (innermost last).
pub struct TerminalProgress {
    multi: MultiProgress,
    open: Mutex<Vec<ProgressBar>>,
}

impl TerminalProgress {
    /// A renderer in the process-wide bar set ([`bars`]).
    pub fn new() -> Self {
        Self {
            multi: bars().clone(),
            open: Mutex::new(Vec::new()),
        }
    }
    fn open(&self) -> std::sync::MutexGuard<'_, Vec<ProgressBar>> {
        self.open.lock().unwrap_or_else(|e| e.into_inner())
    }
}

impl Default for TerminalProgress {
    fn default() -> Self {
        Self::new()
    }
}

impl ProgressSink for TerminalProgress {
    fn begin(&self, label: &str, total: u64) {
        let bar = self.multi.add(ProgressBar::new(total));
        bar.set_style(
            // about 45 columns of text beside a bar that takes the rest of the width
            ProgressStyle::with_template(
                "{prefix:>10.bold} [{wide_bar}] {pos}/{len} {per_sec:>9} {eta:>4}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        // long labels are cut so the line fits
        bar.set_prefix(label.chars().take(10).collect::<String>());
        self.open().push(bar);
    }
    fn advance(&self, position: u64) {
        if let Some(bar) = self.open().last() {
            bar.set_position(position);
        }
    }
    fn finish(&self) {
        if let Some(bar) = self.open().pop() {
            bar.finish();
        }
    }
}

impl Drop for TerminalProgress {
    fn drop(&mut self) {
        // Tasks left open by a failed run.
        for bar in self.open().drain(..).rev() {
            bar.abandon();
        }
    }
}
