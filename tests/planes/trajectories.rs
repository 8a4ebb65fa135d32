//! Tests of `planes::trajectories` (the [`Trajectories`] resource).

use glam::Vec3;

use deep_trails::planes::trajectories::*;
use std::f32::consts::TAU;

#[test]
fn resampling_gives_equal_steps_no_longer_than_spacing() {
    let line = vec![
        Vec3::ZERO,
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 1.05, 0.0),
    ];
    let pts = resample(&line, 0.1);
    assert_eq!(pts.len(), 22); // 2.05 / 0.1 -> 21 segments
    let arc = 2.05 / 21.0;
    for w in pts.windows(2) {
        // Chords equal the arc step except across the corner.
        assert!(w[0].distance(w[1]) <= arc + 1e-5);
    }
    assert!(pts[21].distance(Vec3::new(1.0, 1.05, 0.0)) < 1e-6);
}

#[test]
fn helix_frames_are_orthonormal_and_rotation_minimising() {
    // Helix of radius a and pitch 2πc: its RMF normal turns about the tangent with angular
    // rate -τ relative to the Frenet frame, i.e. the RMF has zero twist: d n/ds · b = 0.
    let (a, c) = (1.0f32, 0.3f32);
    let pts: Vec<Vec3> = (0..=400)
        .map(|k| {
            let s = k as f32 / 400.0 * TAU;
            Vec3::new(a * s.cos(), a * s.sin(), c * s)
        })
        .collect();
    let f = rotation_minimising_frames(&pts);
    for w in f.windows(2) {
        let s = &w[0];
        assert!((s.t.length() - 1.0).abs() < 1e-5 && (s.n.length() - 1.0).abs() < 1e-5);
        assert!(s.t.dot(s.n).abs() < 1e-5 && s.b.dot(s.t).abs() < 1e-5);
        let dn = w[1].n - w[0].n;
        let ds = w[0].p.distance(w[1].p);
        assert!(dn.dot(s.b).abs() / ds < 1e-2, "twist {}", dn.dot(s.b) / ds);
    }
}

#[test]
fn nearest_is_on_the_segment_not_the_sample() {
    let tr = Trajectories::from_polylines(
        &[
            vec![Vec3::ZERO, Vec3::new(1.0, 0.0, 0.0)],
            vec![Vec3::new(0.0, 0.3, 0.0), Vec3::new(1.0, 0.3, 0.0)],
        ],
        1.0,
    )
    .unwrap();
    // The nearest samples are 0.54 m away (segment ends); the first segment passes at 0.2 m.
    let q = Vec3::new(0.5, -0.2, 0.0);
    let hit = tr.nearest(q, &mut Vec::new()).unwrap();
    assert!((hit.distance - 0.2).abs() < 1e-6);
    assert!(hit.point.distance(Vec3::new(0.5, 0.0, 0.0)) < 1e-6);
    assert!((hit.frame.t.dot(Vec3::X).abs() - 1.0).abs() < 1e-6);
}
