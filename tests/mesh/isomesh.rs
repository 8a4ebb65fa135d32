//! The isomesh: a flat plate (offset by half its thickness) fused with one rib (a capsule
//! around a segment on the plate's mid-surface) is one closed manifold piece whose volume is
//! the plate slab plus the part of the capsule outside it: the slab by Steiner's formula for
//! parallel bodies (Steiner 1840; for a flat convex plate of area A and perimeter P at
//! distance rho: 2 rho A + (pi / 2) P rho^2 + (4 / 3) pi rho^3), the capsule less its circle
//! and ball slices inside the slab. A thin (4 mm) curved shell at two samples per thickness on
//! the sparse grid is one closed piece of its parallel body's volume (Steiner's formula with
//! the fold terms of a faceted surface).

use deep_trails::bodies::OrnamentNetwork;
use deep_trails::geom::surface_nets_sparse::{
    BLOCK, BLOCK_SAMPLES, BlockKey, SparseLattice, sample_index, sparse_surface_nets,
};
use deep_trails::geom::{Inside, ScalarGrid, surface_nets};
use deep_trails::mesh::PolyMesh;
use deep_trails::mesh::isomesh::{Isomesh, Ribs, ShellIsomesh, isomesh};
use deep_trails::mesh::metrics::topology;
use deep_trails::prelude::*;
use deep_trails::sim::Progress;
use glam::{DVec3, Vec3};
use std::f64::consts::PI;

const LX: f64 = 0.3;
const LY: f64 = 0.2;
/// Plate thickness [m].
const T: f64 = 0.02;
/// Rib radius [m].
const R: f64 = 0.02;
/// The rib's end points, on the mid-surface, away from the rims.
const A: DVec3 = DVec3::new(0.06, 0.1, 0.0);
const B: DVec3 = DVec3::new(0.24, 0.1, 0.0);

/// The plate [0, LX] x [0, LY] at z = 0 as 3 x 2 quads.
fn plate() -> PolyMesh {
    crate::support::meshes::plate(3, 2, LX, LY)
}

/// Slab (parallel body of the plate at distance T / 2) plus the capsule outside it.
fn expected_volume() -> f64 {
    let rho = T / 2.0;
    let slab =
        2.0 * rho * LX * LY + PI / 2.0 * 2.0 * (LX + LY) * rho * rho + 4.0 / 3.0 * PI * rho.powi(3);
    // circle of radius R inside the strip |z| < rho, and the ball inside the slice |z| < rho
    let disc_in = 2.0 * (rho * (R * R - rho * rho).sqrt() + R * R * (rho / R).asin());
    let ball_in = PI * (2.0 * R * R * rho - 2.0 * rho.powi(3) / 3.0);
    let capsule_out =
        (PI * R * R - disc_in) * A.distance(B) + (4.0 / 3.0 * PI * R.powi(3) - ball_in);
    slab + capsule_out
}

fn params(blend: f64) -> Isomesh {
    Isomesh {
        thickness: T,
        spacing: T / 5.0,
        blend,
        ..Isomesh::default()
    }
}

#[test]
fn plate_with_one_rib_is_one_closed_piece_of_the_expected_volume() {
    let ribs = Ribs {
        segments: &[[A, B]],
        radius: R,
    };
    let expected = expected_volume();
    let (sharp, report) = isomesh(&plate(), ribs, &params(0.0), &Progress::default()).unwrap();
    let t = topology(&sharp);
    assert!(t.watertight(), "{t:?}");
    assert_eq!(t.nonmanifold_vertices, 0, "{t:?}");
    assert_eq!(t.misoriented_edges, 0, "{t:?}");
    assert_eq!(t.components, 1, "{t:?}");
    assert_eq!(
        t.euler, 2,
        "a plate with a rib is a sphere topologically: {t:?}"
    );
    assert!(report.one_closed_piece);
    let ratio = report.volume / expected;
    eprintln!(
        "sharp union: volume {:.6e} m^3, expected {expected:.6e}, ratio {ratio:.4}",
        report.volume
    );
    // surface nets at 5 samples per thickness: the flat faces are exact, the rounded rims and
    // the rib (2.5 samples per radius) lose a little: 3 %
    assert!((ratio - 1.0).abs() < 0.03, "volume ratio {ratio}");
    // the smooth union adds a fillet along the rib: more volume, still close to the sharp one
    let (_, smooth) = isomesh(&plate(), ribs, &params(0.5), &Progress::default()).unwrap();
    assert!(smooth.one_closed_piece);
    let fillet = smooth.volume / report.volume - 1.0;
    eprintln!(
        "smooth union (blend 0.5 r): fillet adds {:.3} %",
        100.0 * fillet
    );
    assert!(fillet > 0.0 && fillet < 0.03, "fillet share {fillet}");
}

