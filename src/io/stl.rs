//! Binary STL writer (80-byte header, triangle count, per triangle normal + 3 vertices as f32);
//! quads are split along their shorter diagonal.

use crate::io::{WriteError, write_atomic_with};
use crate::mesh::PolyMesh;
use std::path::Path;

/// Write `mesh` as binary STL atomically; non-finite coordinates are refused.
pub fn write_mesh_stl(path: &Path, mesh: &PolyMesh) -> Result<(), WriteError> {
    let tri = mesh.triangulated();
    write_atomic_with(path, |w| {
        if let Some(i) = tri.positions.iter().position(|p| !p.is_finite()) {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("refusing to write a non-finite vertex (index {i})"),
            ));
        }
        let mut head = [0u8; 80];
        let tag = b"binary STL written by deep-trails";
        head[..tag.len()].copy_from_slice(tag);
        w.write_all(&head)?;
        w.write_all(&(tri.triangles.len() as u32).to_le_bytes())?;
        for t in 0..tri.triangles.len() {
            let n = tri.normal(t);
            let c = tri.corners(t);
            for v in std::iter::once(n).chain(c) {
                for x in v.to_array() {
                    w.write_all(&(x as f32).to_le_bytes())?;
                }
            }
            w.write_all(&[0, 0])?;
        }
        Ok(())
    })
}
