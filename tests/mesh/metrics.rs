//! Metrics against analytic values: horizontality of a flat disc (100 %) and of a vertical
//! cylinder (0 %), and the open cylinder's topology (2 rims, chi 0).

use crate::support::samples;
use deep_trails::mesh::reconstruct;
use deep_trails::mesh::stage::MeshParams;
use std::f64::consts::PI;

#[test]
fn flat_disc_is_fully_horizontal() {
    let (_, r) = reconstruct(samples::disc(3000, 1.0, 0.5), &MeshParams::default()).unwrap();
    assert_eq!(r.horizontality.faces_up_pct, 100.0);
    assert_eq!(r.horizontality.area_up_pct, 100.0);
    assert_eq!(r.boundary_loops, 1);
    assert_eq!(r.euler, 1);
    assert!((r.area / PI - 1.0).abs() < 0.01, "area {}", r.area);
}

#[test]
fn vertical_cylinder_has_no_horizontal_face() {
    let (_, r) = reconstruct(samples::cylinder(4000, 0.5, 1.0), &MeshParams::default()).unwrap();
    assert_eq!(r.horizontality.faces_up_or_down_pct, 0.0);
    assert_eq!(r.horizontality.area_up_or_down_pct, 0.0);
    assert_eq!(r.boundary_loops, 2);
    assert_eq!(r.euler, 0);
    assert!((r.area / PI - 1.0).abs() < 0.01, "area {}", r.area);
}
