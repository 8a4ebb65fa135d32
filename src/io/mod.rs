//! Writers and readers: atomic output, OBJ, PLY, STL, glTF, VTK, CSV/JSON.
pub mod atomic;
pub use atomic::{WriteError, write_atomic, write_atomic_with};
