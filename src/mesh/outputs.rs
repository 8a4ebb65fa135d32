//! The mesh stage's outputs: `mesh.ply`, `mesh.glb`, `mesh.png` (coloured by element
//! quality), and the `mesh` summary section (the stage's report); the isomesh's
//! `isomesh.stl`, `isomesh.glb` and its `isomesh` section.

use super::ShellMesh;
use super::render::{QualityPicture, quality_png};
use crate::io::glb::encode_glb;
use crate::io::ply::{PlyFormat, encode_mesh};
use crate::io::stl::encode_stl;
use crate::sim::outputs::{Files, OutputError};
use bevy_ecs::prelude::*;
use serde_json::Value;

/// `mesh.ply` (binary), `mesh.glb` and `mesh.png` of the shell mesh.
pub fn mesh_files(world: &World) -> Result<Option<Files>, OutputError> {
    let Some(shell) = world.get_resource::<ShellMesh>() else {
        return Ok(None);
    };
    let mut ply = Vec::new();
    encode_mesh(&mut ply, &shell.mesh, PlyFormat::Binary)
        .map_err(|e| OutputError::encode("mesh.ply", e))?;
    let glb = encode_glb(&shell.mesh).map_err(|e| OutputError::encode("mesh.glb", e))?;
    let png = quality_png(&shell.mesh, &shell.quality, &QualityPicture::default());
    Ok(Some(vec![
        ("mesh.ply".into(), ply),
        ("mesh.glb".into(), glb),
        ("mesh.png".into(), png),
    ]))
}

/// The `mesh` section: the mesh stage's report.
pub fn mesh_section(world: &World) -> Option<Value> {
    let m = world.get_resource::<ShellMesh>()?;
    serde_json::to_value(&m.report).ok()
}

/// `isomesh.stl` (binary; unless the stage said `stl: false`) and `isomesh.glb` of the fused
/// shell and ribs.
pub fn isomesh_files(world: &World) -> Result<Option<Files>, OutputError> {
    let Some(iso) = world.get_resource::<super::isomesh::ShellIsomesh>() else {
        return Ok(None);
    };
    let mut files = Vec::new();
    if iso.stl {
        let stl = encode_stl(&iso.mesh).map_err(|e| OutputError::encode("isomesh.stl", e))?;
        files.push(("isomesh.stl".into(), stl));
    }
    let glb = encode_glb(&iso.mesh).map_err(|e| OutputError::encode("isomesh.glb", e))?;
    files.push(("isomesh.glb".into(), glb));
    Ok(Some(files))
}

/// The `isomesh` section: what the isomesh measured.
pub fn isomesh_section(world: &World) -> Option<Value> {
    let m = world.get_resource::<super::isomesh::ShellIsomesh>()?;
    serde_json::to_value(&m.report).ok()
}
