//! Tests of `trails::deposit` (`Deposit(...)`).

use deep_trails::trails::deposit::{SKIP, deposit};

/// Against adding one entry at a time: one bucketing chunk (700 entries) and many (50 000
/// entries, every 7th skipped), on a field of 1000 voxels (repeats on every voxel).
#[test]
fn bucketed_deposit_equals_the_plain_loop() {
    let n = 1000;
    let mut r = deep_trails::sim::StreamRng::new(9, 0, 0);
    for len in [700, 50_000] {
        let voxels: Vec<u32> = (0..len)
            .map(|k| {
                let v = (r.next_u64() % n as u64) as u32;
                if len > 700 && k % 7 == 3 { SKIP } else { v }
            })
            .collect();
        let mut a: Vec<f32> = (0..n).map(|i| i as f32 * 0.37).collect();
        let mut b = a.clone();
        for &v in voxels.iter().filter(|&&v| v != SKIP) {
            a[v as usize] += 5.0;
        }
        deposit(&mut b, &voxels, &mut Vec::new(), 5.0);
        assert_eq!(a, b, "{len} entries");
    }
}
