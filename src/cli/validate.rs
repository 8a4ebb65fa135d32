//! `deep-trails validate SCENE.ron`: parse and build the scene (schedules included), no steps.

use super::CliError;
use std::path::PathBuf;

/// Arguments of `deep-trails validate`.
#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// The scene file (RON).
    pub scene: PathBuf,
    /// Memory budget for the voxel grid, MiB (default 4096).
    #[arg(long, value_name = "MIB", default_value_t = 4096)]
    pub memory_budget: u64,
}

/// Run the command: prints the stage plan on success.
pub fn run(args: ValidateArgs) -> Result<(), CliError> {
    let sim = super::run::load(&args.scene, None, args.memory_budget)?;
    let mut out = format!("{}: ok\n", args.scene.display());
    for (name, cap) in sim.stage_plan() {
        out.push_str(&format!("  stage {name}: up to {cap} steps\n"));
    }
    super::print(&out);
    Ok(())
}
