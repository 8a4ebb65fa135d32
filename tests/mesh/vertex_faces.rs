//! Tests of `mesh::vertex_faces` (the faces around each vertex of an indexed mesh, in compressed-
//! row form (a counting sort of the face corners by vertex).

use deep_trails::mesh::vertex_faces::*;

#[test]
fn faces_of_a_fan_are_listed_per_vertex() {
    let tris: [[u32; 3]; 3] = [[0, 1, 2], [0, 2, 3], [0, 3, 1]];
    let vf = VertexFaces::build(5, || tris.iter().map(|t| t.as_slice()));
    assert_eq!(vf.of(0), &[0, 1, 2]);
    assert_eq!(vf.of(1), &[0, 2]);
    assert_eq!(vf.of(3), &[1, 2]);
    assert!(vf.of(4).is_empty());
}
