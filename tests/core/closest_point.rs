//! Tests of `geom::closest_point` (closest point of a triangle to a point (Ericson, "Real-Time
//! Collision Detection", 2005, section 5.1.5).

use glam::Vec3;

use deep_trails::geom::closest_point::*;

#[test]
fn face_edge_and_vertex_regions() {
    let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
    // Above the face: straight down.
    let q = closest_point_on_triangle(Vec3::new(0.2, 0.3, 5.0), a, b, c);
    assert!((q - Vec3::new(0.2, 0.3, 0.0)).length() < 1e-6);
    // Beyond the hypotenuse: onto the edge b-c.
    let q = closest_point_on_triangle(Vec3::new(1.0, 1.0, 0.0), a, b, c);
    assert!((q - Vec3::new(0.5, 0.5, 0.0)).length() < 1e-6);
    // Behind vertex a.
    let q = closest_point_on_triangle(Vec3::new(-1.0, -2.0, 1.0), a, b, c);
    assert_eq!(q, a);
    // Beyond b along x.
    let q = closest_point_on_triangle(Vec3::new(3.0, -0.1, 0.0), a, b, c);
    assert_eq!(q, b);
}
