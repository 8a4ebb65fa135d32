//! The isomesh: a flat plate (offset by half its thickness) fused with one rib (a capsule
//! around a segment on the plate's mid-surface) is one closed manifold piece whose volume is
//! the plate slab plus the part of the capsule outside it: the slab by Steiner's formula for
//! parallel bodies (Steiner 1840; for a flat convex plate of area A and perimeter P at
//! distance rho: 2 rho A + (pi / 2) P rho^2 + (4 / 3) pi rho^3), the capsule less its circle
//! and ball slices inside the slab.

use deep_trails::bodies::OrnamentNetwork;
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
        spacing: 1e-4,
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
