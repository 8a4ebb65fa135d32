//! Binary glTF 2.0 (`.glb`) writer for meshes: one scene, one node, one mesh primitive with
//! POSITION and NORMAL (f32 VEC3) and u32 triangle indices; quads are split into two triangles
//! along their shorter diagonal ([`FaceMesh::split_triangles`]).
//!
//! Layout (Khronos glTF 2.0 specification, sec. 4.4 "GLB File Format Specification" and 3.6
//! "Binary data storage"): a 12-byte header (magic `glTF`, version 2, total length), a JSON
//! chunk padded with spaces to 4 bytes, a BIN chunk padded with zeros to 4 bytes. Every
//! buffer view starts at a multiple of 4 bytes (all components are 4 bytes wide). The POSITION
//! accessor carries `min`/`max`, computed from the f32 values actually stored, as the
//! specification requires. Normals are area-weighted face normals per vertex, unit length; a
//! vertex used by no face gets +Z (stored +Y) so every stored normal is unit length.
//!
//! Axes: the engine is Z-up, glTF is +Y-up with +Z forward (glTF 2.0 sec. 3.4 "Coordinate
//! System and Units"), so every position and normal is stored as (x, z, -y): a rotation by
//! -90 deg about X (determinant +1), which keeps the winding and the facing of every face.

use super::face_mesh::{FaceMesh, non_finite};
use super::{WriteError, write_atomic_with};
use glam::DVec3;
use std::path::Path;

/// `glTF` in little-endian.
pub const MAGIC: u32 = 0x4654_6C67;
/// Chunk type of the JSON chunk (`JSON`).
pub const CHUNK_JSON: u32 = 0x4E4F_534A;
/// Chunk type of the binary chunk (`BIN\0`).
pub const CHUNK_BIN: u32 = 0x004E_4942;
/// glTF component type FLOAT.
const FLOAT: u32 = 5126;
/// glTF component type UNSIGNED_INT.
const UNSIGNED_INT: u32 = 5125;
/// bufferView target ARRAY_BUFFER.
const ARRAY_BUFFER: u32 = 34962;
/// bufferView target ELEMENT_ARRAY_BUFFER.
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
/// Primitive mode TRIANGLES.
const TRIANGLES: u32 = 4;

/// Engine (Z-up) to glTF (+Y-up) axes: (x, y, z) -> (x, z, -y), a proper rotation about X.
pub fn to_y_up(v: DVec3) -> DVec3 {
    DVec3::new(v.x, v.z, -v.y)
}

/// Write `mesh` as a `.glb` file atomically; non-finite coordinates are refused.
pub fn write_mesh_glb(path: &Path, mesh: &impl FaceMesh) -> Result<(), WriteError> {
    write_atomic_with(path, |w| w.write_all(&encode_glb(mesh)?))
}

/// Per-vertex unit normals: the sum of the (area-weighted) normals of the triangles around
/// each vertex, normalised (Gouraud 1971 with area weights); +Z where a vertex has none.
fn vertex_normals(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<DVec3> {
    let mut n = vec![DVec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|v| positions[v as usize]);
        let w = (b - a).cross(c - a);
        for &v in t {
            n[v as usize] += w;
        }
    }
    n.into_iter()
        .map(|v| v.try_normalize().unwrap_or(DVec3::Z))
        .collect()
}

/// Encode `mesh` as GLB bytes.
pub fn encode_glb(mesh: &impl FaceMesh) -> std::io::Result<Vec<u8>> {
    if let Some(i) = mesh.first_non_finite() {
        return Err(non_finite(i));
    }
    let positions = mesh.positions();
    let triangles = mesh.split_triangles();
    let n = positions.len();
    let normals = vertex_normals(positions, &triangles);
    let mut bin: Vec<u8> = Vec::with_capacity(24 * n + 12 * triangles.len());
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for p in positions {
        for (k, x) in to_y_up(*p).to_array().into_iter().enumerate() {
            let x = x as f32;
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
            bin.extend_from_slice(&x.to_le_bytes());
        }
    }
    let pos_len = bin.len();
    for v in &normals {
        // normalise again in f32 so the stored vector is unit length to f32 precision
        let f = to_y_up(*v).as_vec3().normalize();
        for x in f.to_array() {
            bin.extend_from_slice(&x.to_le_bytes());
        }
    }
    let nrm_len = bin.len() - pos_len;
    for t in &triangles {
        for v in t {
            bin.extend_from_slice(&v.to_le_bytes());
        }
    }
    let idx_len = bin.len() - pos_len - nrm_len;
    if n == 0 {
        (lo, hi) = ([0.0; 3], [0.0; 3]);
    }
    let mut accessors = vec![
        serde_json::json!({
            "bufferView": 0, "componentType": FLOAT, "count": n, "type": "VEC3",
            "min": lo, "max": hi
        }),
        serde_json::json!({"bufferView": 1, "componentType": FLOAT, "count": n, "type": "VEC3"}),
    ];
    let mut views = vec![
        serde_json::json!({"buffer": 0, "byteOffset": 0, "byteLength": pos_len, "target": ARRAY_BUFFER}),
        serde_json::json!({"buffer": 0, "byteOffset": pos_len, "byteLength": nrm_len, "target": ARRAY_BUFFER}),
    ];
    let mut primitive = serde_json::json!({
        "attributes": {"POSITION": 0, "NORMAL": 1},
        "mode": TRIANGLES
    });
    if idx_len > 0 {
        views.push(serde_json::json!({
            "buffer": 0, "byteOffset": pos_len + nrm_len, "byteLength": idx_len,
            "target": ELEMENT_ARRAY_BUFFER
        }));
        accessors.push(serde_json::json!({
            "bufferView": 2, "componentType": UNSIGNED_INT, "count": 3 * triangles.len(),
            "type": "SCALAR"
        }));
        primitive["indices"] = serde_json::json!(2);
    }
    let doc = serde_json::json!({
        "asset": {"version": "2.0", "generator": "deep-trails"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [primitive]}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": views,
        "accessors": accessors
    });
    let mut json = serde_json::to_vec(&doc).map_err(std::io::Error::other)?;
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let total = u32::try_from(total).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("mesh too large for one GLB file ({total} bytes, limit 4 GiB)"),
        )
    })?;
    let mut out = Vec::with_capacity(total as usize);
    for word in [MAGIC, 2, total, json.len() as u32, CHUNK_JSON] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    out.extend_from_slice(&json);
    for word in [bin.len() as u32, CHUNK_BIN] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    out.extend_from_slice(&bin);
    Ok(out)
}
