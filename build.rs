//! Build script: records the git commit the crate is built from, when known, as the
//! `DEEP_TRAILS_GIT_COMMIT` compile-time variable (absent outside a git checkout or without
//! `git`; the build never fails for it).

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let o = Command::new("git").args(args).output().ok()?;
    let s = String::from_utf8(o.stdout).ok()?.trim().to_string();
    (o.status.success() && !s.is_empty()).then_some(s)
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if let Some(commit) = git(&["rev-parse", "--short=12", "HEAD"]) {
        println!("cargo:rustc-env=DEEP_TRAILS_GIT_COMMIT={commit}");
    }
    // Run again when HEAD moves (a commit, a checkout); only existing files are named, since
    // cargo treats a missing one as always changed.
    if let Some(dir) = git(&["rev-parse", "--absolute-git-dir"]) {
        for f in ["HEAD", "logs/HEAD"] {
            let p = std::path::Path::new(&dir).join(f);
            if p.exists() {
                println!("cargo:rerun-if-changed={}", p.display());
            }
        }
    }
}
