//! `RecordTrails(...)`: each agent's path as a polyline, handed on as the [`Trails`] resource.

use super::agent::{Agent, Position};
use crate::field::VoxelField;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Phase, StableId};
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Recorded agent paths in world metres: per agent id, one or more polylines (a path is split
/// where the agent wrapped across a periodic face).
#[derive(Resource, Debug, Clone, Default)]
pub struct Trails {
    /// Agent id -> polylines (each at least one point).
    pub paths: BTreeMap<u64, Vec<Vec<Vec3>>>,
}

impl Trails {
    /// All polylines with at least two points, in agent-id order.
    pub fn polylines(&self) -> impl Iterator<Item = &Vec<Vec3>> {
        self.paths.values().flatten().filter(|p| p.len() >= 2)
    }
    /// Number of points recorded for one agent.
    pub fn points_of(&self, id: u64) -> usize {
        self.paths
            .get(&id)
            .map_or(0, |v| v.iter().map(Vec::len).sum())
    }
}

crate::sim_params! {
/// Recording parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RecordTrails {
    /// Sampling interval k [steps].
    pub every: u64,
    /// Cap on points per agent; later samples are dropped [points].
    pub max_points: usize,
    /// Record at most this many agents, spread evenly over the ids [agents].
    pub agents: usize,
}
}

impl Default for RecordTrails {
    fn default() -> Self {
        Self {
            every: 10,
            max_points: 500,
            agents: 2000,
        }
    }
}

impl SimSystem for RecordTrails {
    const NAME: &'static str = "RecordTrails";
    const PHASE: Phase = Phase::Record;
    const DOC: &'static str =
        "Records agent paths as polylines (the Trails hand-off for the planes stage).";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![Need {
            what: "physarum agents",
            providers: &["Agents"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if self.every == 0 || self.max_points < 2 || self.agents == 0 {
            return Err("every >= 1, max_points >= 2 and agents >= 1 are needed".into());
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        world.init_resource::<Trails>();
        let p = self.clone();
        Ok(system(
            move |clock: Res<Clock>,
                  field: Res<VoxelField>,
                  mut trails: ResMut<Trails>,
                  agents: Query<(&StableId, &Position), With<Agent>>| {
                if !(clock.stage_step - 1).is_multiple_of(p.every) {
                    return;
                }
                let n = agents.iter().len().max(1);
                let stride = n.div_ceil(p.agents) as u64;
                // A jump longer than this between samples means the agent wrapped.
                let jump = (p.every as f32 * 4.0 + 2.0) * field.voxel_size();
                for (id, pos) in &agents {
                    if id.0 % stride != 0 {
                        continue;
                    }
                    let w = field.to_world(pos.0);
                    let segs = trails.paths.entry(id.0).or_default();
                    let count: usize = segs.iter().map(Vec::len).sum();
                    if count >= p.max_points {
                        continue;
                    }
                    match segs.last_mut() {
                        Some(seg) if seg.last().is_some_and(|l| l.distance(w) <= jump) => {
                            seg.push(w)
                        }
                        _ => segs.push(vec![w]),
                    }
                }
            },
        ))
    }
}
