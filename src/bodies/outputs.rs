//! Files and summary sections of the bodies and ornament stages:
//! - `ornament/network.obj` (the network as polylines, metres) and `ornament/network.png` (the
//!   network on the bare shell's stress), with the `bodies` section;
//! - `ornament/deformation.png` (bare and ornamented side by side) and `ornament/ornamented.k`
//!   (the ornamented model as a keyword deck), with the `ornament` section.

use super::components::{BodyCore, Tentacle, Tip};
use super::network::OrnamentNetwork;
use super::ornament::OrnamentResults;
use super::render::{network_png, side_by_side_png};
use super::steady::BodiesStats;
use crate::fe::StructureResults;
use crate::sim::outputs::{Files, OutputError};
use bevy_ecs::prelude::*;
use serde_json::{Value, json};

/// `ornament/network.obj` and, after a structure stage, `ornament/network.png`.
pub fn network_files(world: &World) -> Result<Option<Files>, OutputError> {
    let Some(net) = world.get_resource::<OrnamentNetwork>() else {
        return Ok(None);
    };
    let lines = net.polylines();
    if lines.iter().flatten().any(|p| !p.is_finite()) {
        return Err(OutputError::invalid(
            "ornament/network.obj",
            "non-finite network point",
        ));
    }
    let header = format!(
        "Deep Trails ornament network: {} lines, {} edges, total length {:.4} m, rib radius {} m",
        lines.len(),
        net.edges.len(),
        net.total_length(),
        net.rib_radius
    );
    let obj = crate::io::polyline_obj::polylines_obj(
        &header,
        lines
            .iter()
            .enumerate()
            .map(|(i, l)| (Some(format!("rib_{i}")), l.as_slice())),
    );
    let mut files = vec![("ornament/network.obj".to_string(), obj)];
    if let Some(st) = world.get_resource::<StructureResults>() {
        let png = network_png(&st.results, net)
            .map_err(|e| OutputError::invalid("ornament/network.png", e))?;
        files.push(("ornament/network.png".into(), png));
    }
    Ok(Some(files))
}

/// `ornament/deformation.png` and `ornament/ornamented.k`.
pub fn ornament_files(world: &World) -> Result<Option<Files>, OutputError> {
    let (Some(orn), Some(st)) = (
        world.get_resource::<OrnamentResults>(),
        world.get_resource::<StructureResults>(),
    ) else {
        return Ok(None);
    };
    let png = side_by_side_png(&st.results, orn)
        .map_err(|e| OutputError::invalid("ornament/deformation.png", e))?;
    Ok(Some(vec![
        ("ornament/deformation.png".into(), png),
        (
            "ornament/ornamented.k".into(),
            crate::fe::deck::write_deck(&orn.model).into_bytes(),
        ),
    ]))
}

/// The `bodies` section: bodies, tentacles, locked tips, network length and shape, steps and
/// the rate (moved to `timing`).
pub fn bodies_section(world: &World) -> Option<Value> {
    let stats = world.get_resource::<BodiesStats>()?;
    let mut world_counts = (0usize, 0usize, 0usize);
    for e in world.iter_entities() {
        if e.contains::<BodyCore>() {
            world_counts.0 += 1;
        }
        if e.contains::<Tentacle>() {
            world_counts.1 += 1;
        }
        if e.get::<Tip>().is_some_and(|t| t.is_locked()) {
            world_counts.2 += 1;
        }
    }
    let net = world.get_resource::<OrnamentNetwork>();
    Some(json!({
        "bodies": world_counts.0,
        "tentacles": world_counts.1,
        "locked_tips": world_counts.2,
        "locked_share": stats.locked_share(),
        "network_length": net.map_or(0.0, |n| n.total_length()),
        "network_edges": net.map_or(0, |n| n.edges.len()),
        "network_components": net.map_or(0, |n| n.components()),
        "network_junctions": net.map_or(0, |n| n.junctions()),
        "steps": stats.steps,
        "seconds": stats.seconds,
        "steps_per_second": if stats.seconds > 0.0 { stats.steps as f64 / stats.seconds } else { 0.0 },
    }))
}

/// The `ornament` section ([`super::ornament::OrnamentSummary`]).
pub fn ornament_section(world: &World) -> Option<Value> {
    serde_json::to_value(&world.get_resource::<OrnamentResults>()?.summary).ok()
}
