//! `Deposit(...)`: agents that moved add chemo-attractant at their voxel (Jones 2010 depT).

use super::agent::{Agent, AgentScratch, DENSE, Moved, Position, gather};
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
                voxels.clear();
                let grid: &VoxelField = &field;
                for (p, moved) in agents.contiguous_iter().expect(DENSE) {
                    gather(voxels, p.len(), |i| match grid.index_of(p[i].0) {
                        Some(v) if moved[i].0 => v as u32,
                        _ => SKIP,
                    });
                }
                deposit(field.values_mut(), voxels, bucketed, amount);
            },
        ))
    }
}

/// Slabs the field is cut into for parallel deposition (a fixed number, so the work split
/// never depends on the thread count).
const SLABS: usize = 64;

/// A voxel entry of [`deposit`] that adds nothing (an agent that did not move, or is off the
/// grid): the deposit system lists every agent, in parallel, rather than filter them in one
/// serial pass.
pub const SKIP: u32 = u32::MAX;

/// Entries per parallel work item of [`deposit`]'s bucketing (fixed, so the split never
/// depends on the thread count).
const CHUNK: usize = 16384;

/// Add `amount` at every voxel of `voxels` (a voxel listed twice gets it twice; [`SKIP`]
/// entries add nothing). The field must have fewer than `u32::MAX` voxels.
///
/// Every deposit adds the same amount, so the order of the additions to one voxel does not
/// change a bit of the sum, and neither does the order between voxels. That lets the voxels
/// be bucketed by slab of the field (a counting sort) and the slabs filled in parallel: each
/// slab is 1/64 to 1/32 of the field, so its random writes hit cache instead of memory, where
/// visiting the agents in id order wrote all over the field. Slabs are a power of two voxels
/// long, so a voxel's slab is a shift, not a division. Each chunk of [`CHUNK`] entries is
/// bucketed on its own, in parallel, into its own span of `bucketed` (the skipped entries in a
/// last bucket of their own); a slab then takes its bucket from every chunk's span, found by
/// binary search since a span is sorted by bucket. No pass over all entries is serial; a
/// single chunk is added directly.
pub fn deposit(values: &mut [f32], voxels: &[u32], bucketed: &mut Vec<u32>, amount: f32) {
    if voxels.len() <= CHUNK {
        // One chunk is added on the calling thread, without buckets: no hand-off to the pool
        // for small populations, whose deposits are few.
        for &v in voxels.iter().filter(|&&v| v != SKIP) {
            values[v as usize] += amount;
        }
        return;
    }
    let slab = values.len().div_ceil(SLABS).max(1).next_power_of_two();
    let shift = slab.trailing_zeros();
    let bucket = |v: u32| {
        if v == SKIP {
            SLABS
        } else {
            v as usize >> shift
        }
    };
    // Each chunk's entries in bucket order (stable), into its own span.
    bucketed.resize(voxels.len(), 0);
    bucketed
        .par_chunks_mut(CHUNK)
        .zip(voxels.par_chunks(CHUNK))
        .for_each(|(span, chunk)| {
            // next[b + 1] counts bucket b's entries, then next[b] is where its next one goes.
            let mut next = [0usize; SLABS + 2];
            for &v in chunk {
                next[bucket(v) + 1] += 1;
            }
            for b in 0..=SLABS {
                next[b + 1] += next[b];
            }
            for &v in chunk {
                let b = bucket(v);
                span[next[b]] = v;
                next[b] += 1;
            }
        });
    let bucketed = &bucketed[..];
    values
        .par_chunks_mut(slab)
        .enumerate()
        .for_each(|(s, values)| {
            let base = s * slab;
            for span in bucketed.chunks(CHUNK) {
                let from = span.partition_point(|&v| bucket(v) < s);
                let to = from + span[from..].partition_point(|&v| bucket(v) == s);
                for &v in &span[from..to] {
                    values[v as usize - base] += amount;
                }
            }
        });
}
