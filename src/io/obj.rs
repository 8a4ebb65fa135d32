//! Wavefront OBJ mesh writer (`v x y z` and 1-based `f a b c [d]` lines).

use super::face_mesh::{FaceMesh, non_finite};
use super::{WriteError, write_atomic_with};
use std::path::Path;

/// Write `mesh` as OBJ atomically; non-finite coordinates are refused.
pub fn write_mesh_obj(path: &Path, mesh: &impl FaceMesh) -> Result<(), WriteError> {
    write_atomic_with(path, |w| {
        if let Some(i) = mesh.first_non_finite() {
            return Err(non_finite(i));
        }
        writeln!(w, "# written by deep-trails")?;
        for p in mesh.positions() {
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
