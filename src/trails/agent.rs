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

/// Which agent holds each voxel (Jones' exclusion rule): 0 = free, else the agent's
/// [`StableId`](crate::sim::StableId) + 1.
#[derive(Resource, Debug, Clone)]
pub struct Occupancy(pub Vec<u32>);

impl Occupancy {
    /// An empty grid of `n` voxels.
    pub fn new(n: usize) -> Self {
        Self(vec![0; n])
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
