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

#[test]
fn triangle_angles_and_aspect_match_their_closed_forms() {
    // the 30-60-90 triangle with sides 1, sqrt 3, 2, in any corner order and orientation
    let half = [DVec3::ZERO, DVec3::X, DVec3::new(0.0, 3f64.sqrt(), 0.0)];
    for p in [
        half,
        [half[1], half[2], half[0]],
        [half[0], half[2], half[1]],
    ] {
        let q = element_quality(&p);
        assert!((q.min_angle_deg - 30.0).abs() < 1e-9, "{q:?}");
        assert!((q.max_angle_deg - 90.0).abs() < 1e-9, "{q:?}");
        assert!((q.aspect - 2.0).abs() < 1e-12, "{q:?}");
        assert!(q.warpage_deg == 0.0 && q.skew_deg == 0.0 && q.taper == 0.0);
        assert_eq!(q.jacobian, 1.0);
    }
    // equilateral, tilted out of every coordinate plane
    let e = [DVec3::X, DVec3::Y, DVec3::Z];
    let q = element_quality(&e);
    assert!((q.min_angle_deg - 60.0).abs() < 1e-9 && (q.max_angle_deg - 60.0).abs() < 1e-9);
    assert!((q.aspect - 1.0).abs() < 1e-12);
    // an obtuse isosceles triangle: apex 120 deg, base angles 30 deg, sides 1, 1, sqrt 3
    let o = [
        DVec3::new(-0.5 * 3f64.sqrt(), 0.0, 0.0),
        DVec3::new(0.5 * 3f64.sqrt(), 0.0, 0.0),
        DVec3::new(0.0, 0.5, 0.0),
    ];
    let q = element_quality(&o);
    assert!((q.min_angle_deg - 30.0).abs() < 1e-9 && (q.max_angle_deg - 120.0).abs() < 1e-9);
    assert!((q.aspect - 3f64.sqrt()).abs() < 1e-12);
    // two coincident corners: a zero side, infinite aspect; the one defined angle is 0
    let z = element_quality(&[DVec3::ZERO, DVec3::ZERO, DVec3::X]);
    assert!(z.aspect.is_infinite());
    assert_eq!((z.min_angle_deg, z.max_angle_deg), (0.0, 0.0));
}
