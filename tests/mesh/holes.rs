//! Hole filling: a cap cut out of a meshed sphere is closed by a refined, faired patch that
//! makes the mesh watertight again and lies close to the sphere.
//!
//! Tolerance: the umbrella (membrane) fairing spans the loop with a nearly minimal surface, so
//! the patch may sag below the sphere by at most the sagitta of the loop circle, h = a^2 / (2R)
//! with the loop radius a from its length (a = k e / (2 pi) for k loop edges of mean length e),
//! plus 10 % of e for the discretisation; it may not bulge outside by more than 10 % of e.

use crate::support::samples;
use deep_trails::mesh::PolyMesh;
use deep_trails::mesh::ball_pivot::ball_pivot;
use deep_trails::mesh::holes::{boundary_loops, fill_holes};
use deep_trails::mesh::metrics::{area, topology};
use glam::DVec3;
use std::f64::consts::PI;

#[test]
fn hole_cut_into_a_sphere_is_closed_near_the_sphere() {
    let n = 3000;
    let cloud = samples::sphere(n, 1.0);
    let r = 1.8 * samples::hex_spacing(4.0 * PI, n);
    let (mut mesh, _) = ball_pivot(&cloud.points, &cloud.normals, &[r]).unwrap();
    // cut the cap within 0.25 rad of +z
    let cos_cap = 0.25f64.cos();
    mesh.triangles.retain(|t| {
        let c = t.iter().map(|&v| mesh.positions[v as usize]).sum::<DVec3>() / 3.0;
        c.normalize().z < cos_cap
    });
    let loops = boundary_loops(&mesh);
    assert_eq!(loops.len(), 1, "one hole cut");
    let lp = &loops[0];
    let k = lp.len();
    let e = (0..k)
        .map(|i| mesh.positions[lp[i] as usize].distance(mesh.positions[lp[(i + 1) % k] as usize]))
        .sum::<f64>()
        / k as f64;
    let old_vertices = mesh.positions.len();
    let (holes, added) = fill_holes(&mut mesh, 100);
    assert_eq!(holes, 1);
    let new_vertices = mesh.positions.len() - old_vertices;
    assert!(
        new_vertices > 0,
        "the patch is refined, not a bare triangulation"
    );
    assert_eq!(
        added,
        k - 2 + 2 * new_vertices,
        "Euler count of a disc patch"
    );
    let poly = PolyMesh::from(mesh.clone());
    let t = topology(&poly);
    assert!(t.watertight(), "{t:?}");
    assert_eq!(t.misoriented_edges, 0, "{t:?}");
    assert_eq!(t.euler, 2, "{t:?}");
    let a = k as f64 * e / (2.0 * PI);
    let sag = a * a / 2.0;
    for p in &mesh.positions[old_vertices..] {
        let d = p.length() - 1.0;
        assert!(
            d > -(sag + 0.1 * e) && d < 0.1 * e,
            "patch vertex {p} off the sphere by {d} (sag {sag}, edge {e})"
        );
    }
    // patch edges stay near the surrounding edge length
    let patch = &mesh.triangles[mesh.triangles.len() - added..];
    let longest = patch
        .iter()
        .flat_map(|t| (0..3).map(move |i| (t[i], t[(i + 1) % 3])))
        .map(|(u, v)| mesh.positions[u as usize].distance(mesh.positions[v as usize]))
        .fold(0.0, f64::max);
    assert!(
        longest < 3.0 * e,
        "longest patch edge {longest} vs loop edge {e}"
    );
    let area = area(&poly);
    assert!((area / (4.0 * PI) - 1.0).abs() < 0.01, "area {area}");
}
