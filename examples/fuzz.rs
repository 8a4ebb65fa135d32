//! The long fuzz run: `cargo run --release --example fuzz -- N [SEED] [TARGET...]` feeds N
//! mutants (default 1 000 000) of the seed corpus in `tests/fuzz_corpus/` to each reader
//! (`scene` parser, keyword `deck`, `ply`, `obj`; all four unless named) and stops with exit
//! code 1 and the offending input on:
//! - a panic;
//! - a hang: an input still running after 2 s (a watchdog thread checks every 50 ms);
//! - an unbounded allocation: a single request over 256 MiB, or more than 256 MiB live at
//!   once for one input (a header claiming 10^12 vertices must be refused, not reserved). The
//!   allocator checks each request, so the process aborts at the request itself, before the
//!   system would try to grant it.
//!
//! Progress (counts and inputs/s) goes to stderr every 100 000 inputs; the totals of each
//! reader to stdout. The test suite runs a few thousand of each; this is the long run.
//! `fuzz --replay TARGET FILE` runs one input (to minimise one that failed): exit code 101 on
//! a panic, 1 on a guard, else 0.

#[path = "../tests/support/fuzz.rs"]
#[allow(dead_code, reason = "shared with the test binaries")]
mod fuzz;
#[path = "../tests/support/split_mix.rs"]
mod split_mix;

use std::alloc::{GlobalAlloc, Layout, System};
use std::io::Write;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

const MAX_TIME: Duration = Duration::from_secs(2);
const MAX_ALLOC: usize = 256 << 20;

/// The input being run (for the watchdog and the allocation guard to print).
static CURRENT: Mutex<Vec<u8>> = Mutex::new(Vec::new());
/// The reader being fuzzed, as an index into `NAMES`.
static TARGET: AtomicUsize = AtomicUsize::new(0);
const NAMES: [&str; 4] = ["scene", "deck", "ply", "obj"];
/// Whether an input is running (the guards apply only then).
static RUNNING: AtomicBool = AtomicBool::new(false);
/// Which input is running (a sequence number, for the watchdog).
static SEQ: AtomicU64 = AtomicU64::new(0);
/// Bytes live now, live when this input started, and the peak above that for this input.
static LIVE: AtomicUsize = AtomicUsize::new(0);
static BASE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

/// Print why the run stops and the input, without allocating, and abort.
fn stop(why: &str, bytes: usize) -> ! {
    let mut e = std::io::stderr().lock();
    let name = NAMES[TARGET.load(Ordering::Relaxed)];
    let _ = writeln!(e, "{name}: {why} ({bytes} bytes) on this input:");
    if let Ok(input) = CURRENT.try_lock() {
        let _ = e.write_all(&input);
    }
    let _ = e.write_all(b"\n");
    std::process::exit(1)
}

/// The system allocator with the per-input allocation guard.
struct Guarded;

impl Guarded {
    fn grow(size: usize) {
        if !RUNNING.load(Ordering::Relaxed) {
            LIVE.fetch_add(size, Ordering::Relaxed);
            return;
        }
        let live = LIVE.fetch_add(size, Ordering::Relaxed) + size;
        let over = live.saturating_sub(BASE.load(Ordering::Relaxed));
        PEAK.fetch_max(over, Ordering::Relaxed);
        if size > MAX_ALLOC {
            RUNNING.store(false, Ordering::Relaxed);
            stop("one allocation request over 256 MiB", size);
        }
        if over > MAX_ALLOC {
            RUNNING.store(false, Ordering::Relaxed);
            stop("over 256 MiB live for one input", over);
        }
    }
}

