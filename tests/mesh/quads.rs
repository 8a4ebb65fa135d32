//! Quad remeshing of the torus: all quads, none inverted, >= 95 % within every default
//! threshold, area still within 1 % of 4 pi^2 R r.

use crate::support::samples;
use deep_trails::mesh::reconstruct;
use deep_trails::mesh::stage::MeshParams;
use std::f64::consts::PI;

#[test]
fn torus_quads_meet_the_default_thresholds() {
    let cloud = samples::torus(8000, 1.0, 0.4);
    let params = MeshParams {
        quads: true,
        ..MeshParams::default()
    };
    let (mesh, r) = reconstruct(cloud, &params).unwrap();
    assert_eq!(mesh.triangles.len(), 0);
    assert!(r.quads > 0);
    assert_eq!(r.quality.inverted, 0, "{:?}", r.quality);
    assert!(r.quality.passing_pct >= 95.0, "{:#?}", r.quality);
    assert_eq!(r.boundary_edges, 0);
    assert_eq!(r.euler, 0);
    let a_ref = 4.0 * PI * PI * 0.4;
    assert!(
        (r.area / a_ref - 1.0).abs() < 0.01,
        "area {} vs {a_ref}",
        r.area
    );
}
