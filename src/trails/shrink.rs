//! `Shrink(...)`: population shrinkage, removing agents at random down to a target count over
//! a step window. A fixed population leaves an X with a fat centre between four cues; shrinking
//! it (3600 -> 1200 agents between steps 1000 and 4000, after Jones' population adaptation,
//! Natural Computing 2011) lets the network relax to the Steiner double-Y.

use super::agent::{Agent, Occupancy, Position};
use super::cue::Cue;
use super::layout::{CueLayout, SHRINK_TO};
use crate::field::VoxelField;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Fault, Phase, Seed, StableId, StreamRng};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Shrinkage parameters. Omitted values follow the cue layout (see
/// [`CueLayout`](super::layout::CueLayout)): the window is 1/6 to 2/3 of the layout's run
/// length (25 steps per voxel of the cues' spanning tree length), and a third of the
/// population at the window's start is left at its end.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Shrink {
    /// First step (of the stage) of the window; omitted: from the cue layout [steps].
    pub from_step: Option<u64>,
    /// Last step of the window; omitted: from the cue layout [steps].
    pub to_step: Option<u64>,
    /// Agents left at the end of the window; omitted: a third of those at its start [agents].
    pub to_count: Option<usize>,
}
}

/// The window and target of a [`Shrink`] once the layout defaults are filled in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Resolved {
    from_step: u64,
    to_step: u64,
    to_count: Option<usize>,
}

impl Shrink {
    /// Fill the omitted window ends from the cue layout.
    fn resolve(&self, layout: &CueLayout) -> Result<Resolved, String> {
        let [from, to] = layout.shrink_window();
        let r = Resolved {
            from_step: self.from_step.unwrap_or(from),
            to_step: self.to_step.unwrap_or(to),
            to_count: self.to_count,
        };
        if r.to_step <= r.from_step {
            return Err(format!(
                "to_step ({}) must be after from_step ({})",
                r.to_step, r.from_step
            ));
        }
        Ok(r)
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
        if let (Some(a), Some(b)) = (self.from_step, self.to_step)
            && b <= a
        {
            return Err(SystemError::invalid(
                "to_step",
                format!("after from_step ({a})"),
                b,
            ));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        let spec = self.clone();
        let mut resolved: Option<Resolved> = None;
        let mut start_count: Option<usize> = None;
        Ok(system(
            move |mut commands: Commands,
                  mut fault: ResMut<Fault>,
                  cues: Query<(&StableId, &Cue)>,
                  clock: Res<Clock>,
                  seed: Res<Seed>,
                  field: Res<VoxelField>,
                  occupancy: Option<ResMut<Occupancy>>,
                  agents: Query<(Entity, &StableId, &Position), With<Agent>>| {
                if clock.stage_step == 1 {
                    resolved = None;
                    start_count = None;
                }
                let p = match resolved {
                    Some(p) => p,
                    None => {
                        let layout = CueLayout::of_cues(&field, &cues);
                        match spec.resolve(&layout) {
                            Ok(p) => *resolved.insert(p),
                            Err(e) => {
                                fault.raise(format!("Shrink: {e}"));
                                return;
                            }
                        }
                    }
                };
                let s = clock.stage_step;
                if s < p.from_step || s > p.to_step {
                    return;
                }
                let n = agents.iter().len();
                let n0 = *start_count.get_or_insert(n);
                let to_count = p
                    .to_count
                    .unwrap_or((n0 as f64 * SHRINK_TO).round() as usize);
                if n0 <= to_count {
                    return;
                }
                let f = (s - p.from_step) as f64 / (p.to_step - p.from_step) as f64;
                let target = n0 - ((n0 - to_count) as f64 * f).round() as usize;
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
                        && v < o.len()
                    {
                        o.clear(v);
                    }
                    commands.entity(e).despawn();
                }
            },
        ))
    }
}
