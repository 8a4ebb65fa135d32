//! Physarum agent components and the one-agent-per-voxel occupancy grid.

use bevy_ecs::change_detection::Tick;
use bevy_ecs::prelude::*;
use glam::Vec3;
use rayon::prelude::*;

/// Marks a physarum agent.
#[derive(Component, Debug, Clone, Copy, Default)]
pub struct Agent;

/// Position in continuous voxel coordinates (`[0, n)` per axis; see [`VoxelField`](crate::field::VoxelField)).
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct Position(pub Vec3);

/// Unit heading.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct Heading(pub Vec3);

/// Whether the agent moved in this step's motor phase (it then deposits).
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Moved(pub bool);

/// Which voxels hold an agent (Jones' exclusion rule: one agent per voxel), one bit per voxel.
///
/// A bit rather than the holder's id: nothing asks who holds a voxel, only whether it is free,
/// and at 256^3 voxels the bitmap is 2 MiB (it stays in cache while the motor probes it in
/// random order) where a `u32` per voxel was 64 MiB.
#[derive(Resource, Debug, Clone)]
pub struct Occupancy {
    bits: Vec<u64>,
    len: usize,
}

impl Occupancy {
    /// An empty grid of `n` voxels.
    pub fn new(n: usize) -> Self {
        Self {
            bits: vec![0; n.div_ceil(64)],
            len: n,
        }
    }
    /// Number of voxels.
    pub fn len(&self) -> usize {
        self.len
    }
    /// True for a grid without voxels.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// Whether voxel `i` holds an agent.
    #[inline]
    pub fn is_set(&self, i: usize) -> bool {
        self.bits[i >> 6] >> (i & 63) & 1 != 0
    }
    /// Mark voxel `i` as held.
    #[inline]
    pub fn set(&mut self, i: usize) {
        self.bits[i >> 6] |= 1 << (i & 63);
    }
    /// Mark voxel `i` as free.
    #[inline]
    pub fn clear(&mut self, i: usize) {
        self.bits[i >> 6] &= !(1 << (i & 63));
    }
    /// The motor stage's occupancy probe (Jones 2010: one agent per voxel): move an agent from
    /// voxel `from` to voxel `to` if `to` is free, and return whether `to` was held (then
    /// nothing changes).
    #[inline]
    pub fn try_move(&mut self, from: usize, to: usize) -> bool {
        let taken = self.is_set(to);
        if !taken {
            self.clear(from);
            self.set(to);
        }
        taken
    }
    /// Number of held voxels.
    pub fn count(&self) -> usize {
        self.bits.iter().map(|w| w.count_ones() as usize).sum()
    }
}

/// Counters for the summary: agent-steps taken and the stages they were taken in.
#[derive(Resource, Debug, Clone, Default)]
pub struct TrailsStats {
    /// Sum over steps of the number of agents stepped.
    pub agent_steps: u64,
    /// Steps in which agents moved.
    pub steps: u64,
    /// Indices of the stages in which agents moved.
    pub stages: Vec<usize>,
}

/// Rows per parallel work item of [`gather`] and [`write_back`] (fixed, so the split never
/// depends on the thread count).
const ROWS: usize = 4096;

/// Message of the panic when the agents' components are not all in tables.
pub(crate) const DENSE: &str = "agent components are table-stored (dense queries)";

/// Appends `f(i)` for `i` in `0..len` (the rows of one table) to `out`, in parallel chunks:
/// what a serial pass over the query would collect, in the same order.
pub(crate) fn gather<T: Clone + Default + Send>(
    out: &mut Vec<T>,
    len: usize,
    f: impl Fn(usize) -> T + Sync,
) {
    if len <= ROWS {
        // one chunk: no hand-off to the pool (a wake-up and a wait from the calling thread,
        // which dominates small populations stepped thousands of times)
        out.extend((0..len).map(f));
        return;
    }
    let at = out.len();
    out.resize(at + len, T::default());
    out[at..]
        .par_chunks_mut(ROWS)
        .enumerate()
        .for_each(|(c, chunk)| {
            for (k, x) in chunk.iter_mut().enumerate() {
                *x = f(c * ROWS + k);
            }
        });
}

