//! Tests of `mesh::ball_pivot::ball` (ball geometry).

use glam::DVec3;

use deep_trails::mesh::ball_pivot::ball::*;

#[test]
fn circumcentre_of_right_triangle_is_hypotenuse_midpoint() {
    let c = circumcentre(DVec3::ZERO, DVec3::X * 2.0, DVec3::Y * 2.0).unwrap();
    assert!((c - DVec3::new(1.0, 1.0, 0.0)).length() < 1e-12);
}

#[test]
fn ball_centre_sits_above_ccw_triangle() {
    let c = ball_centre(DVec3::ZERO, DVec3::X * 2.0, DVec3::Y * 2.0, 2.0).unwrap();
    // R_circ = sqrt 2, h = sqrt(4 - 2)
    assert!((c - DVec3::new(1.0, 1.0, 2f64.sqrt())).length() < 1e-12);
    assert!(ball_centre(DVec3::ZERO, DVec3::X * 2.0, DVec3::Y * 2.0, 1.0).is_none());
}
