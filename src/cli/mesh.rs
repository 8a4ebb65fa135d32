//! `deep-trails mesh`: surface reconstruction of an oriented point cloud.

use super::CliError;

/// Arguments of `deep-trails mesh`.
#[derive(Debug, clap::Args)]
pub struct MeshArgs {}

/// Run the command.
pub fn run(_args: MeshArgs) -> Result<(), CliError> {
    Err(CliError::runtime("mesh: not built yet"))
}
