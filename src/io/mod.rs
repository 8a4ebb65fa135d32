//! File formats: atomic output, OBJ, PLY, STL, glTF, VTK. Formats know plain data only
//! (slices, [`FaceMesh`]); each domain builds its own output files with them.
pub mod atomic;
pub mod face_mesh;
pub mod glb;
pub mod hash;
pub mod mesh_read;
pub mod obj;
pub mod obj_read;
pub mod ply;
pub mod stl;
pub mod text;
pub use atomic::{WriteError, write_atomic, write_atomic_with};
pub use face_mesh::{FaceMesh, MeshData};
pub mod polyline_obj;
pub mod stale;
pub mod vti;
