//! The long fuzz run: `cargo run --release --example fuzz -- N [SEED]` feeds N mutants (default
//! 1 000 000) of the seed corpus in `tests/fuzz_corpus/` to each reader (scene parser, keyword
//! deck, PLY, OBJ) and fails on a panic, on an input that takes longer than 2 s, or on one
//! that allocates more than 256 MiB at once (a header claiming 10^12 vertices must be refused,
//! not reserved). The test suite runs a few thousand of each; this is the long run.

#[path = "../tests/support/fuzz.rs"]
#[allow(dead_code, reason = "shared with the test binaries")]
mod fuzz;
#[path = "../tests/support/split_mix.rs"]
mod split_mix;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Counts the largest single allocation request since the last reset.
struct Counting;

static LARGEST: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged; only records request sizes.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        // SAFETY: same layout as asked.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the pointer came from `alloc` above with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LARGEST.fetch_max(new_size, Ordering::Relaxed);
        // SAFETY: forwarded unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// A reader under test: whether it accepted the input.
type Target = Box<dyn FnMut(&[u8]) -> bool>;

const MAX_TIME: Duration = Duration::from_secs(2);
const MAX_ALLOC: usize = 256 << 20;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: u64 = args
        .next()
        .map_or(1_000_000, |a| a.parse().expect("N: a count of inputs"));
    let seed: u64 = args
        .next()
        .map_or(1, |a| a.parse().expect("SEED: a whole number"));
    let targets: Vec<(&str, Target)> = vec![
        ("scene", Box::new(fuzz::scene_target())),
        ("deck", Box::new(fuzz::deck_target())),
        ("ply", Box::new(fuzz::ply_target())),
        ("obj", Box::new(fuzz::obj_target())),
    ];
    let mut failed = false;
    for (name, mut target) in targets {
        let seeds = fuzz::corpus(name);
        let t0 = Instant::now();
        let mut slowest = Duration::ZERO;
        let mut largest = 0usize;
        let mut worst: Option<Vec<u8>> = None;
        let stats = fuzz::run(
            name,
            &seeds,
            n,
            seed,
            |input| {
                LARGEST.store(0, Ordering::Relaxed);
                let t = Instant::now();
                let ok = target(input);
                let dt = t.elapsed();
                let big = LARGEST.load(Ordering::Relaxed);
                slowest = slowest.max(dt);
                largest = largest.max(big);
                if (dt > MAX_TIME || big > MAX_ALLOC) && worst.is_none() {
                    worst = Some(input.to_vec());
                }
                ok
            },
            |_| {},
        );
        let secs = t0.elapsed().as_secs_f64();
        println!(
            "{name}: {} inputs ({} accepted, {} rejected) in {secs:.1} s, {:.0} inputs/s; slowest {:.2} ms, largest allocation {} KiB",
            stats.inputs,
            stats.accepted,
            stats.rejected,
            stats.inputs as f64 / secs,
            slowest.as_secs_f64() * 1e3,
            largest >> 10
        );
        if let Some(w) = worst {
            failed = true;
            println!(
                "{name}: an input over the time or allocation bound:\n{}",
                String::from_utf8_lossy(&w)
            );
        }
    }
    if failed {
        std::process::exit(1);
    }
}
