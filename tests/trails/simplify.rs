//! Tests of `trails::network::simplify` (polyline simplification and length).

use glam::DVec3;

use deep_trails::trails::network::simplify::*;

/// A digital line from the origin to `end`: voxel centres stepping with a 26-connected
/// Bresenham-like walk (round the exact line at each step of the major axis).
fn digital_line(end: DVec3) -> Vec<DVec3> {
    let steps = end.abs().max_element().round() as usize;
    (0..=steps)
        .map(|s| (end * (s as f64 / steps as f64)).round())
        .collect()
}

#[test]
fn oblique_digital_lines_measure_their_true_length() {
    // A line at 22.5 degrees: voxel-step weights read 1.082 of the truth;
    // the simplified polyline must be within 1 %.
    for end in [
        DVec3::new(60.0, 60.0 * (22.5f64).to_radians().tan(), 0.0),
        DVec3::new(50.0, 31.0, 17.0),
        DVec3::new(40.0, 40.0, 40.0),
    ] {
        let line = digital_line(end);
        let simplified = douglas_peucker(&line, 1.0);
        let truth = line[0].distance(*line.last().unwrap());
        let measured = polyline_length(&simplified);
        assert!(
            (measured / truth - 1.0).abs() < 0.01,
            "{end}: {measured} vs {truth}"
        );
    }
}

#[test]
fn smoothing_keeps_lines_and_ends_and_damps_zigzag() {
    let line: Vec<DVec3> = (0..10)
        .map(|i| DVec3::new(i as f64, 2.0 * i as f64, 1.0))
        .collect();
    let s = smooth(&line, 3);
    for (a, b) in s.iter().zip(&line) {
        assert!(a.distance(*b) < 1e-12);
    }
    let zigzag: Vec<DVec3> = (0..40)
        .map(|i| DVec3::new(i as f64, (i % 2) as f64, 0.0))
        .collect();
    let m = Measure {
        tolerance: 1.0,
        smoothing: 3,
    };
    assert!(
        (m.length(&zigzag) - 39.0).abs() < 0.05,
        "{}",
        m.length(&zigzag)
    );
}

#[test]
fn corners_are_kept() {
    let pts = [
        DVec3::ZERO,
        DVec3::new(5.0, 0.1, 0.0),
        DVec3::new(10.0, 0.0, 0.0),
        DVec3::new(10.0, 5.0, 0.0),
        DVec3::new(10.0, 10.0, 0.0),
    ];
    let s = douglas_peucker(&pts, 1.0);
    assert_eq!(s, vec![pts[0], pts[2], pts[4]]);
    assert!((polyline_length(&s) - 20.0).abs() < 1e-12);
}
