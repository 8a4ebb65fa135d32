//! A seeded mutation fuzzer for the readers, on the stable toolchain: inputs are made from a
//! committed seed corpus (`tests/fuzz_corpus/<target>/`, files the reader accepts) by byte
//! flips, insertions, deletions, duplications, repeated lines, truncation, splices of two seeds
//! and tokens chosen to hit the readers' limits (huge counts, NaN, negative values, separators,
//! multi-byte characters), spliced in or replacing a whole word. Each
//! input runs under `catch_unwind`: a panic is a failure, reported with the input that caused
//! it. Inputs that once made a reader panic, minimised, live in
//! `tests/fuzz_corpus/found/<target>/`; every run feeds them first.
//!
//! The targets are the scene parser, the keyword-deck reader (with the model check the
//! solver runs before work) and the PLY and OBJ readers. `cargo run --release --example fuzz
//! -- N` runs N inputs of each and also checks time and allocation per input.

use super::split_mix::SplitMix;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Tokens spliced into inputs: numbers at the edge of their types, non-finite values,
/// separators, keywords.
const TOKENS: &[&str] = &[
    "0",
    "-1",
    "-700",
    "17.5",
    "1e308",
    "-1e308",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e-320",
    "4294967296",
    "18446744073709551616",
    "1000000000000",
    "99999999999999999999",
    ",",
    "(",
    ")",
    "[",
    "]",
    ":",
    "\"",
    "\n",
    "*",
    "$",
    "#",
    "\\",
    "/",
    "-",
    ".",
    "e",
    " ",
    "\0",
    "\u{feff}",
    "\t",
    "\r",
    "\r\n",
    "é",
    "€",
    "\u{1F600}",
    "\u{0301}",
    "Some(",
    "None",
    "true",
    "element vertex 1000000000000\n",
    "element face 1000000000000\n",
    "property list uint uint vertex_indices\n",
    "*NODE\n",
    "*ELEMENT_SHELL\n",
    "*END\n",
    "v 1 2 3\n",
    "f 1 2 3\n",
    "f -2147483648 1 2\n",
    "end_header\n",
];

/// Where the seeds of `target` live.
pub fn corpus_dir(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_corpus")
        .join(target)
}

/// The files of `dir`, sorted by file name (none when it does not exist).
fn files_of(dir: &Path) -> Vec<Vec<u8>> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut paths: Vec<PathBuf> = entries
        .map(|e| e.expect("corpus entry").path())
        .filter(|p| p.is_file())
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| std::fs::read(p).expect("corpus file"))
        .collect()
}

/// The seed inputs of `target`, sorted by file name.
pub fn corpus(target: &str) -> Vec<Vec<u8>> {
    let seeds = files_of(&corpus_dir(target));
    assert!(!seeds.is_empty(), "no seeds for {target}");
    seeds
}

/// The inputs that once made `target` panic, hang or over-allocate (minimised), sorted by
/// file name.
pub fn found(target: &str) -> Vec<Vec<u8>> {
    files_of(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/fuzz_corpus/found")
            .join(target),
    )
}

fn below(rng: &mut SplitMix, n: usize) -> usize {
    ((rng.unit() * n as f64) as usize).min(n.saturating_sub(1))
}

