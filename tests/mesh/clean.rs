//! Tests of `mesh::clean`: sliver flips against angles worked out by hand.

use deep_trails::mesh::TriMesh;
use deep_trails::mesh::clean::{CleanParams, clean};
use deep_trails::mesh::quality::element_quality;
use glam::DVec3;

/// Two slivers on the long diagonal a-b of a thin rhombus (a = (0, 0), b = (1, 0),
/// c = (0.5, h), d = (0.5, -h)), counter-clockwise: both have the minimum angle
/// atan(h / 0.5) at a and b; the flipped pair (c, a, d), (c, d, b) has 2 atan(h / 0.5).
fn rhombus(h: f64) -> TriMesh {
    TriMesh {
        positions: vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.5, h, 0.0),
            DVec3::new(0.5, -h, 0.0),
        ],
        triangles: vec![[0, 1, 2], [1, 0, 3]],
    }
}

fn min_angle(m: &TriMesh) -> f64 {
    (0..m.triangles.len())
        .map(|t| element_quality(&m.corners(t)).min_angle_deg)
        .fold(180.0, f64::min)
}

#[test]
fn slivers_on_a_shared_long_edge_are_flipped_at_the_limit_and_not_below() {
    let h = 0.02;
    let sliver_deg = (h / 0.5f64).atan().to_degrees(); // 2.2906 deg
    for (limit, flips) in [
        (5.0, 1),
        (sliver_deg + 1e-6, 1),
        (sliver_deg - 1e-6, 0),
        (1.0, 0),
    ] {
        let mut m = rhombus(h);
        let p = CleanParams {
            sliver_angle_deg: limit,
            ..CleanParams::default()
        };
        let r = clean(&mut m, &p);
        assert_eq!(r.slivers_flipped, flips, "limit {limit} deg");
        let want = if flips == 1 {
            2.0 * sliver_deg
        } else {
            sliver_deg
        };
        assert!(
            (min_angle(&m) - want).abs() < 1e-9,
            "limit {limit}: min angle {} deg, expected {want}",
            min_angle(&m)
        );
    }
}

#[test]
fn well_shaped_triangles_are_not_flipped() {
    // a unit square split on its diagonal: minimum angle 45 deg
    let mut m = TriMesh {
        positions: vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    };
    let r = clean(&mut m, &CleanParams::default());
    assert_eq!(r.slivers_flipped, 0);
    assert!((min_angle(&m) - 45.0).abs() < 1e-9);
}
