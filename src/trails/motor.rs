//! `Move(...)`: the motor stage of Jones (2010): step forward if the target voxel is free,
//! otherwise stay and pick a random heading; with probability pCD take a random heading instead.

use super::agent::{
    Agent, AgentScratch, DENSE, Heading, IN_VOXEL, Moved, NO_PROBE, Occupancy, Position,
    TrailsStats, gather, set_changed,
};
use crate::field::VoxelField;
use crate::sim::in_order::fill_then_consume_in_order;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Phase, Seed, StableId, StreamRng};
use bevy_ecs::change_detection::{ContiguousMut, Tick};
use bevy_ecs::prelude::*;
use glam::Vec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What an agent does at the faces of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Border {
    /// Reappear on the opposite face.
    Wrap,
    /// Stay inside and pick a random heading (Physarealm border type 0).
    #[default]
    Clamp,
    /// Mirror the heading at the face.
    Reflect,
}

crate::sim_params! {
/// Motor parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Move {
    /// Step size SS, in (0, 4] [voxels/step].
    pub step: f32,
    /// Probability pCD of a random change of direction instead of moving [1].
    pub random_turn: f32,
    /// Border policy: Wrap, Clamp (random turn) or Reflect [-].
    pub border: Border,
}
}

impl Default for Move {
    fn default() -> Self {
        Self {
            step: 1.0,
            random_turn: 0.0,
            border: Border::Clamp,
        }
    }
}

