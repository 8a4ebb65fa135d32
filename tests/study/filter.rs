//! The layout filter on constructed layouts (three cues sharing X, Y or Z within and outside
//! the tolerance) and the mesh filter on constructed meshes (pieces, non-manifold edges).

use deep_trails::mesh::PolyMesh;
use deep_trails::study::filter::{Rejection, mesh_rejection, shared_coordinate};
use glam::DVec3;

const TOL: f64 = 0.025; // half of a 0.05 m voxel

/// Three cues whose `axis` coordinates are 0.8, 0.8 + d, 0.8 - d/2 (spread 1.5 d), the other
/// coordinates all distinct and far apart, plus a fourth cue far away on every axis.
fn layout(axis: usize, d: f64) -> Vec<[f64; 3]> {
    let mut cues = vec![
        [0.3, 1.1, 0.35],
        [1.9, 0.4, 0.95],
        [1.2, 2.3, 0.55],
        [3.0, 3.3, 1.6],
    ];
    for (c, v) in cues.iter_mut().zip([0.8, 0.8 + d, 0.8 - d / 2.0]) {
        c[axis] = v;
    }
    cues
}

#[test]
fn three_cues_sharing_a_coordinate_within_the_tolerance_are_rejected_per_axis() {
    for axis in 0..3 {
        // spread 1.5 d = 0.0225 m < 0.025 m: rejected, naming the axis and the three cues
        let r = shared_coordinate(&layout(axis, 0.015), TOL);
        match r {
            Some(Rejection::SharedCoordinate {
                axis: a,
                cues,
                spread,
                tolerance,
            }) => {
                assert_eq!(a, axis);
                assert_eq!(cues, [0, 1, 2]);
                assert!((spread - 0.0225).abs() < 1e-12, "{spread}");
                assert_eq!(tolerance, TOL);
            }
            other => panic!("axis {axis}: expected a rejection, got {other:?}"),
        }
        let text = shared_coordinate(&layout(axis, 0.015), TOL)
            .unwrap()
            .to_string();
        assert!(
            text.contains(["X", "Y", "Z"][axis]) && text.contains("0, 1 and 2"),
            "{text}"
        );
        // exactly at the tolerance (spread 0.025 m, up to rounding): still rejected
        assert!(shared_coordinate(&layout(axis, 0.025 / 1.5 - 1e-9), TOL).is_some());
        // spread 1.5 * 0.02 = 0.03 m > 0.025 m: accepted
        assert_eq!(
            shared_coordinate(&layout(axis, 0.02), TOL),
            None,
            "axis {axis}"
        );
    }
}

#[test]
fn two_cues_sharing_a_coordinate_are_allowed_and_any_three_of_many_are_found() {
    // pairs on every axis, never three
    let cues = [
        [0.5, 0.5, 0.4],
        [0.5, 1.5, 0.8],
        [1.5, 0.5, 0.8],
        [1.5, 1.5, 0.4],
    ];
    assert_eq!(shared_coordinate(&cues, TOL), None);
    // a third cue near X = 1.5, not adjacent in the list: found (cues 2, 3 and 4)
    let mut more = cues.to_vec();
    more.push([1.51, 1.0, 1.2]);
    match shared_coordinate(&more, TOL) {
        Some(Rejection::SharedCoordinate {
            axis: 0,
            cues: [2, 3, 4],
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    // tolerance 0: only exact equality counts
    assert_eq!(shared_coordinate(&more, 0.0), None);
    let exact = [[0.2, 0.1, 0.3], [0.2, 0.7, 0.9], [0.2, 1.3, 0.5]];
    assert!(shared_coordinate(&exact, 0.0).is_some());
}

fn quad(mesh: &mut PolyMesh, corners: [[f64; 3]; 4]) {
    let base = mesh.positions.len() as u32;
    mesh.positions
        .extend(corners.iter().map(|c| DVec3::from_array(*c)));
    mesh.quads.push([base, base + 1, base + 2, base + 3]);
}

#[test]
fn meshes_in_pieces_or_non_manifold_are_rejected() {
    // one square of two quads sharing an edge: accepted
    let mut one = PolyMesh {
        positions: [
            [0., 0., 0.],
            [1., 0., 0.],
            [2., 0., 0.],
            [0., 1., 0.],
            [1., 1., 0.],
            [2., 1., 0.],
        ]
        .iter()
        .map(|p| DVec3::from_array(*p))
        .collect(),
        triangles: vec![],
        quads: vec![[0, 1, 4, 3], [1, 2, 5, 4]],
    };
    assert_eq!(mesh_rejection(&one), None);
    // a second square apart: two pieces
    let mut two = one.clone();
    quad(
        &mut two,
        [[5., 0., 0.], [6., 0., 0.], [6., 1., 0.], [5., 1., 0.]],
    );
    assert_eq!(mesh_rejection(&two), Some(Rejection::Pieces(2)));
    // a third face on the shared edge 1-4 (a fin standing up): non-manifold edge
    one.positions.push(DVec3::new(1.0, 0.5, 1.0));
    one.triangles.push([1, 4, 6]);
    match mesh_rejection(&one) {
        Some(Rejection::NonManifold { edges, .. }) => assert_eq!(edges, 1),
        other => panic!("{other:?}"),
    }
    assert_eq!(mesh_rejection(&PolyMesh::default()), Some(Rejection::Empty));
}
