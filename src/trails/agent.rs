//! Physarum agent components and the one-agent-per-voxel occupancy grid.

use bevy_ecs::prelude::*;
use glam::Vec3;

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

/// Working arrays of the trails kernels, shared by `Sense`, `Move` and `Deposit` so that each
/// buffer exists once and no step allocates. They are gathered from the components at every
/// system run and written back to them: the components stay the truth, these are never read
/// across systems.
///
/// Why gathered arrays and not per-entity work: the kernels visit agents in an order of their
/// own (voxel order for sensing, parallel chunks for the motor's plan), which a query cannot
/// give; gathering 1 M agents is one linear pass over the component table.
#[derive(Resource, Debug, Default)]
pub(crate) struct AgentScratch {
    /// (position, heading) per agent, in query order.
    pub state: Vec<(Vec3, Vec3)>,
    /// New headings by agent (query order), written by the sensing chunks.
    pub(crate) headings: Vec<super::sense::HeadingSlot>,
    /// Stable id per agent, in query order.
    pub ids: Vec<u64>,
    /// The motor's (from, to) voxel per agent, [`NO_PROBE`] when it needs no occupancy probe.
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
