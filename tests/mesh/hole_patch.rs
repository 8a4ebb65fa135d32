//! Tests of `mesh::holes` (hole filling).

use deep_trails::mesh::TriMesh;
use glam::DVec3;

use deep_trails::mesh::holes::*;

#[test]
fn planar_hexagon_is_filled_with_its_own_area_and_orientation() {
    // regular hexagon in z = 0, loop counter-clockwise seen from +z
    let positions: Vec<DVec3> = (0..6)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 6.0;
            DVec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect();
    let mut mesh = TriMesh {
        positions,
        triangles: Vec::new(),
    };
    patch(&mut mesh, &[0, 1, 2, 3, 4, 5]);
    let area: f64 = (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            let n = (b - a).cross(c - a);
            assert!(n.z > 0.0, "triangle {t} flipped");
            0.5 * n.length()
        })
        .sum();
    // hexagon area 3 sqrt(3) / 2; the fairing keeps new vertices in the plane
    assert!((area - 1.5 * 3f64.sqrt()).abs() < 1e-9, "{area}");
    assert!(mesh.positions.iter().all(|p| p.z.abs() < 1e-12));
}
