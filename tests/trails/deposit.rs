//! Tests of `trails::deposit` (`Deposit(...)`).

#[test]
fn bucketed_deposit_equals_the_plain_loop() {
    let n = 1000;
    let mut r = deep_trails::sim::StreamRng::new(9, 0, 0);
    let voxels: Vec<u32> = (0..700).map(|_| (r.next_u64() % n as u64) as u32).collect();
    let mut a: Vec<f32> = (0..n).map(|i| i as f32 * 0.37).collect();
    let mut b = a.clone();
    for &v in &voxels {
        a[v as usize] += 5.0;
    }
    deep_trails::trails::deposit::deposit(&mut b, &voxels, &mut Vec::new(), 5.0);
    assert_eq!(a, b);
}
