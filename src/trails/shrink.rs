//! `Shrink(...)`: population shrinkage, removing agents at random down to a target count over
//! a step window. A fixed population leaves an X with a fat centre between four cues; shrinking
//! it (3600 -> 1200 agents between steps 1000 and 4000, after Jones' population adaptation,
//! Natural Computing 2011)
//! lets the network relax to the Steiner double-Y.

use super::agent::{Agent, Occupancy, Position};
use crate::field::VoxelField;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Phase, Seed, StableId, StreamRng};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Shrinkage parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Shrink {
    /// First step (of the stage) of the window [steps].
    pub from_step: u64,
    /// Last step of the window [steps].
    pub to_step: u64,
    /// Agents left at the end of the window [agents].
    pub to_count: usize,
}
}

impl Default for Shrink {
    fn default() -> Self {
        Self {
            from_step: 1000,
            to_step: 4000,
            to_count: 1200,
        }
    }
}

impl SimSystem for Shrink {
    const NAME: &'static str = "Shrink";
    const PHASE: Phase = Phase::End;
    const DOC: &'static str = "Removes random agents, linearly down to `to_count` between two steps (population shrinkage).";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![Need {
            what: "physarum agents",
            providers: &["Agents"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if self.to_step <= self.from_step {
            return Err(SystemError::invalid(
                "to_step",
                format!("after from_step ({})", self.from_step),
                self.to_step,
            ));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        let p = self.clone();
        let mut start_count: Option<usize> = None;
        Ok(system(
            move |mut commands: Commands,
                  clock: Res<Clock>,
                  seed: Res<Seed>,
                  field: Res<VoxelField>,
                  occupancy: Option<ResMut<Occupancy>>,
                  agents: Query<(Entity, &StableId, &Position), With<Agent>>| {
                let s = clock.stage_step;
                if s < p.from_step || s > p.to_step {
                    return;
                }
                let n = agents.iter().len();
                let n0 = *start_count.get_or_insert(n);
                if n0 <= p.to_count {
                    return;
                }
                let f = (s - p.from_step) as f64 / (p.to_step - p.from_step) as f64;
                let target = n0 - ((n0 - p.to_count) as f64 * f).round() as usize;
                if n <= target {
                    return;
                }
                // Each agent has a fixed random rank; the lowest ranks go first, so who is
                // removed depends only on the seed and the ids.
                let mut ranked: Vec<(u64, u64, Entity, usize)> = agents
                    .iter()
                    .map(|(e, id, pos)| {
                        let rank = StreamRng::new(seed.0, id.0, u64::MAX).next_u64();
                        (rank, id.0, e, field.index_of(pos.0).unwrap_or(usize::MAX))
                    })
                    .collect();
                ranked.sort_unstable();
                let mut occ = occupancy;
                for &(_, _, e, v) in &ranked[..n - target] {
                    if let Some(o) = occ.as_deref_mut()
                        && v < o.0.len()
                    {
                        o.0[v] = 0;
                    }
                    commands.entity(e).despawn();
                }
            },
        ))
    }
}