/// Writes `new(i)` into row `i` of one table's `column` wherever it differs from the stored
/// value, and marks just those components changed at the system's tick, as writing through
/// `Mut` where the value differs does; in parallel chunks of rows. The components are the
/// truth of the agents' state: this is how the kernels' results reach them.
pub(crate) fn write_back<T: PartialEq + Send>(
    column: ContiguousMut<'_, T>,
    new: impl Fn(usize) -> T + Sync,
) {
    let this_run = column.this_run_tick();
    let (values, mut ticks) = ContiguousMut::bypass_change_detection_split(column);
    let write = |values: &mut [T], ticks: &mut [Tick], first: usize| {
        for (k, (v, t)) in values.iter_mut().zip(ticks).enumerate() {
            set_changed(v, t, new(first + k), this_run);
        }
    };
    if values.len() <= ROWS {
        // one chunk: no hand-off to the pool (see `gather`)
        write(values, ticks.changed_mut(), 0);
        return;
    }
    values
        .par_chunks_mut(ROWS)
        .zip(ticks.changed_mut().par_chunks_mut(ROWS))
        .enumerate()
        .for_each(|(c, (values, ticks))| write(values, ticks, c * ROWS));
}

/// Writes `x` into `v` where it differs from the stored value and then stamps the
/// component's changed `tick` with `now`: what writing through `Mut` where the value differs
/// does.
#[inline]
pub(crate) fn set_changed<T: PartialEq>(v: &mut T, tick: &mut Tick, x: T, now: Tick) {
    if *v != x {
        *v = x;
        *tick = now;
    }
}

/// Working arrays of the trails kernels, shared by `Sense`, `Move` and `Deposit` so that each
/// buffer exists once and no step allocates. They are made from the components at every
/// system run, and results reach the components by writing back to them: the components
/// stay the truth, these are never read across systems.
///
/// Why gathered arrays and not per-entity work: sensing visits agents in an order of its own
/// (voxel order), which a query cannot give; gathering 1 M agents is one linear pass over the
/// component table's columns, split into parallel chunks ([`gather`]), and so is the
/// write-back ([`write_back`]). The motor visits agents in table order, so it reads and
/// writes the columns in place and keeps only its per-agent probes and flags here.
#[derive(Resource, Debug, Default)]
pub(crate) struct AgentScratch {
    /// (position, heading) per agent, in query order.
    pub state: Vec<(Vec3, Vec3)>,
    /// New headings by agent (query order), written by the sensing chunks.
    pub(crate) headings: Vec<super::sense::HeadingSlot>,
    /// Stable id per agent, in query order (gathered by the motor only when the table is not
    /// in id order).
    pub ids: Vec<u64>,
    /// The motor's (from, to) voxel per agent, [`NO_PROBE`] when it needs no occupancy probe
    /// ([`IN_VOXEL`] for a step within the agent's voxel).
    pub probes: Vec<[u32; 2]>,
    /// Per agent: the motor's probe found the target voxel taken; then whether it moved.
    pub flags: Vec<bool>,
    /// Voxel indices (deposits).
    pub voxels: Vec<u32>,
    /// Voxel indices bucketed by slab (deposits).
    pub bucketed: Vec<u32>,
}

/// Marks an agent whose motor step does not probe the occupancy grid.
pub(crate) const NO_PROBE: u32 = u32::MAX;

/// The motor's probe entry of an agent whose step stays within its own voxel: no probe, and
/// it moves to the step's target ([`Plan::Done`](super::motor::Plan::Done) with `moved`).
pub(crate) const IN_VOXEL: [u32; 2] = [NO_PROBE, 0];
