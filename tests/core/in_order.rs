//! The in-order pipeline: every chunk filled once, consumed once in chunk order with its
//! filled items, on 1, 2 and 3 threads; a panicking fill reaches the caller instead of leaving
//! the consumer waiting.

use deep_trails::sim::in_order::fill_then_consume_in_order;

#[test]
fn consumes_every_chunk_once_in_order_with_the_filled_items() {
    // `None`: called from the test's own thread, outside any pool (as the engine's systems
    // run), with the global pool behind it
    for threads in [None, Some(1), Some(2), Some(3)] {
        let run = |f: &(dyn Fn() + Sync)| match threads {
            None => f(),
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap()
                .install(f),
        };
        run(&|| {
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
            assert_eq!(firsts, expect, "{threads:?} threads");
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
