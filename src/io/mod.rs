//! Writers and readers: atomic output, OBJ, PLY, STL, glTF, VTK, CSV/JSON.
pub mod atomic;
pub mod glb;
pub mod mesh_read;
pub mod obj;
pub mod obj_read;
pub mod ply;
pub mod stl;
pub use atomic::{WriteError, write_atomic, write_atomic_with};
pub mod polyline_obj;
pub mod scene_outputs;
pub mod summary;
pub mod vti;
