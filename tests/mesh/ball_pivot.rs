//! Ball pivoting on evenly spaced analytic clouds: topology and area against analytic values.

use crate::support::samples;
use deep_trails::mesh::PolyMesh;
use deep_trails::mesh::ball_pivot::ball_pivot;
use deep_trails::mesh::metrics::{area, topology};
use std::f64::consts::PI;

/// Radius used here: 1.8 x the hexagonal spacing of the sampling (one radius of about 1.7x the
/// hex spacing, twice the mean nearest-neighbour distance, closes evenly spaced clouds in
/// Open3D 0.20's ball pivoting).
fn radius(area: f64, n: usize) -> f64 {
    1.8 * samples::hex_spacing(area, n)
}

#[test]
fn sphere_is_watertight_genus_zero_with_analytic_area() {
    let n = 4000;
    let cloud = samples::sphere(n, 1.0);
    let a_ref = 4.0 * PI;
    let (mesh, stats) = ball_pivot(&cloud.points, &cloud.normals, &[radius(a_ref, n)]).unwrap();
    let poly = PolyMesh::from(mesh);
    let t = topology(&poly);
    assert_eq!(stats.orphans, 0, "{stats:?}");
    assert_eq!(t.boundary_edges, 0, "{t:?}");
    assert_eq!(t.nonmanifold_edges, 0, "{t:?}");
    assert_eq!(t.misoriented_edges, 0, "{t:?}");
    assert_eq!(t.components, 1);
    assert_eq!(t.euler, 2);
    // closed triangulation: F = 2V - 4
    assert_eq!(t.faces, 2 * t.vertices - 4);
    let a = area(&poly);
    assert!((a / a_ref - 1.0).abs() < 0.01, "area {a} vs {a_ref}");
}

#[test]
fn torus_is_watertight_genus_one_with_analytic_area() {
    let n = 6000;
    let cloud = samples::torus(n, 1.0, 0.4);
    let a_ref = 4.0 * PI * PI * 0.4;
    let (mesh, stats) =
        ball_pivot(&cloud.points, &cloud.normals, &[radius(a_ref, cloud.len())]).unwrap();
    let poly = PolyMesh::from(mesh);
    let t = topology(&poly);
    assert_eq!(stats.orphans, 0, "{stats:?}");
    assert_eq!(t.boundary_edges, 0, "{t:?}");
    assert_eq!(t.nonmanifold_edges, 0, "{t:?}");
    assert_eq!(t.misoriented_edges, 0, "{t:?}");
    assert_eq!(t.components, 1);
    assert_eq!(t.euler, 0);
    assert_eq!(t.genus, Some(1));
    let a = area(&poly);
    assert!((a / a_ref - 1.0).abs() < 0.01, "area {a} vs {a_ref}");
}

#[test]
fn hemisphere_has_exactly_one_boundary_loop() {
    let n = 3000;
    let cloud = samples::hemisphere(n, 1.0);
    let a_ref = 2.0 * PI;
    let (mesh, _) =
        ball_pivot(&cloud.points, &cloud.normals, &[radius(a_ref, cloud.len())]).unwrap();
    let poly = PolyMesh::from(mesh);
    let t = topology(&poly);
    assert_eq!(t.boundary_loops, 1, "{t:?}");
    assert_eq!(t.nonmanifold_edges, 0, "{t:?}");
    assert_eq!(t.components, 1);
    // a disc: chi = 1
    assert_eq!(t.euler, 1, "{t:?}");
    let a = area(&poly);
    assert!((a / a_ref - 1.0).abs() < 0.01, "area {a} vs {a_ref}");
}
