//! Binary STL writer (80-byte header, triangle count, per triangle normal + 3 vertices as f32);
//! quads are split along their shorter diagonal ([`FaceMesh::split_triangles`]).

use super::face_mesh::{FaceMesh, non_finite};
use super::{WriteError, write_atomic_with};
use std::path::Path;

/// Write `mesh` as binary STL atomically; non-finite coordinates are refused.
pub fn write_mesh_stl(path: &Path, mesh: &impl FaceMesh) -> Result<(), WriteError> {
    write_atomic_with(path, |w| w.write_all(&encode_stl(mesh)?))
}

/// Encode `mesh` as binary STL bytes; non-finite coordinates are refused.
pub fn encode_stl(mesh: &impl FaceMesh) -> std::io::Result<Vec<u8>> {
    let positions = mesh.positions();
    let triangles = mesh.split_triangles();
    let mut w = Vec::with_capacity(84 + 50 * triangles.len());
    {
        use std::io::Write;
        if let Some(i) = mesh.first_non_finite() {
            return Err(non_finite(i));
        }
        let mut head = [0u8; 80];
        let tag = b"binary STL written by deep-trails";
        head[..tag.len()].copy_from_slice(tag);
        w.write_all(&head)?;
        w.write_all(&(triangles.len() as u32).to_le_bytes())?;
        for t in &triangles {
            let c = t.map(|v| positions[v as usize]);
            // unit facet normal, right-hand rule over the counter-clockwise corners
            let n = (c[1] - c[0]).cross(c[2] - c[0]).normalize_or_zero();
            for v in std::iter::once(n).chain(c) {
                for x in v.to_array() {
                    w.write_all(&(x as f32).to_le_bytes())?;
                }
            }
            w.write_all(&[0, 0])?;
        }
    }
    Ok(w)
}