// SAFETY: forwards to the system allocator unchanged; only counts and checks request sizes.
unsafe impl GlobalAlloc for Guarded {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        Self::grow(layout.size());
        // SAFETY: same layout as asked.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        Self::grow(layout.size());
        // SAFETY: same layout as asked.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: the pointer came from `alloc` above with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        Self::grow(new_size);
        // SAFETY: forwarded unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOC: Guarded = Guarded;

/// A reader under test: whether it accepted the input.
type Target = Box<dyn FnMut(&[u8]) -> bool>;

/// The four readers, in the order of `NAMES`.
fn targets() -> Vec<(usize, Target)> {
    vec![
        (0, Box::new(fuzz::scene_target())),
        (1, Box::new(fuzz::deck_target())),
        (2, Box::new(fuzz::ply_target())),
        (3, Box::new(fuzz::obj_target())),
    ]
}

/// Stops the process when one input runs longer than `MAX_TIME`.
fn watchdog() {
    std::thread::spawn(|| {
        let mut seen = (u64::MAX, Instant::now());
        loop {
            std::thread::sleep(Duration::from_millis(50));
            let seq = SEQ.load(Ordering::Relaxed);
            if !RUNNING.load(Ordering::Relaxed) || seq != seen.0 {
                seen = (seq, Instant::now());
            } else if seen.1.elapsed() > MAX_TIME {
                let ms = seen.1.elapsed().as_millis() as usize;
                stop("an input still running after 2 s (ms)", ms);
            }
        }
    });
}

fn main() {
    let mut args = std::env::args().skip(1).peekable();
    if args.peek().map(String::as_str) == Some("--replay") {
        let (Some(name), Some(file)) = (args.nth(1), args.next()) else {
            panic!("--replay TARGET FILE");
        };
        let index = NAMES.iter().position(|n| *n == name).expect("TARGET");
        let mut target = targets().swap_remove(index).1;
        let input = std::fs::read(&file).expect("FILE");
        TARGET.store(index, Ordering::Relaxed);
        CURRENT.lock().unwrap().extend_from_slice(&input);
        watchdog();
        BASE.store(LIVE.load(Ordering::Relaxed), Ordering::Relaxed);
        RUNNING.store(true, Ordering::Relaxed);
        let ok = target(&input);
        RUNNING.store(false, Ordering::Relaxed);
        println!("{name}: {}", if ok { "accepted" } else { "rejected" });
        return;
    }
    let n: u64 = args
        .next()
        .map_or(1_000_000, |a| a.parse().expect("N: a count of inputs"));
    let seed: u64 = args
        .next()
        .map_or(1, |a| a.parse().expect("SEED: a whole number"));
    let chosen: Vec<String> = args.collect();
    for c in &chosen {
        assert!(NAMES.contains(&c.as_str()), "TARGET: one of {NAMES:?}");
    }
    watchdog();
    for (index, mut target) in targets() {
        let name = NAMES[index];
        if !chosen.is_empty() && !chosen.iter().any(|c| c == name) {
            continue;
        }
        TARGET.store(index, Ordering::Relaxed);
        let seeds = fuzz::corpus(name);
        let t0 = Instant::now();
        let mut slowest = Duration::ZERO;
        let mut done = 0u64;
        let mut peak = 0usize;
        let stats = fuzz::run(
            name,
            &seeds,
            n,
            seed,
            |input| {
                {
                    let mut c = CURRENT.lock().unwrap();
                    c.clear();
                    c.extend_from_slice(input);
                }
                PEAK.store(0, Ordering::Relaxed);
                BASE.store(LIVE.load(Ordering::Relaxed), Ordering::Relaxed);
                SEQ.fetch_add(1, Ordering::Relaxed);
                let t = Instant::now();
                RUNNING.store(true, Ordering::Relaxed);
                let ok = target(input);
                RUNNING.store(false, Ordering::Relaxed);
                slowest = slowest.max(t.elapsed());
                peak = peak.max(PEAK.load(Ordering::Relaxed));
                ok
            },
            |_| {
                done += 1;
                if done.is_multiple_of(100_000) {
                    let s = t0.elapsed().as_secs_f64();
                    eprintln!("{name}: {done} inputs, {:.0} inputs/s", done as f64 / s);
                }
            },
        );
        let secs = t0.elapsed().as_secs_f64();
        println!(
            "{name}: {} inputs ({} accepted, {} rejected), seed {seed}, in {secs:.1} s, {:.0} inputs/s; slowest {:.2} ms, most memory for one input {} KiB; no panic, hang or allocation over 256 MiB",
            stats.inputs,
            stats.accepted,
            stats.rejected,
            stats.inputs as f64 / secs,
            slowest.as_secs_f64() * 1e3,
            peak >> 10,
        );
    }
}
