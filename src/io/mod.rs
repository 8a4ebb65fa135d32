//! Writers and readers: atomic output, OBJ, PLY, STL, glTF, VTK, CSV/JSON.
pub mod atomic;
pub use atomic::{WriteError, write_atomic, write_atomic_with};
pub mod polyline_obj;
pub mod scene_outputs;
pub mod summary;
pub mod vti;
