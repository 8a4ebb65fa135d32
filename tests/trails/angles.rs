//! Tests of `trails::network::angles` (angles between the branches at a junction).

use glam::DVec3;

use deep_trails::trails::network::angles::*;

#[test]
fn a_tilted_y_and_a_cross_have_their_angles() {
    let q = glam::DQuat::from_axis_angle(DVec3::new(0.3, -1.0, 2.0).normalize(), 1.2);
    let y: Vec<DVec3> = [0.0f64, 100.0, 230.0]
        .iter()
        .map(|a| q * DVec3::new(a.to_radians().cos(), a.to_radians().sin(), 0.0))
        .collect();
    let angles = junction_angles(&y);
    let mut sorted = angles.clone();
    sorted.sort_by(f64::total_cmp);
    for (got, want) in sorted.iter().zip([100.0, 130.0, 130.0]) {
        assert!((got - want).abs() < 1e-9, "{angles:?}");
    }
    let x: Vec<DVec3> = [0.0f64, 180.0, 90.0, 270.0]
        .iter()
        .map(|a| q * DVec3::new(a.to_radians().cos(), a.to_radians().sin(), 0.0))
        .collect();
    for a in junction_angles(&x) {
        assert!(
            (a - 90.0).abs() < 1e-9,
            "adjacent, not opposite, branches: {a}"
        );
    }
}

#[test]
fn direction_fit_ignores_a_bend_at_the_junction() {
    // A branch that leaves the junction sideways for 2 voxels, then runs along +x.
    let mut pts = vec![
        DVec3::ZERO,
        DVec3::new(0.5, 1.0, 0.0),
        DVec3::new(1.0, 1.5, 0.0),
    ];
    for i in 2..20 {
        pts.push(DVec3::new(i as f64, 1.5, 0.0));
    }
    let d = branch_direction(&pts, [2.0, 10.0]);
    assert!(d.dot(DVec3::X) > 0.9999, "{d}");
}
