//! Polylines of Wavefront OBJ files ([`crate::io::obj_read`]), so designers can drive the
//! planes with their own curves (exported from Rhino, Blender...).

use crate::io::obj_read::{ObjData, ObjError, parse_obj, read_obj};
use glam::Vec3;
use std::path::Path;

/// Read the polylines of an OBJ file (metres, as written).
pub fn read_obj_polylines(path: &Path) -> Result<Vec<Vec<Vec3>>, ObjError> {
    polylines(read_obj(path)?, path)
}

/// Parse OBJ bytes; `path` names the file in errors. A file without `l` elements is an error.
pub fn parse_obj_polylines(bytes: &[u8], path: &Path) -> Result<Vec<Vec<Vec3>>, ObjError> {
    polylines(parse_obj(bytes, path)?, path)
}

fn polylines(data: ObjData, path: &Path) -> Result<Vec<Vec<Vec3>>, ObjError> {
    if data.polylines.is_empty() {
        return Err(ObjError::Missing {
            path: path.to_path_buf(),
            what: "polylines",
            key: "l",
            vertices: data.vertices.len(),
            hint: " (curves must be exported as polylines)",
        });
    }
    Ok(data
        .polylines
        .iter()
        .map(|l| {
            l.iter()
                .map(|&i| data.vertices[i as usize].as_vec3())
                .collect()
        })
        .collect())
}
