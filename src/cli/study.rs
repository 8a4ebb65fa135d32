//! `deep-trails study STUDY.ron --out DIR [--shard I/N|auto]` and `deep-trails study collect DIR`.

use super::{CliError, progress};
use crate::study::{Shard, StudyError};
use std::path::PathBuf;

/// Arguments of `deep-trails study`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct StudyArgs {
    /// The study file (RON) naming the base scene and the cue layouts.
    #[arg(required = true)]
    pub study: Option<PathBuf>,
    /// Output folder: `variants/<id>/` per variant, then `study.csv`, `summary.json`, pictures.
    #[arg(long, short, required = true)]
    pub out: Option<PathBuf>,
    /// Run only the variants with index % N == I (`I/N`, 0-based), or `auto` for a Slurm job
    /// array (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`).
    #[arg(long, value_name = "I/N|auto")]
    pub shard: Option<String>,
    /// `collect DIR`: merge what the shards wrote into the ranking.
    #[command(subcommand)]
    pub action: Option<StudyAction>,
}

/// Sub-commands of `study`.
#[derive(Debug, clap::Subcommand)]
pub enum StudyAction {
    /// Merge every variant of a study folder into study.csv, summary.json and the pictures.
    Collect {
        /// The study folder (the `--out` of the shards).
        dir: PathBuf,
    },
}

fn cli_error(e: StudyError) -> CliError {
    match e {
        StudyError::Input(e) => CliError::input(e),
        StudyError::Io(e) => CliError::runtime(e),
    }
}

/// Run the command.
pub fn run(args: StudyArgs, threads: usize) -> Result<(), CliError> {
    if let Some(StudyAction::Collect { dir }) = args.action {
        let files = crate::study::collect(&dir, threads).map_err(cli_error)?;
        tracing::info!("wrote {} files to {}", files.len(), dir.display());
        return Ok(());
    }
    let (Some(study), Some(out)) = (args.study, args.out) else {
        return Err(CliError::input("study: give STUDY.ron and --out DIR"));
    };
    let shard = match args.shard.as_deref() {
        Some(s) => s.parse::<Shard>().map_err(CliError::input)?,
        None => Shard::default(),
    };
    let prepared = crate::study::prepare(&study).map_err(cli_error)?;
    super::check_out_dir(&out)?;
    let progress = crate::sim::Progress::new(progress::TerminalProgress::new());
    let report =
        crate::study::run(&prepared, &out, shard, threads, &progress).map_err(cli_error)?;
    tracing::info!(
        "{}: ran {}, skipped {} finished",
        out.display(),
        report.ran.len(),
        report.skipped.len()
    );
    if !report.collected {
        tracing::info!(
            "{} variants of other shards are not finished yet; then run `deep-trails study collect {}`",
            report.unfinished.len(),
            out.display()
        );
    }
    Ok(())
}
