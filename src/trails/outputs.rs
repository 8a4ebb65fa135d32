//! The trails stage's outputs: field projections with the cues marked, `trails.obj`,
//! `network.obj`, the 3D picture `trails.png` with its surface `trails_iso.ply`, and the
//! `trails` and `network` summary sections.

use super::picture::{TrailsPicture, trails_canvas, trails_surface};
use super::{Agent, Cue, Network, Trails, TrailsStats};
use crate::field::VoxelField;
use crate::io::ply::{PlyFormat, encode_mesh};
use crate::io::polyline_obj::polylines_obj;
use crate::render::heatmap::{Heatmap, Scale, max_intensity_projection};
use crate::sim::StageStats;
use crate::sim::outputs::{Files, OutputError};
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde_json::{Value, json};

/// `trails.obj`: every recorded agent path as polylines named `agent<id>` (metres).
pub fn trails_obj(world: &World) -> Result<Option<Files>, OutputError> {
    let Some(trails) = world.get_resource::<Trails>() else {
        return Ok(None);
    };
    let lines = trails.paths.iter().flat_map(|(id, segs)| {
        segs.iter()
            .map(move |s| (Some(format!("agent{id}")), s.as_slice()))
    });
    let bytes = polylines_obj("Deep Trails agent trails (metres)", lines);
    Ok(Some(vec![("trails.obj".into(), bytes)]))
}

/// `network.obj`: the skeleton branches of the analysed network (metres).
pub fn network_obj(world: &World) -> Result<Option<Files>, OutputError> {
    let Some(net) = world.get_resource::<Network>() else {
        return Ok(None);
    };
    let lines: Vec<Vec<Vec3>> = net
        .0
        .graph
        .branches
        .iter()
        .map(|b| b.polyline.iter().map(|p| p.as_vec3()).collect())
        .collect();
    let bytes = polylines_obj(
        "Deep Trails trail network: skeleton branches between nodes (metres)",
        lines.iter().map(|l| (None, l.as_slice())),
    );
    Ok(Some(vec![("network.obj".into(), bytes)]))
}

/// `field_x.png`, `field_y.png`, `field_z.png`: maximum-intensity projections of the field
/// (linear scale) with the cues marked.
pub fn field_projections(world: &World) -> Result<Option<Files>, OutputError> {
    let Some(field) = world.get_resource::<VoxelField>() else {
        return Ok(None);
    };
    let cues: Vec<Vec3> = world
        .iter_entities()
        .filter_map(|e| e.get::<Cue>())
        .map(|c| field.to_voxel(c.spec.centre()))
        .collect();
    let mut files = Files::new();
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let file = format!("field_{name}.png");
        let png = projection_png(field, axis, &cues).map_err(|e| OutputError::invalid(&file, e))?;
        files.push((file, png));
    }
    Ok(Some(files))
}

/// Maximum-intensity projection of the field along `axis` (linear scale), cues marked.
fn projection_png(field: &VoxelField, axis: usize, cues: &[Vec3]) -> Result<Vec<u8>, String> {
    let dims = field.dims();
    let (img, w, h) =
        max_intensity_projection(field.values(), dims, axis).map_err(|e| e.to_string())?;
    // Pixel coordinates per the orientation table of `render::heatmap`.
    let marks: Vec<(f32, f32)> = cues
        .iter()
        .map(|c| match axis {
            0 => (c.y, dims[2] as f32 - c.z),
            1 => (c.x, dims[2] as f32 - c.z),
            _ => (c.x, dims[1] as f32 - c.y),
        })
        .collect();
    let max = img.iter().copied().fold(0f32, f32::max);
    let along = ["X", "Y", "Z"][axis];
    let scale = (800 / w.max(h)).max(1) as u32;
    let map = Heatmap::new(&img, w, h)
        .map_err(|e| e.to_string())?
        .scale(Scale::Linear)
        .range(0.0, max.max(f32::MIN_POSITIVE))
        .markers(&marks)
        .pixel_size(scale)
        .title(&format!("attractant, max along {along} (cues +)"))
        .label("attractant");
    Ok(map.render().to_png_bytes())
}

/// `trails.png` and `trails_iso.ply`: the field's surface at the network analysis threshold,
/// drawn and as a mesh (see [`super::picture`]); only after a network analysis.
pub fn trails_picture(world: &World) -> Result<Option<Files>, OutputError> {
    let (Some(field), Some(net)) = (
        world.get_resource::<VoxelField>(),
        world.get_resource::<Network>(),
    ) else {
        return Ok(None);
    };
    let cues: Vec<Vec3> = world
        .iter_entities()
        .filter_map(|e| e.get::<Cue>())
        .map(|c| c.spec.centre())
        .collect();
    let surface = trails_surface(field, net.0.threshold);
    let png = trails_canvas(&surface, field, &cues, &TrailsPicture::default()).to_png_bytes();
    let mut ply = Vec::new();
    encode_mesh(&mut ply, &surface, PlyFormat::Binary)
        .map_err(|e| OutputError::encode("trails_iso.ply", e))?;
    Ok(Some(vec![
        ("trails.png".into(), png),
        ("trails_iso.ply".into(), ply),
    ]))
}

/// The `trails` section: `agents`, `steps`, `agent_steps_per_second` (over the trails
/// stages' wall time), `field_total`.
pub fn trails_section(world: &World) -> Option<Value> {
    let stats = world.get_resource::<TrailsStats>()?;
    let stages = world.get_resource::<StageStats>()?;
    let seconds: f64 = stats
        .stages
        .iter()
        .filter_map(|&i| stages.0.get(i))
        .map(|s| s.seconds)
        .sum();
    let agents = world
        .iter_entities()
        .filter(|e| e.contains::<Agent>())
        .count();
    let field_total = world.get_resource::<VoxelField>().map(VoxelField::total);
    Some(json!({
        "agents": agents,
        "steps": stats.steps,
        "agent_steps_per_second": if seconds > 0.0 { stats.agent_steps as f64 / seconds } else { 0.0 },
        "field_total": field_total,
    }))
}

/// The `network` section: the network report (length, junctions, cue tree lengths...).
pub fn network_section(world: &World) -> Option<Value> {
    let n = world.get_resource::<Network>()?;
    serde_json::to_value(&n.0).ok()
}