#[test]
fn shell_without_ribs_is_the_slab() {
    let (_, report) = isomesh(&plate(), Ribs::NONE, &params(0.5), &Progress::default()).unwrap();
    let rho = T / 2.0;
    let slab =
        2.0 * rho * LX * LY + PI / 2.0 * 2.0 * (LX + LY) * rho * rho + 4.0 / 3.0 * PI * rho.powi(3);
    assert!(report.one_closed_piece);
    assert!(
        (report.volume / slab - 1.0).abs() < 0.03,
        "{}",
        report.volume / slab
    );
}

#[test]
fn too_fine_a_grid_is_refused_with_a_spacing_that_fits() {
    let p = Isomesh {
        thickness: T,
        spacing: 2e-5,
        ..Isomesh::default()
    };
    let e = isomesh(&plate(), Ribs::NONE, &p, &Progress::default()).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("max_samples") && msg.contains("spacing >="),
        "{msg}"
    );
}

#[test]
fn scene_stage_fuses_the_ornament_network_and_writes_stl_and_glb() {
    let mesh = plate();
    let mut builder = Simulation::builder();
    builder
        .world_mut()
        .insert_resource(crate::support::meshes::shell(mesh));
    builder.world_mut().insert_resource(OrnamentNetwork {
        nodes: vec![A.as_vec3(), B.as_vec3(), Vec3::new(0.15, 0.05, 0.0)],
        edges: vec![[0, 1], [1, 2]],
        rib_radius: R as f32,
    });
    let scene = format!(
        "Scene(name: \"iso\", seed: 1, stages: [Stage(name: \"iso\", run: Once, systems: [Isomesh(thickness: {T}, spacing: {})])])",
        T / 4.0
    );
    let mut sim = builder.build_str(&scene, "<string>").unwrap();
    sim.run(|_, _, _| {}).unwrap();
    let iso = sim.world().resource::<ShellIsomesh>();
    assert!(iso.report.one_closed_piece, "{:?}", iso.report);
    assert_eq!(iso.report.rib_segments, 2);
    let files = sim.outputs(1, 0.0).unwrap();
    let stl = &files.iter().find(|(n, _)| n == "isomesh.stl").unwrap().1;
    // binary STL: 80-byte header, count, 50 bytes per triangle
    let count = u32::from_le_bytes(stl[80..84].try_into().unwrap()) as usize;
    assert_eq!(count, iso.mesh.triangles.len());
    assert_eq!(stl.len(), 84 + 50 * count);
    assert!(
        files
            .iter()
            .any(|(n, b)| n == "isomesh.glb" && b.starts_with(b"glTF"))
    );
    let summary: serde_json::Value = serde_json::from_slice(&files.last().unwrap().1).unwrap();
    assert_eq!(summary["isomesh"]["components"], 1);
}

