//! Tests of `render::ticks` ("Nice" axis ticks and their labels).

use deep_trails::render::ticks::*;

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
}

// Expected values worked by hand from Heckbert's procedure.
#[test]
fn unit_range_five_ticks_steps_by_0_2() {
    // range = nice(1, false) = 1; step = nice(1/4 = 0.25, true) = 0.2 (f = 2.5 < 3).
    let t = nice_ticks(0.0, 1.0, 5);
    assert!((t.step - 0.2).abs() < 1e-12);
    assert!(close(&t.values, &[0.0, 0.2, 0.4, 0.6, 0.8, 1.0]));
    assert_eq!(t.decimals, 1);
}

#[test]
fn ragged_range_is_widened_to_multiples() {
    // [-3.7, 12.2]: range = nice(15.9, false) = 20; step = nice(20/4 = 5, true) = 5;
    // lo = floor(-0.74)*5 = -5, hi = ceil(2.44)*5 = 15.
    let t = nice_ticks(-3.7, 12.2, 5);
    assert!((t.step - 5.0).abs() < 1e-12);
    assert!(close(&t.values, &[-5.0, 0.0, 5.0, 10.0, 15.0]));
    assert_eq!(t.decimals, 0);
}

#[test]
fn small_and_large_ranges() {
    // [0.0013, 0.0042], 6 ticks: range = nice(0.0029, false) = 0.005; step =
    // nice(0.001, true) = 0.001; ticks 0.001 .. 0.005.
    let t = nice_ticks(0.0013, 0.0042, 6);
    assert!((t.step - 0.001).abs() < 1e-15);
    assert!(close(&t.values, &[0.001, 0.002, 0.003, 0.004, 0.005]));
    assert_eq!(t.decimals, 3);
    // [0, 9.81e4], 5 ticks: range = 1e5; step = nice(2.5e4, true) = 2e4; 0 .. 1e5.
    let t = nice_ticks(0.0, 9.81e4, 5);
    assert!((t.step - 2e4).abs() < 1e-6);
    assert_eq!(t.values.len(), 6);
    assert!((t.hi - 1e5).abs() < 1e-6);
}

#[test]
fn degenerate_and_bad_ranges() {
    // min == max == 3: widened to [2, 4]; range 2, step nice(0.5) = 0.5.
    let t = nice_ticks(3.0, 3.0, 5);
    assert!(t.lo <= 2.0 && t.hi >= 4.0);
    let t = nice_ticks(f64::NAN, 1.0, 5);
    assert!(close(&t.values, &[0.0, 0.2, 0.4, 0.6, 0.8, 1.0]));
    let t = nice_ticks(1.0, 0.0, 5);
    assert!(close(&t.values, &[0.0, 0.2, 0.4, 0.6, 0.8, 1.0]));
}

#[test]
fn labels() {
    assert_eq!(format_tick(0.4, 1), "0.4");
    assert_eq!(format_tick(-5.0, 0), "-5");
    assert_eq!(format_tick(0.0, 3), "0");
    assert_eq!(format_tick(2e5, 0), "2e5");
    assert_eq!(format_tick(2.5e-5, 6), "2.5e-5");
}
