//! Orientation repair: clouds with randomly flipped normals give the same topology as the
//! clean clouds; estimated normals (no normals given) too.

use crate::support::samples;
use deep_trails::mesh::reconstruct;
use deep_trails::mesh::stage::{MeshParams, NormalMode};

#[test]
fn flipped_normals_on_sphere_and_torus_are_repaired() {
    for (name, mut cloud, euler) in [
        ("sphere", samples::sphere(3000, 1.0), 2),
        ("torus", samples::torus(5000, 1.0, 0.4), 0),
    ] {
        let flipped = samples::flip_normals(&mut cloud, 0.3, 7);
        assert!(flipped > 500, "{name}: {flipped}");
        let (_, r) = reconstruct(cloud, &MeshParams::default()).unwrap();
        assert!(r.normals_repaired > 0, "{name}");
        assert_eq!(r.boundary_edges, 0, "{name}: {r:?}");
        assert_eq!(r.nonmanifold_edges, 0, "{name}");
        assert_eq!(r.components, 1, "{name}");
        assert_eq!(r.euler, euler, "{name}");
    }
}

#[test]
fn estimated_normals_give_a_closed_sphere() {
    let mut cloud = samples::sphere(3000, 1.0);
    cloud.normals.clear();
    let params = MeshParams {
        normals: NormalMode::Estimate,
        ..MeshParams::default()
    };
    let (_, r) = reconstruct(cloud, &params).unwrap();
    assert_eq!(r.boundary_edges, 0, "{r:?}");
    assert_eq!(r.euler, 2);
    assert_eq!(r.components, 1);
}
