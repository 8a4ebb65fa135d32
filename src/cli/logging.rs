//! `tracing` set-up: `-v` info, `-vv` debug, `-vvv` trace, or `RUST_LOG`; warnings by default,
//! errors only with `-q`. Log lines go to stderr above any progress bars (through
//! [`super::progress::suspend`]) and carry colour codes only when stderr is a terminal.

use std::io::{IsTerminal, Write};
use tracing_subscriber::EnvFilter;

/// A stderr writer that prints each log line with the progress bars suspended.
pub struct AboveBars;

impl Write for AboveBars {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        super::progress::suspend(|| std::io::stderr().write_all(buf))?;
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        std::io::stderr().flush()
    }
}

/// Install the stderr subscriber once.
pub fn init(verbose: u8, quiet: bool) {
    let default = match (quiet, verbose) {
        (true, _) => "error",
        (_, 0) => "warn",
        (_, 1) => "info",
        (_, 2) => "debug",
        _ => "trace",
    };
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(default));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(|| AboveBars)
        .with_ansi(std::io::stderr().is_terminal())
        .with_target(false)
        .try_init();
}
