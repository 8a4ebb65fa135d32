//! The files a scene run writes, built in memory from the final world so that nothing is
//! written unless the whole run succeeded.

use crate::field::VoxelField;
use crate::trails::{Cue, Trails};
use bevy_ecs::prelude::*;

/// Output files: (name relative to the output folder, bytes).
pub type Files = Vec<(String, Vec<u8>)>;

/// Every output of a finished run, `summary.json` last.
pub fn collect(world: &World, threads: usize, wall_seconds: f64) -> Result<Files, String> {
    let mut files = Files::new();
    if let Some(field) = world.get_resource::<VoxelField>() {
        if field.values().iter().any(|v| !v.is_finite()) {
            return Err("the field holds non-finite values; nothing written".into());
        }
        let o = field.origin();
        files.push((
            "field.vti".into(),
            super::vti::vti_bytes(
                "attractant",
                field.dims(),
                field.voxel_size(),
                o.to_array(),
                field.values(),
            ),
        ));
    }
    if let Some(trails) = world.get_resource::<Trails>() {
        let lines = trails.paths.iter().flat_map(|(id, segs)| {
            segs.iter()
                .map(move |s| (Some(format!("agent{id}")), s.as_slice()))
        });
        files.push((
            "trails.obj".into(),
            super::polyline_obj::polylines_obj("Deep Trails agent trails (metres)", lines),
        ));
    }
    let _ = world
        .iter_entities()
        .filter(|e| e.contains::<Cue>())
        .count();
    let summary = super::summary::summary(world, threads, wall_seconds, &[]);
    let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    files.push(("summary.json".into(), text.into_bytes()));
    Ok(files)
}
