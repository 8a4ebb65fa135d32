//! Tests of `sim::rng` (counter-based random streams keyed by (seed, stable id, step)).

use deep_trails::sim::rng::*;

#[test]
fn streams_are_reproducible_and_distinct() {
    let a: Vec<u64> = (0..4)
        .map(|_| 0)
        .scan(StreamRng::new(1, 2, 3), |r, _| Some(r.next_u64()))
        .collect();
    let b: Vec<u64> = (0..4)
        .map(|_| 0)
        .scan(StreamRng::new(1, 2, 3), |r, _| Some(r.next_u64()))
        .collect();
    let c: Vec<u64> = (0..4)
        .map(|_| 0)
        .scan(StreamRng::new(1, 3, 3), |r, _| Some(r.next_u64()))
        .collect();
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn uniform_mean_and_unit_vectors() {
    let mut r = StreamRng::new(7, 0, 0);
    let n = 100_000;
    let mean: f64 = (0..n).map(|_| r.f64()).sum::<f64>() / n as f64;
    assert!((mean - 0.5).abs() < 0.01, "mean {mean}");
    let mut s = glam::Vec3::ZERO;
    for _ in 0..n {
        let v = r.unit_vec3();
        assert!((v.length() - 1.0).abs() < 1e-5);
        s += v;
    }
    assert!((s / n as f32).length() < 0.02);
}
