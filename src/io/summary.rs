//! `summary.json`: one object per stage family that ran, under fixed keys (DESIGN.md §5).

use crate::field::VoxelField;
use crate::sim::{SceneInfo, Seed, StageStats};
use crate::trails::TrailsStats;
use bevy_ecs::prelude::*;
use serde_json::{Map, Value, json};

/// A section contributed by a stage family: its key and how to build it from the world.
pub type Section = (&'static str, fn(&World) -> Option<Value>);

/// The built-in sections, in output order.
pub const SECTIONS: &[Section] = &[
    ("trails", trails_section),
    ("network", network_section),
    ("planes", crate::planes::planes_section),
    ("mesh", mesh_section),
    ("fe", fe_section),
];

/// Build the summary of a finished run. `extra` sections (e.g. `network`) are added after the
/// built-in ones; keys with `None` are left out.
pub fn summary(world: &World, threads: usize, wall_seconds: f64, extra: &[Section]) -> Value {
    let mut m = Map::new();
    let info = world.get_resource::<SceneInfo>();
    m.insert("scene".into(), json!(info.map(|i| i.name.clone())));
    m.insert(
        "seed".into(),
        json!(world.get_resource::<Seed>().map(|s| s.0)),
    );
    m.insert("threads".into(), json!(threads));
    m.insert("wall_seconds".into(), json!(wall_seconds));
    if let Some(stats) = world.get_resource::<StageStats>() {
        m.insert(
            "stages".into(),
            serde_json::to_value(&stats.0).unwrap_or(Value::Null),
        );
    }
    for (key, f) in SECTIONS.iter().chain(extra) {
        if let Some(v) = f(world) {
            m.insert((*key).into(), v);
        }
    }
    Value::Object(m)
}

fn trails_section(world: &World) -> Option<Value> {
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
        .filter(|e| e.contains::<crate::trails::Agent>())
        .count();
    let field_total = world.get_resource::<VoxelField>().map(VoxelField::total);
    Some(json!({
        "agents": agents,
        "steps": stats.steps,
        "agent_steps_per_second": if seconds > 0.0 { stats.agent_steps as f64 / seconds } else { 0.0 },
        "field_total": field_total,
    }))
}

fn network_section(world: &World) -> Option<Value> {
    let n = world.get_resource::<crate::trails::Network>()?;
    serde_json::to_value(&n.0).ok()
}

fn mesh_section(world: &World) -> Option<Value> {
    let m = world.get_resource::<crate::mesh::ShellMesh>()?;
    serde_json::to_value(&m.report).ok()
}

fn fe_section(world: &World) -> Option<Value> {
    Some(
        world
            .get_resource::<crate::fe::StructureResults>()?
            .section(),
    )
}
