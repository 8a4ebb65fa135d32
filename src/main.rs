//! The `deep-trails` binary: see [`deep_trails::cli`].

fn main() -> std::process::ExitCode {
    std::process::ExitCode::from(deep_trails::cli::main())
}
