//! `tracing` set-up: `-v` info, `-vv` debug, `-vvv` trace, or `RUST_LOG`; warnings by default,
//! errors only with `-q`. Log lines go to stderr above any progress bars (through
//! [`super::progress::suspend`]) and carry colour codes only when stderr is a terminal.

use std::io::{IsTerminal, Write};
use tracing_subscriber::filter::Targets;
use tracing_subscriber::prelude::*;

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
    // `RUST_LOG` as `level` or `target=level,...` (the `Targets` syntax, without the regular
    // expressions of `EnvFilter`, whose regex engine was a tenth of a fresh build).
    let filter = std::env::var("RUST_LOG")
        .ok()
        .and_then(|s| s.parse::<Targets>().ok())
        .unwrap_or_else(|| default.parse().expect("a plain level is a valid filter"));
    let fmt = tracing_subscriber::fmt::layer()
        .with_writer(|| AboveBars)
        .with_ansi(std::io::stderr().is_terminal())
        .with_target(false);
    let _ = tracing_subscriber::registry()
        .with(fmt)
        .with(filter)
        .try_init();
}
