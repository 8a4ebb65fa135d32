//! `Deposit(...)`: agents that moved add chemo-attractant at their voxel (Jones 2010 depT).

use super::agent::{Agent, AgentScratch, Moved, Position};
use crate::field::VoxelField;
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Deposition parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Deposit {
    /// depT: amount added per successful move (Jones 2010) [field units].
    pub amount: f32,
}
}

impl Default for Deposit {
    fn default() -> Self {
        Self { amount: 5.0 }
    }
}

impl SimSystem for Deposit {
    const NAME: &'static str = "Deposit";
    const PHASE: Phase = Phase::Deposit;
    const DOC: &'static str = "Agents that moved deposit depT into their voxel.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![Need {
            what: "physarum agents",
            providers: &["Agents"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.amount.is_finite() && self.amount >= 0.0) {
            return Err(SystemError::invalid("amount", ">= 0", self.amount));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        world.init_resource::<AgentScratch>();
        let amount = self.amount;
        Ok(system(
            move |mut field: ResMut<VoxelField>,
                  mut buffers: ResMut<AgentScratch>,
                  agents: Query<(&Position, &Moved), With<Agent>>| {
                let AgentScratch {
                    voxels, bucketed, ..
                } = &mut *buffers;
                let field = &mut *field;
                voxels.clear();
                voxels.extend(
                    agents
                        .iter()
                        .filter(|(_, m)| m.0)
                        .filter_map(|(p, _)| field.index_of(p.0))
                        .map(|i| i as u32),
                );
                deposit(field.values_mut(), voxels, bucketed, amount);
            },
        ))
    }
}

/// Slabs the field is cut into for parallel deposition (a fixed number, so the work split
/// never depends on the thread count).
const SLABS: usize = 64;

/// Add `amount` at every voxel of `voxels` (a voxel listed twice gets it twice).
///
/// Every deposit adds the same amount, so the order of the additions to one voxel does not
/// change a bit of the sum, and neither does the order between voxels. That lets the voxels
/// be bucketed by slab of the field (a counting sort) and the slabs filled in parallel: each
/// slab is 1/64 to 1/32 of the field, so its random writes hit cache instead of memory, where
/// visiting the agents in id order wrote all over the field. Slabs are a power of two voxels
/// long, so a voxel's slab is a shift, not a division (two per deposit, in the serial part).
pub fn deposit(values: &mut [f32], voxels: &[u32], bucketed: &mut Vec<u32>, amount: f32) {
    let slab = values.len().div_ceil(SLABS).max(1).next_power_of_two();
    let shift = slab.trailing_zeros();
    let mut start = [0usize; SLABS + 1];
    for &v in voxels {
        start[(v as usize >> shift) + 1] += 1;
    }
    for s in 0..SLABS {
        start[s + 1] += start[s];
    }
    bucketed.resize(voxels.len(), 0);
    let mut next = start;
    for &v in voxels {
        let s = v as usize >> shift;
        bucketed[next[s]] = v;
        next[s] += 1;
    }
    values
        .par_chunks_mut(slab)
        .enumerate()
        .for_each(|(s, chunk)| {
            let base = s * slab;
            for &v in &bucketed[start[s]..start[s + 1]] {
                chunk[v as usize - base] += amount;
            }
        });
}