impl SimSystem for Move {
    const NAME: &'static str = "Move";
    const PHASE: Phase = Phase::Integrate;
    const DOC: &'static str =
        "Agents step forward into free voxels (one agent per voxel, Jones 2010 motor stage).";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![Need {
            what: "physarum agents",
            providers: &["Agents"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.step > 0.0 && self.step <= 4.0) {
            return Err(SystemError::invalid("step", "in (0, 4] voxels", self.step));
        }
        if !(0.0..=1.0).contains(&self.random_turn) {
            return Err(SystemError::invalid(
                "random_turn",
                "a probability in [0, 1]",
                self.random_turn,
            ));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        world.init_resource::<TrailsStats>();
        world.init_resource::<AgentScratch>();
        let p = self.clone();
        let mut by_id: Vec<u32> = Vec::new();
        let mut by_id_of: Vec<u64> = Vec::new();
        Ok(system(
            move |field: Res<VoxelField>,
                  occupancy: Option<ResMut<Occupancy>>,
                  seed: Res<Seed>,
                  clock: Res<Clock>,
                  mut stats: ResMut<TrailsStats>,
                  mut buffers: ResMut<AgentScratch>,
                  mut agents: Query<AgentMut, With<Agent>>| {
                let Some(mut occ) = occupancy else { return };
                let AgentScratch {
                    ids, probes, flags, ..
                } = &mut *buffers;
                let (seed, step) = (seed.0, clock.step);
                // Whether the table is in stable-id order, the order of the occupancy probes.
                let mut sorted = true;
                let mut last: Option<StableId> = None;
                let mut n = 0;
                for (id, ..) in agents.contiguous_iter().expect(DENSE) {
                    let ascending = if id.len() <= CHUNK {
                        id.is_sorted_by(|a, b| a < b)
                    } else {
                        id.par_windows(2).all(|w| w[0] < w[1])
                    };
                    sorted &= ascending && last.zip(id.first()).is_none_or(|(l, f)| l < *f);
                    last = id.last().copied().or(last);
                    n += id.len();
                }
                // 1. Every agent's plan, in parallel: it depends only on the agent, read from
                // its components in place.
                let tables: Vec<_> = agents
                    .contiguous_iter()
                    .expect(DENSE)
                    .map(|(id, pos, h, _)| (id, pos, h))
                    .collect();
                let starts: Vec<usize> = tables
                    .iter()
                    .scan(0, |at, t| {
                        let first = *at;
                        *at += t.0.len();
                        Some(first)
                    })
                    .collect();
                // The plans of rows `first..` (in table order, across the tables) into `out`:
                // the table is found once per chunk and followed row by row.
                let fill = |first: usize, out: &mut [[u32; 2]]| {
                    let mut t = starts.partition_point(|&s| s <= first) - 1;
                    for (k, o) in out.iter_mut().enumerate() {
                        let i = first + k;
                        while starts.get(t + 1).is_some_and(|&s| s <= i) {
                            t += 1;
                        }
                        let (id, pos, h) = tables[t];
                        let r = i - starts[t];
                        let mut rng = StreamRng::new(seed, id[r].0, step);
                        *o = match plan(&p, &field, pos[r].0, h[r].0, &mut rng) {
                            Plan::Probe { from, to, .. } => [from as u32, to as u32],
                            Plan::Done(_, _, true) => IN_VOXEL,
                            Plan::Done(..) => [NO_PROBE; 2],
                        };
                    }
                };
                probes.clear();
                probes.resize(n, [NO_PROBE; 2]);
                flags.clear();
                flags.resize(n, false);
                // 2. The occupancy probes one agent at a time in stable-id order: who takes a
                // contested voxel never depends on scheduling. Only this loop is serial; the
                // grid is a bitmap, so it stays in cache (prefetching the words of the agent 16
                // places ahead was measured: 10 % more main-thread time, no gain).
                let mut probe = |i: usize, [from, to]: [u32; 2]| {
                    if from != NO_PROBE {
                        flags[i] = occ.try_move(from as usize, to as usize);
                    }
                };
                if sorted {
                    // Table order is probe order: each chunk of plans is probed as soon as it
                    // is made, while the pool plans the chunks after it.
                    fill_then_consume_in_order(probes, CHUNK, fill, |first, done| {
                        for (k, &pr) in done.iter().enumerate() {
                            probe(first + k, pr);
                        }
                    });
                } else {
                    probes
                        .par_chunks_mut(CHUNK)
                        .enumerate()
                        .for_each(|(c, out)| fill(c * CHUNK, out));
                    // Despawns (population shrinkage) reorder the component table; the id
                    // order is then sorted once and kept while the table holds the same agents.
                    ids.clear();
                    for (id, ..) in agents.contiguous_iter().expect(DENSE) {
                        gather(ids, id.len(), |i| id[i].0);
                    }
                    if by_id_of.as_slice() != ids.as_slice() {
                        by_id.clear();
                        by_id.extend(0..n as u32);
                        by_id.sort_unstable_by_key(|&i| ids[i as usize]);
                        by_id_of.clone_from(ids);
                    }
                    for &i in by_id.iter() {
                        probe(i as usize, probes[i as usize]);
                    }
                }
                drop(tables);
                // 3. Every agent's outcome, in parallel, written into its components: the plan
                // again (it is a pure function of the agent and its stream) resolved by the
                // probe. A step into a free voxel or within the agent's own voxel takes the
                // plan's target and heading, which are [`advance`]'s: no stream, no voxel
                // lookups.
                let size = grid_size(&field);
                let mut at = 0;
                for (id, pos, h, moved) in agents.contiguous_iter_mut().expect(DENSE) {
                    let rows = at..at + id.len();
                    let (probes, flags) = (&probes[rows.clone()], &flags[rows]);
                    at += id.len();
                    write_outcomes((pos, h, moved), |i, pos, h| {
                        let (pr, taken) = (probes[i], flags[i]);
                        let moves = (pr[0] != NO_PROBE && !taken) || pr == IN_VOXEL;
                        match advance(&p, size, pos, h) {
                            Ok((target, h)) if moves => (target, h, true),
                            _ => {
                                let mut rng = StreamRng::new(seed, id[i].0, step);
                                let plan = plan(&p, &field, pos, h, &mut rng);
                                resolve(plan, pos, taken, &mut rng)
                            }
                        }
                    });
                }
                stats.agent_steps += n as u64;
                stats.steps += 1;
                if stats.stages.last() != Some(&clock.stage) {
                    stats.stages.push(clock.stage);
                }
            },
        ))
    }
}

/// Agents per parallel work item (fixed, so the split never depends on the thread count).
const CHUNK: usize = 4096;

/// The components of one table's agents: position, heading and whether it moved.
type Columns<'w> = (
    ContiguousMut<'w, Position>,
    ContiguousMut<'w, Heading>,
    ContiguousMut<'w, Moved>,
);

/// Writes `outcome(row, position, heading)` = (position, heading, moved) of every row of one
/// table into its components wherever it differs from the stored value, marking just those
/// changed at the system's tick (as [`write_back`](super::agent::write_back) does), in
/// parallel chunks of rows. The position and heading are read from the same rows: the
/// components are updated in place, without copies of the agents' state.
fn write_outcomes(
    (pos, h, moved): Columns<'_>,
    outcome: impl Fn(usize, Vec3, Vec3) -> (Vec3, Vec3, bool) + Sync,
) {
    let now = pos.this_run_tick();
    let (pv, mut pt) = ContiguousMut::bypass_change_detection_split(pos);
    let (hv, mut ht) = ContiguousMut::bypass_change_detection_split(h);
    let (mv, mut mt) = ContiguousMut::bypass_change_detection_split(moved);
    let rows = |first: usize,
                (pv, pt): (&mut [Position], &mut [Tick]),
                (hv, ht): (&mut [Heading], &mut [Tick]),
                (mv, mt): (&mut [Moved], &mut [Tick])| {
        for k in 0..pv.len() {
            let (p, hd, m) = outcome(first + k, pv[k].0, hv[k].0);
            set_changed(&mut pv[k], &mut pt[k], Position(p), now);
            set_changed(&mut hv[k], &mut ht[k], Heading(hd), now);
            set_changed(&mut mv[k], &mut mt[k], Moved(m), now);
        }
    };
    let (pt, ht, mt) = (pt.changed_mut(), ht.changed_mut(), mt.changed_mut());
    if pv.len() <= CHUNK {
        // one chunk: no hand-off to the pool (see `gather`)
        rows(0, (pv, pt), (hv, ht), (mv, mt));
        return;
    }
    pv.par_chunks_mut(CHUNK)
        .zip(pt.par_chunks_mut(CHUNK))
        .zip(hv.par_chunks_mut(CHUNK).zip(ht.par_chunks_mut(CHUNK)))
        .zip(mv.par_chunks_mut(CHUNK).zip(mt.par_chunks_mut(CHUNK)))
        .enumerate()
        .for_each(|(c, ((p, h), m))| rows(c * CHUNK, p, h, m));
}

/// The query data the motor stage writes.
pub type AgentMut = (
    &'static StableId,
    &'static mut Position,
    &'static mut Heading,
    &'static mut Moved,
);

/// What one agent's motor step comes to before the occupancy grid is looked at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Plan {
    /// Decided without the grid: (position, heading, moved). `moved` only for a step within
    /// the agent's voxel, whose position and heading are then [`advance`]'s.
    Done(Vec3, Vec3, bool),
    /// Step from voxel `from` to `target` (in voxel `to`, another voxel) with heading `heading`
    /// if `to` is free; otherwise stay and take a random heading.
    Probe {
        /// The agent's voxel.
        from: usize,
        /// The target's voxel.
        to: usize,
        /// Position after the step.
        target: Vec3,
        /// Heading after the step (mirrored by `Reflect`).
        heading: Vec3,
    },
}

