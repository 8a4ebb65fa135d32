//! `deep-trails fe`: run an LS-DYNA keyword deck with the explicit shell solver.

use super::CliError;

/// Arguments of `deep-trails fe`.
#[derive(Debug, clap::Args)]
pub struct FeArgs {}

/// Run the command.
pub fn run(_args: FeArgs, _threads: usize) -> Result<(), CliError> {
    Err(CliError::runtime("fe: not built yet"))
}
