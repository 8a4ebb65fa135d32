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

/// The outer loop of an open piece is no hole, however few edges it has: a lone triangle, a
/// small flat sheet and a coarse hemisphere keep their boundary (filling a flat sheet's loop
/// would lay a reversed copy of the sheet on it: area doubled, no boundary left), while the
/// cap cut from the sphere above (1.6 % of its area) is filled.
#[test]
fn the_boundary_of_an_open_piece_is_not_filled() {
    let mut lone = deep_trails::mesh::TriMesh {
        positions: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
        triangles: vec![[0, 1, 2]],
    };
    assert_eq!(fill_holes(&mut lone, 30), (0, 0));
    assert_eq!(lone.triangles.len(), 1);

    // a 5 x 5 grid of points 0.1 m apart, split into triangles: 16 boundary edges
    let mut sheet = deep_trails::mesh::TriMesh::default();
    for j in 0..5 {
        for i in 0..5 {
            sheet
                .positions
                .push(DVec3::new(0.1 * i as f64, 0.1 * j as f64, 0.0));
        }
    }
    for j in 0..4u32 {
        for i in 0..4u32 {
            let v = 5 * j + i;
            sheet.triangles.push([v, v + 1, v + 6]);
            sheet.triangles.push([v, v + 6, v + 5]);
        }
    }
    assert_eq!(boundary_loops(&sheet)[0].len(), 16);
    assert_eq!(fill_holes(&mut sheet, 30), (0, 0));
    let a = area(&PolyMesh::from(sheet));
    assert!(
        (a - 0.16).abs() < 1e-12,
        "sheet area {a}, expected 0.16 m^2"
    );

    let cloud = samples::hemisphere(400, 1.0);
    let r = 2.0 * samples::hex_spacing(2.0 * PI, 400);
    let (mut bowl, _) = ball_pivot(&cloud.points, &cloud.normals, &[r]).unwrap();
    let rim = boundary_loops(&bowl).iter().map(Vec::len).max().unwrap();
    let before = bowl.triangles.len();
    assert_eq!(fill_holes(&mut bowl, rim), (0, 0), "rim of {rim} edges");
    assert_eq!(bowl.triangles.len(), before);
}