#[test]
fn thin_curved_shell_on_the_sparse_grid_is_one_closed_piece_of_its_slab_volume() {
    // A cylinder patch of radius 1 m over 30 degrees, 0.3 m long, as 6 x 3 flat quads; a 4 mm
    // shell sampled 2 mm apart: two samples across the thickness.
    let (radius, angle, length, (nu, nv)) = (1.0, PI / 6.0, 0.3, (6usize, 3usize));
    let mut positions = Vec::new();
    for j in 0..=nv {
        for i in 0..=nu {
            let a = angle * (i as f64 / nu as f64 - 0.5);
            positions.push(DVec3::new(
                radius * a.sin(),
                length * j as f64 / nv as f64,
                radius * a.cos(),
            ));
        }
    }
    let v = |i: usize, j: usize| (j * (nu + 1) + i) as u32;
    let quads = (0..nv)
        .flat_map(|j| (0..nu).map(move |i| [v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]))
        .collect();
    let shell = PolyMesh {
        positions,
        triangles: Vec::new(),
        quads,
    };
    let t = 0.004;
    let p = Isomesh {
        thickness: t,
        spacing: t / 2.0,
        ..Isomesh::default()
    };
    let (mesh, report) = isomesh(&shell, Ribs::NONE, &p, &Progress::default()).unwrap();
    let topo = topology(&mesh);
    assert!(report.one_closed_piece, "{topo:?}");
    assert_eq!(topo.euler, 2, "{topo:?}");
    // Steiner's formula for the parallel body at rho = t / 2 of the faceted patch: 2 rho A,
    // half a tube (pi / 2) rho^2 along the rim, (rho^2 / 2) theta per unit length of every fold
    // of exterior angle theta, and a ball at the four corners
    let rho = t / 2.0;
    let chord = 2.0 * radius * (angle / nu as f64 / 2.0).sin();
    let area = nu as f64 * chord * length;
    let rim = 2.0 * (nu as f64 * chord + length);
    let folds = (nu - 1) as f64 * (angle / nu as f64) * length;
    let expected = 2.0 * rho * area
        + PI / 2.0 * rim * rho * rho
        + 0.5 * rho * rho * folds
        + 4.0 / 3.0 * PI * rho.powi(3);
    let ratio = report.volume / expected;
    eprintln!(
        "thin shell: volume ratio {ratio:.4}, {} blocks, {} samples of a {:?} bounding grid, {} triangles",
        report.blocks, report.samples, report.grid, report.triangles
    );
    // the flat faces are found exactly (edges crossing the level never cross the mid-surface
    // at a spacing of half the thickness); the rims, two samples round, lose a little: 3 %
    assert!((ratio - 1.0).abs() < 0.03, "volume ratio {ratio}");
}

/// The sparse mesh of a sphere equals the dense one on the same lattice, when the blocks
/// cover the level set.
#[test]
fn sparse_sphere_equals_the_dense_one() {
    let h = 0.05;
    let n = 49usize;
    let origin = DVec3::splat(-(n as f64 - 1.0) * h / 2.0);
    let f = |p: DVec3| (p.length() - 0.9) as f32;
    let mut dense = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                dense.push(f(origin + DVec3::new(i as f64, j as f64, k as f64) * h));
            }
        }
    }
    let grid = ScalarGrid::new(origin, h, [n; 3], dense).unwrap();
    let d = surface_nets(&grid, 0.0, Inside::Below);
    let lattice = SparseLattice { origin, spacing: h };
    let mut blocks = Vec::new();
    let nb = n.div_ceil(BLOCK) as i32;
    for bz in 0..nb {
        for by in 0..nb {
            for bx in 0..nb {
                blocks.push([bx, by, bz]);
            }
        }
    }
    let fill = |_: usize, key: BlockKey, v: &mut [f32]| {
        let s = SparseLattice::block_start(key);
        for k in 0..BLOCK_SAMPLES {
            for j in 0..BLOCK_SAMPLES {
                for i in 0..BLOCK_SAMPLES {
                    let p = lattice.point(s[0] + i as i64, s[1] + j as i64, s[2] + k as i64);
                    v[sample_index(i, j, k)] = f(p);
                }
            }
        }
    };
    let s = sparse_surface_nets(&lattice, &blocks, fill, 0.0, Inside::Below);
    assert_eq!(s.triangles.len(), d.triangles.len());
    assert!((s.volume() / d.volume() - 1.0).abs() < 1e-12);
    assert!((s.area() / d.area() - 1.0).abs() < 1e-12);
}

