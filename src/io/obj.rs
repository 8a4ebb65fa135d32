//! Wavefront OBJ mesh writer (`v x y z` and 1-based `f a b c [d]` lines).

use crate::io::{WriteError, write_atomic_with};
use crate::mesh::PolyMesh;
use std::path::Path;

/// Write `mesh` as OBJ atomically; non-finite coordinates are refused.
pub fn write_mesh_obj(path: &Path, mesh: &PolyMesh) -> Result<(), WriteError> {
    write_atomic_with(path, |w| {
        if let Some(i) = mesh.positions.iter().position(|p| !p.is_finite()) {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("refusing to write a non-finite vertex (index {i})"),
            ));
        }
        writeln!(w, "# written by deep-trails")?;
        for p in &mesh.positions {
            writeln!(w, "v {} {} {}", p.x, p.y, p.z)?;
        }
        for f in mesh.faces() {
            write!(w, "f")?;
            for &v in f {
                write!(w, " {}", v + 1)?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}
