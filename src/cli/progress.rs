//! The terminal renderer of the library's progress interface ([`ProgressSink`]): one
//! indicatif bar per open task (stage, and the work inside it), steps/s and ETA, drawn only
//! when stderr is a terminal and `CI` is unset; silent in pipes and CI.

use crate::sim::ProgressSink;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;

/// Bars on stderr, nested like the tasks (innermost last).
pub struct TerminalProgress {
    multi: MultiProgress,
    open: Mutex<Vec<ProgressBar>>,
}

impl TerminalProgress {
    /// A renderer on stderr when it is a terminal and `CI` is unset, hidden otherwise.
    pub fn new() -> Self {
        let visible = std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
        let target = if visible {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        Self {
            multi: MultiProgress::with_draw_target(target),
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
            ProgressStyle::with_template(
                "{prefix:>12} [{bar:40}] {pos}/{len} {per_sec} ETA {eta} {msg}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        bar.set_prefix(label.to_string());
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
