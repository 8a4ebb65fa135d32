//! A parallel fill with a serial consumer that follows it chunk by chunk, in order.
//!
//! Why by hand: rayon's parallel iterators end each pass with a join, so a serial pass over
//! their output (the motor's occupancy probes, which must run in one fixed order) can only
//! start when the whole parallel pass is done, and one core idles through it. Here the calling
//! thread consumes chunk `c` as soon as it is filled while the pool fills the chunks after it,
//! so the serial work hides behind the parallel work.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Fills `out` chunk by chunk (`chunk` items each, the last one shorter) with
/// `fill(first, items)`, where `first` is the index in `out` of the chunk's first item, on the
/// calling thread and the rayon pool's threads less one (so that as many threads work as the
/// pool has: `--threads 1` fills on the caller alone); the calling thread passes each chunk,
/// in chunk order, to `consume(first, items)` once it is filled.
///
/// `out` ends as a serial `fill` of every chunk would leave it, and `consume` sees the chunks
/// in the same order with the same contents, whatever the thread count: which thread fills a
/// chunk never matters as long as `fill` writes only its own items (it gets no other).
/// Inputs of at most one chunk run on the calling thread alone.
pub fn fill_then_consume_in_order<T: Send>(
    out: &mut [T],
    chunk: usize,
    fill: impl Fn(usize, &mut [T]) + Sync,
    mut consume: impl FnMut(usize, &[T]),
) {
    let chunk = chunk.max(1);
    if out.len() <= chunk {
        fill(0, out);
        consume(0, out);
        return;
    }
    let chunks: Vec<Mutex<&mut [T]>> = out.chunks_mut(chunk).map(Mutex::new).collect();
    let filled: Vec<AtomicBool> = chunks.iter().map(|_| AtomicBool::new(false)).collect();
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    // Claims the next unfilled chunk and fills it; false once every chunk is claimed.
    let work = || {
        let c = next.fetch_add(1, Ordering::Relaxed);
        if c >= chunks.len() || failed.load(Ordering::Relaxed) {
            return false;
        }
        let guard = FailFlag(&failed);
        let mut items = chunks[c].lock().unwrap_or_else(|e| e.into_inner());
        fill(c * chunk, &mut items);
        drop(items);
        std::mem::forget(guard);
        filled[c].store(true, Ordering::Release);
        true
    };
    rayon::in_place_scope(|s| {
        for _ in 1..rayon::current_num_threads() {
            s.spawn(|_| while work() {});
        }
        for (c, items) in chunks.iter().enumerate() {
            let mut spins = 0u32;
            while !filled[c].load(Ordering::Acquire) {
                if failed.load(Ordering::Relaxed) {
                    // A fill panicked; the scope re-raises it when it ends.
                    return;
                }
                if !work() {
                    // Every chunk is claimed and this one is still being filled.
                    spins += 1;
                    if spins < 64 {
                        std::hint::spin_loop();
                    } else {
                        std::thread::yield_now();
                    }
                }
            }
            let items = items.lock().unwrap_or_else(|e| e.into_inner());
            consume(c * chunk, &items);
        }
    });
}

/// Raises its flag when dropped, i.e. when a fill unwinds (it is forgotten on success).
struct FailFlag<'a>(&'a AtomicBool);

impl Drop for FailFlag<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}
