//! The files a scene run writes, built in memory from the final world so that nothing is
//! written unless the whole run succeeded.

use crate::field::VoxelField;
use crate::render::heatmap::{Heatmap, Scale, max_intensity_projection};
use crate::trails::{Cue, Trails};
use bevy_ecs::prelude::*;
use glam::Vec3;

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
    if let Some(net) = world.get_resource::<crate::trails::Network>() {
        let lines: Vec<Vec<Vec3>> = net
            .0
            .graph
            .branches
            .iter()
            .map(|b| b.polyline.iter().map(|p| p.as_vec3()).collect())
            .collect();
        files.push((
            "network.obj".into(),
            super::polyline_obj::polylines_obj(
                "Deep Trails trail network: skeleton branches between nodes (metres)",
                lines.iter().map(|l| (None, l.as_slice())),
            ),
        ));
    }
    if let Some(field) = world.get_resource::<VoxelField>() {
        let cues: Vec<Vec3> = world
            .iter_entities()
            .filter_map(|e| e.get::<Cue>())
            .map(|c| field.to_voxel(c.spec.centre()))
            .collect();
        for (axis, name) in ["x", "y", "z"].iter().enumerate() {
            files.push((
                format!("field_{name}.png"),
                projection_png(field, axis, &cues)?,
            ));
        }
    }
    if let Some(cloud) = world.get_resource::<crate::planes::PointCloud>() {
        let points: Vec<_> = cloud.points.iter().map(|p| p.as_dvec3()).collect();
        let normals: Vec<_> = cloud.normals.iter().map(|n| n.as_dvec3()).collect();
        let mut bytes = Vec::new();
        super::ply::encode_point_cloud(
            &mut bytes,
            &points,
            &normals,
            super::ply::PlyFormat::Binary,
        )
        .map_err(|e| format!("planes.ply: {e}"))?;
        files.push(("planes.ply".into(), bytes));
    }
    if let Some(png) = crate::planes::planes_png(world) {
        files.push(("planes.png".into(), png));
    }
    if let Some(shell) = world.get_resource::<crate::mesh::ShellMesh>() {
        let mut bytes = Vec::new();
        super::ply::encode_mesh(&mut bytes, &shell.mesh, super::ply::PlyFormat::Binary)
            .map_err(|e| format!("mesh.ply: {e}"))?;
        files.push(("mesh.ply".into(), bytes));
        let glb = super::glb::encode_glb(&shell.mesh).map_err(|e| format!("mesh.glb: {e}"))?;
        files.push(("mesh.glb".into(), glb));
        files.push((
            "mesh.png".into(),
            crate::mesh::render::quality_png(
                &shell.mesh,
                &shell.quality,
                &crate::mesh::render::QualityPicture::default(),
            ),
        ));
    }
    if let Some(st) = world.get_resource::<crate::fe::StructureResults>() {
        let fe_files = st
            .results
            .files("fe")
            .map_err(|e| format!("fe outputs: {e}"))?;
        files.extend(fe_files.into_iter().map(|(n, b)| (format!("fe/{n}"), b)));
        files.push((
            "fe/structure.k".into(),
            crate::fe::deck::write_deck(&st.model).into_bytes(),
        ));
        use crate::fe::render::{DeformedOptions, HistoryOptions, deformed_png, history_png};
        let png = deformed_png(&st.results, &DeformedOptions::default())
            .map_err(|e| format!("fe/deformed.png: {e}"))?;
        files.push(("fe/deformed.png".into(), png));
        if !st.results.nodout.is_empty() {
            let png = history_png(&st.results, &HistoryOptions::default())
                .map_err(|e| format!("fe/history.png: {e}"))?;
            files.push(("fe/history.png".into(), png));
        }
    }
    let summary = super::summary::summary(world, threads, wall_seconds, &[]);
    let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    files.push(("summary.json".into(), text.into_bytes()));
    Ok(files)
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
