//! The mesh the writers read and the reader returns: vertex positions and triangle and quad
//! faces by 0-based vertex index. Formats depend on this plain view only, never on the mesh
//! domain's types; the mesh domain implements [`FaceMesh`] for its own meshes.

use glam::DVec3;

/// A triangle/quad mesh as the mesh writers see it (counter-clockwise faces, outside up).
pub trait FaceMesh {
    /// Vertex positions (model units).
    fn positions(&self) -> &[DVec3];
    /// Triangles.
    fn triangles(&self) -> &[[u32; 3]];
    /// Quads.
    fn quads(&self) -> &[[u32; 4]];
    /// Every face as a slice of vertex indices: triangles first, then quads.
    fn faces(&self) -> impl Iterator<Item = &[u32]> {
        self.triangles()
            .iter()
            .map(|t| t.as_slice())
            .chain(self.quads().iter().map(|q| q.as_slice()))
    }
    /// Number of faces.
    fn face_count(&self) -> usize {
        self.triangles().len() + self.quads().len()
    }
    /// Every face as triangles: the triangles, then each quad split into two along its
    /// shorter diagonal (`a c` when |ac| <= |bd|), which keeps the smaller of the two
    /// possible maximum angles.
    fn split_triangles(&self) -> Vec<[u32; 3]> {
        let pos = self.positions();
        let mut triangles = self.triangles().to_vec();
        for q in self.quads() {
            let p = q.map(|v| pos[v as usize]);
            if p[0].distance_squared(p[2]) <= p[1].distance_squared(p[3]) {
                triangles.push([q[0], q[1], q[2]]);
                triangles.push([q[0], q[2], q[3]]);
            } else {
                triangles.push([q[0], q[1], q[3]]);
                triangles.push([q[1], q[2], q[3]]);
            }
        }
        triangles
    }
    /// Index of the first non-finite vertex, if any (writers refuse such meshes).
    fn first_non_finite(&self) -> Option<usize> {
        self.positions().iter().position(|p| !p.is_finite())
    }
}

/// A mesh read from a file: plain vertex and face arrays (the mesh domain turns it into its
/// own mesh type).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions (model units).
    pub positions: Vec<DVec3>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
    /// Quads.
    pub quads: Vec<[u32; 4]>,
}

/// The error writers return for a non-finite vertex `i`.
pub(crate) fn non_finite(i: usize) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidData,
        format!("refusing to write a non-finite vertex (index {i})"),
    )
}