/// A grid of `dims` samples 1 apart, `outside` except the `inside` samples (`inside_value`).
fn hand_grid(dims: [usize; 3], inside: &[[usize; 3]], values: (f32, f32)) -> ScalarGrid {
    let mut v = vec![values.1; dims[0] * dims[1] * dims[2]];
    for &[i, j, k] in inside {
        v[i + dims[0] * (j + dims[1] * k)] = values.0;
    }
    ScalarGrid::new(DVec3::ZERO, 1.0, dims, v).unwrap()
}

/// The same samples on the sparse grid (one block covers them).
fn sparse_of(grid: &ScalarGrid, outside: f32) -> deep_trails::geom::IsoSurface {
    let lattice = SparseLattice {
        origin: grid.origin(),
        spacing: grid.spacing(),
    };
    let [nx, ny, nz] = grid.dims();
    let fill = |_: usize, _: BlockKey, v: &mut [f32]| {
        for k in 0..BLOCK_SAMPLES {
            for j in 0..BLOCK_SAMPLES {
                for i in 0..BLOCK_SAMPLES {
                    v[sample_index(i, j, k)] = if i < nx && j < ny && k < nz {
                        grid.values()[grid.index(i, j, k)]
                    } else {
                        outside
                    };
                }
            }
        }
    };
    sparse_surface_nets(&lattice, &[[0, 0, 0]], fill, 0.0, Inside::Below)
}

/// Two inside samples on the diagonal of a grid face, and two on the diagonal of a cell: the
/// ambiguous configurations where one vertex per cell joins two pieces through one vertex (a
/// non-manifold mesh: naive surface nets give 14 or 15 vertices and a pinch). With one vertex
/// per sheet: on the cell diagonal, and on the face diagonal when the face's bilinear saddle
/// value (a d - b c) / (a + d - b - c) = (1 - 4) / (-2 - 4) = 0.5 lies outside, two closed
/// manifold pieces of 8 vertices each (Euler characteristic 2 + 2). The dense and the sparse
/// grid agree. (With the saddle inside, the two samples join across the face and nowhere else:
/// the one configuration left where two cells' vertices share an edge of four triangles.)
#[test]
fn ambiguous_cells_give_one_vertex_per_sheet_and_a_manifold_mesh() {
    let face = [[1, 1, 1], [2, 2, 1]];
    let cell = [[1, 1, 1], [2, 2, 2]];
    // (inside samples, inside value, outside value, pieces, vertices)
    for (inside, values, pieces, vertices) in [
        (face, (-1.0, 2.0), 2, 16),
        (cell, (-1.0, 2.0), 2, 16),
        (cell, (-2.0, 1.0), 2, 16),
    ] {
        let grid = hand_grid([4, 4, 4], &inside, values);
        for (name, s) in [
            ("dense", surface_nets(&grid, 0.0, Inside::Below)),
            ("sparse", sparse_of(&grid, values.1)),
        ] {
            let mesh = PolyMesh {
                positions: s.positions.clone(),
                triangles: s.triangles.clone(),
                quads: Vec::new(),
            };
            let t = topology(&mesh);
            let case = format!("{name} {inside:?} {values:?}: {t:?}");
            assert!(t.watertight(), "{case}");
            assert_eq!(t.nonmanifold_edges, 0, "{case}");
            assert_eq!(t.nonmanifold_vertices, 0, "{case}");
            assert_eq!(t.misoriented_edges, 0, "{case}");
            assert_eq!(t.components, pieces, "{case}");
            assert_eq!(t.euler, 2 * pieces as i64, "{case}");
            assert_eq!(s.positions.len(), vertices, "{case}");
            assert!(s.volume() > 0.0, "{case}");
        }
    }
}