/// One agent's motor plan (Jones 2010 motor stage, borders after Physarealm): the random
/// change of direction, the border policy and the domain mask, all but the occupancy test.
/// Always inlined, as [`advance`]: the caller reads only part of the returned plan.
#[inline(always)]
pub fn plan(p: &Move, field: &VoxelField, pos: Vec3, heading: Vec3, rng: &mut StreamRng) -> Plan {
    if p.random_turn > 0.0 && rng.f32() < p.random_turn {
        return Plan::Done(pos, rng.unit_vec3(), false);
    }
    let (target, h) = match advance(p, grid_size(field), pos, heading) {
        Ok(step) => step,
        Err(Stop::Turn) => return Plan::Done(pos, rng.unit_vec3(), false),
        Err(Stop::Stay(h)) => return Plan::Done(pos, h, false),
    };
    let (Some(from), Some(to)) = (field.index_of(pos), field.index_of(target)) else {
        return Plan::Done(pos, rng.unit_vec3(), false);
    };
    if !field.is_inside(to) {
        return Plan::Done(pos, rng.unit_vec3(), false);
    }
    if to == from {
        return Plan::Done(target, h, true);
    }
    Plan::Probe {
        from,
        to,
        target,
        heading: h,
    }
}

/// The grid's size per axis [voxels].
fn grid_size(field: &VoxelField) -> Vec3 {
    let dims = field.dims();
    Vec3::new(dims[0] as f32, dims[1] as f32, dims[2] as f32)
}

