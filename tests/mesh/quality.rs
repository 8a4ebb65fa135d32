//! Tests of `mesh::quality` (shell element quality).

use glam::DVec3;

use deep_trails::mesh::quality::*;

#[test]
fn unit_square_is_perfect() {
    let p = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
    let q = element_quality(&p);
    assert!((q.aspect - 1.0).abs() < 1e-12);
    assert!(q.warpage_deg.abs() < 1e-9 && q.skew_deg.abs() < 1e-9 && q.taper.abs() < 1e-12);
    assert!((q.jacobian - 1.0).abs() < 1e-12);
    assert!((q.min_angle_deg - 90.0).abs() < 1e-9 && (q.max_angle_deg - 90.0).abs() < 1e-9);
}

#[test]
fn trapezoid_taper_and_rhombus_skew_match_closed_forms() {
    // trapezoid with parallel sides 1 and 3, height 1: taper (b - a) / (a + b) = 0.5
    let p = [
        DVec3::ZERO,
        DVec3::X * 3.0,
        DVec3::new(2.0, 1.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
    ];
    assert!((element_quality(&p).taper - 0.5).abs() < 1e-12);
    // 60-degree rhombus: midlines are parallel to the sides, 60 deg apart -> skew 30
    let s = 3f64.sqrt() / 2.0;
    let p = [
        DVec3::ZERO,
        DVec3::X,
        DVec3::new(1.5, s, 0.0),
        DVec3::new(0.5, s, 0.0),
    ];
    let q = element_quality(&p);
    assert!((q.skew_deg - 30.0).abs() < 1e-9, "{q:?}");
    // parallelogram: constant Jacobian
    assert!((q.jacobian - 1.0).abs() < 1e-12);
}

#[test]
fn folded_quad_warpage_is_the_fold_angle() {
    // square folded by 20 deg along the 0-2 diagonal: both splits see about that angle
    let a = 20f64.to_radians();
    let p = [
        DVec3::new(-1.0, 0.0, 0.0),
        DVec3::new(0.0, -1.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, a.cos(), a.sin()),
    ];
    let q = element_quality(&p);
    assert!((q.warpage_deg - 20.0).abs() < 1e-9, "{q:?}");
}
