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

#[test]
fn moving_average_flattens_a_zigzag_to_its_midline_and_keeps_lines() {
    // Zigzag y = ±a about the midline y = 0, one point per half-period, dx apart. A centred
    // window of 2k + 1 points spans k whole periods plus one point, so its mean is exactly
    // ±a / (2k + 1) (the wave's mean 0 plus the one extra point), and x is unmoved because
    // the window is symmetric about each point.
    let (a, dx, window) = (0.01f32, 0.005f32, 25usize);
    let k = window / 2;
    let zig: Vec<Vec3> = (0..200)
        .map(|i| Vec3::new(i as f32 * dx, if i % 2 == 0 { a } else { -a }, 0.3))
        .collect();
    let s = moving_average(&zig, window);
    assert_eq!(s.len(), zig.len());
    assert_eq!(s[0], zig[0]);
    assert_eq!(s[199], zig[199]);
    let bound = a / (2 * k + 1) as f32 + 1e-7;
    for (i, (p, q)) in s.iter().zip(&zig).enumerate() {
        // Near the ends the window shrinks to half-width j = min(k, i, n-1-i): |y| = a/(2j+1).
        let j = k.min(i).min(199 - i);
        assert!(
            (p.y.abs() - a / (2 * j + 1) as f32).abs() < 1e-7,
            "point {i}: y {}",
            p.y
        );
        assert!(
            (p.x - q.x).abs() < 1e-6 && (p.z - 0.3).abs() < 1e-6,
            "point {i}: {p}"
        );
        if j == k {
            assert!(p.y.abs() <= bound, "point {i}: y {} > {bound}", p.y);
        }
    }
    // Collinear points, unevenly spaced and with repeats: they stay on their line, and
    // equally spaced ones do not move.
    let (o, d) = (Vec3::new(1.0, -2.0, 0.5), Vec3::new(0.6, 0.0, 0.8));
    let ts = [0.0f32, 0.1, 0.1, 0.35, 0.4, 0.9, 1.0, 1.7, 1.75, 2.0, 2.6];
    let line: Vec<Vec3> = ts.iter().map(|&t| o + d * t).collect();
    for p in moving_average(&line, 5) {
        let t = (p - o).dot(d);
        assert!((p - (o + d * t)).length() < 1e-5, "{p} off the line");
    }
    let even: Vec<Vec3> = (0..30).map(|i| o + d * (0.1 * i as f32)).collect();
    for (p, q) in moving_average(&even, 7).iter().zip(&even) {
        assert!(p.distance(*q) < 1e-5, "{p} moved from {q}");
    }
    // Window 0 and 1 are off.
    assert_eq!(moving_average(&zig, 0), zig);
    assert_eq!(moving_average(&zig, 1), zig);
}

/// The `Trajectories` spawner on one straight OBJ line of points x = 0, 1, ..., 9 m (with the
/// point x = 5 m recorded three times), returning the loaded curves' x range and sample count.
fn trimmed(trim: &str) -> Result<(f32, f32, usize), String> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("line.obj");
    let mut xs: Vec<f32> = (0..10).map(|k| k as f32).collect();
    xs.splice(5..5, [5.0, 5.0]);
    let line: Vec<Vec3> = xs.iter().map(|&x| Vec3::new(x, 0.0, 0.0)).collect();
    std::fs::write(&path, crate::support::surfaces::polylines_obj(&[line])).unwrap();
    let scene = format!(
        r#"Scene(name: "t", seed: 1, stages: [Stage(name: "planes",
            spawn: [Trajectories(source: Obj("{}"), spacing: 0.5, smoothing: 3, {trim}), Planes(count: 4)],
            run: Until(max_steps: 1), systems: [PlaneIntegrate(), PlaneCloud()])])"#,
        path.display()
    );
    let mut sim =
        deep_trails::sim::Simulation::from_scene_str(&scene).map_err(|e| e.to_string())?;
    sim.run(|_, _, _| {}).map_err(|e| e.to_string())?;
    let tr = sim.world().resource::<Trajectories>();
    let (lo, hi) = tr.bounds();
    Ok((lo.x, hi.x, tr.samples().len()))
}

#[test]
fn trimming_drops_the_first_and_last_recorded_points() {
    // 12 points; dropping 3 at the start and 2 at the end keeps x = 3 ..= 7 m (the repeats of
    // x = 5 m included), 4 m resampled at 0.5 m: 8 segments, 9 samples.
    assert_eq!(trimmed("trim_start: 3, trim_end: 2"), Ok((3.0, 7.0, 9)));
    assert_eq!(trimmed("trim_start: 0"), Ok((0.0, 9.0, 19)));
    // Trimming everything leaves no curve: an error, not an empty stage.
    let e = trimmed("trim_start: 8, trim_end: 4").unwrap_err();
    assert!(e.contains("no polyline has a positive length"), "{e}");
}