/// One mutant of a seed: 1 to 4 random edits, the input capped at 64 KiB.
pub fn mutate(seeds: &[Vec<u8>], rng: &mut SplitMix) -> Vec<u8> {
    let mut v = seeds[below(rng, seeds.len())].clone();
    let edits = 1 + below(rng, 4);
    for _ in 0..edits {
        let len = v.len();
        let at = below(rng, len + 1);
        match below(rng, 10) {
            0 if len > 0 => {
                let i = below(rng, len);
                v[i] ^= 1 << below(rng, 8);
            }
            1 => v.insert(at, (rng.unit() * 256.0) as u8),
            2 if len > 0 => {
                let n = 1 + below(rng, 16.min(len));
                let from = below(rng, len - n + 1);
                v.drain(from..from + n);
            }
            3 if len > 0 => {
                let n = 1 + below(rng, 64.min(len));
                let from = below(rng, len - n + 1);
                let piece = v[from..from + n].to_vec();
                v.splice(at..at, piece);
            }
            4 => v.truncate(at),
            5 => {
                let other = &seeds[below(rng, seeds.len())];
                let cut = below(rng, other.len() + 1);
                v.truncate(at);
                v.extend_from_slice(&other[cut..]);
            }
            6 | 7 => {
                // replace the whole word around `at` (a number, a name) with an edge-case token
                let t = TOKENS[below(rng, TOKENS.len())].as_bytes();
                let word = |b: &u8| b.is_ascii_alphanumeric() || b".+-_".contains(b);
                let start = v[..at].iter().rposition(|b| !word(b)).map_or(0, |p| p + 1);
                let end = v[at..]
                    .iter()
                    .position(|b| !word(b))
                    .map_or(len, |p| at + p);
                v.splice(start..end, t.iter().copied());
            }
            8 if len > 0 => {
                // repeat the line around `at` up to 64 times (more items than a count says)
                let start = v[..at]
                    .iter()
                    .rposition(|&b| b == b'\n')
                    .map_or(0, |p| p + 1);
                let end = v[at..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(len, |p| at + p + 1);
                let line = v[start..end].to_vec();
                for _ in 0..1 + below(rng, 64) {
                    v.splice(end..end, line.iter().copied());
                }
            }
            _ => {
                // replace a token-sized stretch with an edge-case token
                let t = TOKENS[below(rng, TOKENS.len())].as_bytes();
                let end = (at + below(rng, 8)).min(len);
                v.splice(at..end, t.iter().copied());
            }
        }
    }
    v.truncate(64 << 10);
    v
}

/// What a fuzz run did.
#[derive(Debug, Default, Clone, Copy)]
pub struct Stats {
    /// Inputs run.
    pub inputs: u64,
    /// Inputs the reader accepted.
    pub accepted: u64,
    /// Inputs it rejected with an error (the rest of `inputs`).
    pub rejected: u64,
}

/// Run the [`found`] inputs of `name` and then `n` mutants of `seeds` (seeded by `seed`)
/// through `target`, which returns whether the input was accepted. Panics, with the offending
/// input, if `target` panics. The counts are of the mutants.
pub fn run(
    name: &str,
    seeds: &[Vec<u8>],
    n: u64,
    seed: u64,
    mut target: impl FnMut(&[u8]) -> bool,
    mut each: impl FnMut(&[u8]),
) -> Stats {
    let mut rng = SplitMix(seed);
    let mut stats = Stats::default();
    for s in seeds {
        assert!(target(s), "{name}: a seed of the corpus is rejected");
    }
    let found = found(name);
    for i in 0..found.len() as u64 + n {
        let input = match found.get(i as usize) {
            Some(f) => f.clone(),
            None => mutate(seeds, &mut rng),
        };
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| target(&input)));
        let accepted = match r {
            Ok(ok) => ok,
            Err(_) => {
                let msg = format!(
                    "{name}: the reader panicked on this input ({} bytes):\n{}",
                    input.len(),
                    String::from_utf8_lossy(&input)
                );
                // printed before panicking: a caller may have silenced the panic hook
                eprintln!("{msg}");
                panic!("{msg}")
            }
        };
        if (i as usize) < found.len() {
            continue;
        }
        if accepted {
            stats.accepted += 1;
        } else {
            stats.rejected += 1;
        }
        each(&input);
        stats.inputs += 1;
    }
    stats
}

/// The suite's short run of `name` (its found inputs, then 3 000 mutants of its corpus at seed
/// 14): no panic, and mutants that reach the error paths.
pub fn short_run(name: &str, target: impl FnMut(&[u8]) -> bool) -> Stats {
    let s = run(name, &corpus(name), 3000, 14, target, |_| {});
    assert_eq!(s.inputs, 3000);
    assert!(
        s.rejected > 0,
        "{name}: mutants must reach the error paths: {s:?}"
    );
    s
}

/// The scene-parser target: parse (schema, registry lookups, parameter checks) with a
/// 64 MiB memory budget.
pub fn scene_target() -> impl FnMut(&[u8]) -> bool {
    let registry = deep_trails::sim::Simulation::builder().registry().shared();
    move |bytes: &[u8]| {
        let Ok(text) = std::str::from_utf8(bytes) else {
            return false;
        };
        deep_trails::scene::parse_scene(text, "fuzz.ron", Arc::clone(&registry), 64 << 20).is_ok()
    }
}

/// The deck target: read the deck, then the model check the solver runs before any work.
pub fn deck_target() -> impl FnMut(&[u8]) -> bool {
    use deep_trails::fe::deck::{Unsupported, read_deck};
    |bytes: &[u8]| {
        let Ok(text) = std::str::from_utf8(bytes) else {
            return false;
        };
        read_deck("fuzz.k", text, Unsupported::Error).is_ok_and(|d| d.model.validate().is_ok())
    }
}

/// The PLY target.
pub fn ply_target() -> impl FnMut(&[u8]) -> bool {
    |bytes: &[u8]| deep_trails::io::ply::parse_ply(Path::new("fuzz.ply"), bytes).is_ok()
}

/// The OBJ target.
pub fn obj_target() -> impl FnMut(&[u8]) -> bool {
    |bytes: &[u8]| deep_trails::io::obj_read::parse_obj(bytes, Path::new("fuzz.obj")).is_ok()
}
