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
/// rayon pool's threads and the calling thread; the calling thread passes each chunk, in
/// chunk order, to `consume(first, items)` once it is filled.
///
/// `out` ends as a serial `fill` of every chunk would leave it, and `consume` sees the chunks
/// in the same order with the same contents, whatever the thread count: which thread fills a
/// chunk never matters as long as `fill` writes only its own items (it gets no other).
/// Populations of one chunk run on the calling thread alone.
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
        if c >= chunks.len() {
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
        for _ in 0..rayon::current_num_threads() {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn consumes_every_chunk_once_in_order_with_the_filled_items() {
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut out = vec![0u64; 10_007];
                let mut seen = Vec::new();
                fill_then_consume_in_order(
                    &mut out,
                    64,
                    |first, items| {
                        for (k, x) in items.iter_mut().enumerate() {
                            *x = ((first + k) as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
                        }
                    },
                    |first, items| {
                        seen.push((
                            first,
                            items.len(),
                            items.iter().fold(0u64, |a, x| a.wrapping_add(*x)),
                        ));
                    },
                );
                for (i, x) in out.iter().enumerate() {
                    assert_eq!(*x, (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
                }
                let firsts: Vec<usize> = seen.iter().map(|s| s.0).collect();
                let expect: Vec<usize> = (0..out.len()).step_by(64).collect();
                assert_eq!(firsts, expect, "{threads} threads");
                assert_eq!(seen.iter().map(|s| s.1).sum::<usize>(), out.len());
                for &(first, len, sum) in &seen {
                    let direct = out[first..first + len]
                        .iter()
                        .fold(0u64, |a, x| a.wrapping_add(*x));
                    assert_eq!(sum, direct);
                }
            });
        }
    }

    #[test]
    fn a_panicking_fill_reaches_the_caller() {
        let mut out = vec![0u8; 1000];
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            fill_then_consume_in_order(
                &mut out,
                10,
                |first, _| assert!(first != 500, "fill failed"),
                |_, _| {},
            );
        }));
        assert!(r.is_err());
    }
}
