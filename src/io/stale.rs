//! Files of an earlier run in an output folder that the new run does not write.
//!
//! A run's `summary.json` lists the files it wrote (`files`). Before a new run writes into
//! the same folder, [`scan`] sorts every other file there into two lists:
//! - `removed`: files the previous `summary.json` claims as its own outputs; they were made
//!   by this program, so they are deleted ([`remove`]) after the new files are written, and a
//!   stale `fe/` from an earlier scene does not sit beside the new results;
//! - `stale`: files nobody claims (user files, or outputs of a version whose summary had no
//!   `files` list); they are left untouched and listed in the new summary as `stale_files`.
//!
//! Both lists hold paths relative to the folder with `/` separators, sorted.

use std::path::Path;

/// The outcome of [`scan`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Stale {
    /// Files of the previous run, not written again: deleted.
    pub removed: Vec<String>,
    /// Unclaimed files not written by this run: kept, listed.
    pub stale: Vec<String>,
}

/// Every file under `dir`, relative with `/` separators, sorted; empty when `dir` is missing.
fn walk(dir: &Path) -> Vec<String> {
    fn go(root: &Path, dir: &Path, out: &mut Vec<String>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                go(root, &p, out);
            } else if let Ok(rel) = p.strip_prefix(root) {
                let parts: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                out.push(parts.join("/"));
            }
        }
    }
    let mut out = Vec::new();
    go(dir, dir, &mut out);
    out.sort();
    out
}

/// Sort the files already in `dir` that are not in `written` (see the module docs).
pub fn scan(dir: &Path, written: &[&str]) -> Stale {
    let claimed: Vec<String> = std::fs::read(dir.join("summary.json"))
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .and_then(|v| {
            v.get("files")?.as_array().map(|a| {
                a.iter()
                    .filter_map(|f| f.as_str().map(str::to_string))
                    .collect()
            })
        })
        .unwrap_or_default();
    let mut s = Stale::default();
    for f in walk(dir) {
        if f == "summary.json" || written.contains(&f.as_str()) {
            continue;
        }
        if claimed.contains(&f) {
            s.removed.push(f);
        } else {
            s.stale.push(f);
        }
    }
    s
}

/// Delete the `removed` files of `stale` under `dir` (a file already gone is fine).
pub fn remove(dir: &Path, stale: &Stale) -> std::io::Result<()> {
    for f in &stale.removed {
        match std::fs::remove_file(dir.join(f)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
            _ => {}
        }
    }
    Ok(())
}