/// Why [`advance`] ends the step at a face without a target.
enum Stop {
    /// `Clamp`: stay and take a random heading.
    Turn,
    /// `Reflect` with the mirrored step still off the grid: stay with this heading.
    Stay(Vec3),
}

/// The step of [`plan`] from `pos` along `heading` under the border policy (grid of `size`
/// voxels per axis): the target and the heading after it, before the grid's voxels are looked
/// at. A [`Plan::Probe`] holds exactly these.
// Always inlined: out of line, its `Result` came back through the stack and the caller's
// wider reloads of the narrower stores stalled on store forwarding (a third of `plan`'s time).
#[inline(always)]
fn advance(p: &Move, size: Vec3, pos: Vec3, heading: Vec3) -> Result<(Vec3, Vec3), Stop> {
    let mut target = pos + heading * p.step;
    let mut h = heading;
    let outside = target.cmplt(Vec3::ZERO) | target.cmpge(size);
    if outside.any() {
        match p.border {
            Border::Wrap => {
                target = target.rem_euclid(size);
                // rem_euclid can round up to the size itself for tiny negatives.
                target = target.min(size - Vec3::splat(1e-3));
            }
            Border::Clamp => return Err(Stop::Turn),
            Border::Reflect => {
                for a in 0..3 {
                    if target[a] < 0.0 || target[a] >= size[a] {
                        h[a] = -h[a];
                    }
                }
                target = pos + h * p.step;
                if (target.cmplt(Vec3::ZERO) | target.cmpge(size)).any() {
                    return Err(Stop::Stay(h));
                }
            }
        }
    }
    Ok((target, h))
}

/// The outcome of a plan made at `pos` once the probe is known (`taken`: the target voxel was
/// held); `rng` is the stream the plan drew from.
#[inline]
pub fn resolve(plan: Plan, pos: Vec3, taken: bool, rng: &mut StreamRng) -> (Vec3, Vec3, bool) {
    match plan {
        Plan::Done(p, h, m) => (p, h, m),
        Plan::Probe { .. } if taken => (pos, rng.unit_vec3(), false),
        Plan::Probe {
            target, heading, ..
        } => (target, heading, true),
    }
}

/// One agent's motor step: returns (position, heading, moved). Updates the occupancy grid.
/// The system does the same in three passes (plan, probe, resolve) over all agents.
pub fn motor(
    p: &Move,
    field: &VoxelField,
    occ: &mut Occupancy,
    pos: Vec3,
    heading: Vec3,
    rng: &mut StreamRng,
) -> (Vec3, Vec3, bool) {
    let pl = plan(p, field, pos, heading, rng);
    let taken = match pl {
        Plan::Probe { from, to, .. } => occ.try_move(from, to),
        Plan::Done(..) => false,
    };
    resolve(pl, pos, taken, rng)
}
