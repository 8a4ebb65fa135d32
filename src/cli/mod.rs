//! The `deep-trails` command line: a thin layer over the library. Every command works
//! headlessly from files; progress bars are drawn here only, on terminals.
//!
//! Each sub-command lives in its own file and returns a [`CliError`] whose exit code is 2 for
//! bad input (nothing was written) and 1 for a failure while working.

pub mod fe;
pub mod list_systems;
pub mod logging;
pub mod mesh;
pub mod progress;
pub mod run;
pub mod study;
pub mod validate;

use clap::{Parser, Subcommand};

/// Deep Trails: stigmergic trails, agent planes, shell meshes and explicit shell FE from one scene file.
#[derive(Debug, Parser)]
#[command(name = "deep-trails", version, about, long_about = None)]
pub struct Cli {
    /// More log output (-v info, -vv debug, -vvv trace); logs go to stderr.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    pub verbose: u8,
    /// Quiet: no progress bars and no log output except errors.
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// Worker threads for parallel kernels (default: `RAYON_NUM_THREADS` when set, else all
    /// cores). Results do not depend on it.
    #[arg(long, global = true, value_name = "N")]
    pub threads: Option<usize>,
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// Sub-commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run all stages of a scene and write its outputs and summary.json.
    Run(run::RunArgs),
    /// Parse and build a scene (schedules included) without stepping it.
    Validate(validate::ValidateArgs),
    /// Print the registry: every system and spawner, its phase, parameters, units and defaults.
    ListSystems,
    /// Reconstruct a surface mesh from an oriented point cloud (ball pivoting, cleaning, quads).
    Mesh(mesh::MeshArgs),
    /// Run an LS-DYNA keyword deck (the supported subset) with the explicit shell solver.
    Fe(fe::FeArgs),
    /// Run a design study (cue layouts of a base scene, ranked), or `study collect DIR`.
    Study(study::StudyArgs),
}

/// A command failure with its process exit code.
#[derive(Debug)]
pub struct CliError {
    /// 2: bad input (nothing written); 1: failure while working.
    pub code: u8,
    /// The full message, possibly multi-line, printed to stderr.
    pub message: String,
}

impl CliError {
    /// Bad input: exit code 2.
    pub fn input(message: impl std::fmt::Display) -> Self {
        Self {
            code: 2,
            message: message.to_string(),
        }
    }
    /// Failure while working: exit code 1.
    pub fn runtime(message: impl std::fmt::Display) -> Self {
        Self {
            code: 1,
            message: message.to_string(),
        }
    }
}

impl From<crate::io::WriteError> for CliError {
    fn from(e: crate::io::WriteError) -> Self {
        Self::runtime(e)
    }
}

/// Most worker threads [`init_threads`] starts: beyond a few per core they only cost memory
/// (a stack each) and start-up time, and tens of thousands exhaust the process's memory maps.
pub const MAX_THREADS: usize = 1024;

/// Configure the global thread pool used by all parallel kernels.
pub fn init_threads(threads: Option<usize>) -> Result<usize, CliError> {
    let source = if threads.is_some() {
        "--threads"
    } else {
        "RAYON_NUM_THREADS"
    };
    let n = match threads {
        Some(0) => return Err(CliError::input("--threads must be at least 1")),
        Some(n) => n,
        None => match std::env::var("RAYON_NUM_THREADS") {
            Ok(v) => match v.trim().parse::<usize>() {
                Ok(n) if n > 0 => n,
                _ => {
                    return Err(CliError::input(format!(
                        "RAYON_NUM_THREADS={v}: expected a whole number of threads, at least 1"
                    )));
                }
            },
            Err(_) => std::thread::available_parallelism().map_or(1, |n| n.get()),
        },
    };
    if n > MAX_THREADS {
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        return Err(CliError::input(format!(
            "{source} {n}: expected at most {MAX_THREADS} worker threads (this machine has {cores} cores; results never depend on the count)"
        )));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build_global()
        .map_err(|e| CliError::runtime(format!("cannot start {n} threads: {e}")))?;
    Ok(n)
}

/// Parse arguments and run; returns the process exit code.
pub fn main() -> u8 {
    let cli = Cli::parse();
    progress::set_quiet(cli.quiet);
    logging::init(cli.verbose, cli.quiet);
    let threads = match init_threads(cli.threads) {
        Ok(n) => n,
        Err(e) => return report(e),
    };
    let result = match cli.command {
        Command::Run(args) => run::run(args, threads),
        Command::Validate(args) => validate::run(args),
        Command::ListSystems => list_systems::run(),
        Command::Mesh(args) => mesh::run(args),
        Command::Fe(args) => fe::run(args, threads),
        Command::Study(args) => study::run(args, threads),
    };
    match result {
        Ok(()) => 0,
        Err(e) => report(e),
    }
}

/// Refuse, before the job runs, an output folder `out` that cannot take the outputs (the
/// commands read and check their inputs first, which is quick, so a bad input is named before a
/// bad folder): it is a file, it lies inside a file, or its nearest existing folder is not writable (tried by
/// creating and removing a probe file there, which works for root as the system decides it).
/// Nothing is left behind.
pub fn check_out_dir(out: &std::path::Path) -> Result<(), CliError> {
    check_folder("--out", out, out)
}

/// The check of [`check_out_dir`] for a file that a command writes at the end (`flag` names
/// its option, `--png` say): made before any work, so that a path that cannot be written fails
/// at once with exit 2 instead of after the work, beside the outputs already written.
pub fn check_out_file(flag: &str, file: &std::path::Path) -> Result<(), CliError> {
    if file.is_dir() {
        return Err(CliError::input(format!(
            "{flag} {}: is a folder; expected the path of a file to write",
            file.display()
        )));
    }
    let folder = file
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    check_folder(flag, file, folder)
}

/// `folder` (the path `shown` given with `flag`, or the folder of that file) is a folder, or
/// can be made, in a folder that can be written.
fn check_folder(
    flag: &str,
    shown: &std::path::Path,
    folder: &std::path::Path,
) -> Result<(), CliError> {
    let dir_itself = shown == folder;
    let shown = shown.display();
    if folder.exists() && !folder.is_dir() {
        return Err(CliError::input(if dir_itself {
            format!(
                "{flag} {shown}: exists and is a file; expected a folder (or a path where one can be made)"
            )
        } else {
            format!(
                "{flag} {shown}: {} is a file, so no file can be written inside it; expected a folder",
                folder.display()
            )
        }));
    }
    // the nearest folder that exists: the outputs (and any missing folders) go there
    let mut dir = folder;
    while !dir.exists() {
        match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => dir = p,
            _ => {
                dir = std::path::Path::new(".");
                break;
            }
        }
    }
    if !dir.is_dir() {
        return Err(CliError::input(format!(
            "{flag} {shown}: {} is a file, so no folder can be made inside it; expected a folder",
            dir.display()
        )));
    }
    let probe = dir.join(format!(".deep-trails-write-probe-{}", std::process::id()));
    match std::fs::File::create_new(&probe) {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(CliError::input(format!(
            "{flag} {shown}: cannot write in {} ({e}); expected a writable folder",
            dir.display()
        ))),
    }
}

/// Print command output on stdout.
pub fn print(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().write_all(text.as_bytes());
}

fn report(e: CliError) -> u8 {
    #[expect(clippy::print_stderr, reason = "the CLI reports errors on stderr")]
    {
        eprintln!("error: {}", e.message);
    }
    e.code
}
