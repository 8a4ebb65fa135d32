//! All-quad split: every quad into 4 and every triangle into 3 quads through edge midpoints and
//! the face centre (one Catmull-Clark subdivision step's topology, Catmull & Clark 1978).
//! Midpoints are shared per undirected edge, so neighbouring faces stay conforming.

use crate::mesh::edges::EdgeTable;
use crate::mesh::{QuadMesh, TriMesh};
use glam::DVec3;

/// Split quads `quads` and triangles `single` (indices into `mesh.triangles`) of the surface of
/// `mesh` into an all-quad mesh. New vertices: originals, then edge midpoints, then face centres.
pub fn split_all_quad(mesh: &TriMesh, quads: &[[u32; 4]], single: &[u32]) -> QuadMesh {
    let faces: Vec<Vec<u32>> = quads
        .iter()
        .map(|q| q.to_vec())
        .chain(single.iter().map(|&t| mesh.triangles[t as usize].to_vec()))
        .collect();
    let table = EdgeTable::build(faces.iter().map(|f| f.as_slice()));
    let n = mesh.positions.len() as u32;
    let mut positions = mesh.positions.clone();
    for [a, b] in &table.edges {
        positions.push(0.5 * (mesh.positions[*a as usize] + mesh.positions[*b as usize]));
    }
    let mut out = Vec::with_capacity(4 * quads.len() + 3 * single.len());
    for (fi, f) in faces.iter().enumerate() {
        let c = positions.len() as u32;
        let centre = f.iter().map(|&v| mesh.positions[v as usize]).sum::<DVec3>() / f.len() as f64;
        positions.push(centre);
        let k = f.len();
        let mid = |s: usize| n + table.face_edges(fi)[s];
        for (s, &v) in f.iter().enumerate() {
            out.push([v, mid(s), c, mid((s + k - 1) % k)]);
        }
    }
    QuadMesh {
        positions,
        quads: out,
    }
}
