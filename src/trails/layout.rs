//! Defaults that follow the cue layout: how many agents, where they start, when the
//! population shrinks and how long a stage runs, derived from the cues and the field so that a
//! user who only moves the cues still gets a converged network. Explicit values in a scene win.
//!
//! Every rule is in units of the cue layout's minimum spanning tree length `M` (voxels): the
//! network the agents must build is between the Steiner length and `M` (at least
//! `sqrt(3) / 2 M` in the plane, Gilbert & Pollak 1968), agents move one voxel per step, and
//! the rules below reproduce the hand-tuned Steiner scenes (triangle: `M` = 120 voxels, 2700
//! agents, shrinkage 500-2000 of 3000 steps; square: `M` = 180, 3600 agents, 1000-4000 of 5000).

use super::cue::Cue;
use super::network::minimum_spanning_tree;
use crate::field::VoxelField;
use crate::sim::StableId;
use bevy_ecs::prelude::*;
use glam::{DVec3, Vec3};

/// Agents per voxel of spanning tree length (dimensionless density along the network):
/// enough agents to keep a trail of tube radius ~5 voxels fed along every edge.
pub const AGENTS_PER_VOXEL: f64 = 22.0;
/// Spawn ball radius around each cue (voxels): agents start near the food, so that trails
/// grow out of every cue from the first steps.
pub const SPAWN_RADIUS: f64 = 10.0;
/// Steps per voxel of spanning tree length for the whole run: the trails must cross the
/// network many times over to settle.
pub const STEPS_PER_VOXEL: f64 = 25.0;
/// Shortest default run (steps): however close the cues, the trails need about 3000 steps to
/// thin from the spawn blobs to tubes (a 3-cue layout with a 44-voxel spanning tree was still a
/// blob at 1100 steps and a Steiner tree within 1 % at 3000).
pub const MIN_RUN_STEPS: u64 = 3000;
/// The shrinkage window as fractions of the run: it starts once the trails have joined the
/// cues (1/6) and ends with time left for the thinned network to settle (2/3).
pub const SHRINK_WINDOW: [f64; 2] = [1.0 / 6.0, 2.0 / 3.0];
/// Share of the population left at the end of the shrinkage (Jones' population adaptation):
/// a third, as in the Steiner scenes, where fewer agents let the X relax to the double Y.
pub const SHRINK_TO: f64 = 1.0 / 3.0;
/// Distance (voxels) a cue should keep from the field faces: a trail tube plus the sensor
/// offset must fit between a cue and the wall, or attractant piles up along the wall.
pub const FACE_MARGIN: f64 = 10.0;

/// The cue layout in voxel coordinates, in cue id order.
#[derive(Clone, Debug, PartialEq)]
pub struct CueLayout {
    /// Cue centres (continuous voxel coordinates).
    pub centres: Vec<DVec3>,
}

impl CueLayout {
    /// The cues of the world (by stable id) in the field's voxel coordinates.
    pub fn of_world(world: &mut World) -> Self {
        let mut q = world.query::<(&StableId, &Cue)>();
        let mut cues: Vec<(StableId, Vec3)> = q
            .iter(world)
            .map(|(id, c)| (*id, c.spec.centre()))
            .collect();
        cues.sort_by_key(|(id, _)| *id);
        let field = world.resource::<VoxelField>();
        Self::new(
            cues.iter()
                .map(|(_, c)| field.to_voxel(*c).as_dvec3())
                .collect(),
        )
    }

    /// The cues of a query (by stable id) in the field's voxel coordinates.
    pub fn of_cues(field: &VoxelField, cues: &Query<(&StableId, &Cue)>) -> Self {
        let mut c: Vec<(StableId, Vec3)> =
            cues.iter().map(|(id, c)| (*id, c.spec.centre())).collect();
        c.sort_by_key(|(id, _)| *id);
        Self::new(
            c.iter()
                .map(|(_, c)| field.to_voxel(*c).as_dvec3())
                .collect(),
        )
    }

    /// A layout from cue centres (voxel coordinates).
    pub fn new(centres: Vec<DVec3>) -> Self {
        Self { centres }
    }

    /// Minimum spanning tree length of the cues (voxels); 0 for fewer than 2 cues.
    pub fn mst_voxels(&self) -> f64 {
        minimum_spanning_tree(&self.centres)
            .iter()
            .map(|&(i, j)| self.centres[i].distance(self.centres[j]))
            .sum()
    }

    /// Default population: [`AGENTS_PER_VOXEL`] x the spanning tree length, at least 100 per
    /// cue.
    pub fn agent_count(&self) -> usize {
        let per_length = (AGENTS_PER_VOXEL * self.mst_voxels()).round() as usize;
        per_length.max(100 * self.centres.len())
    }

    /// Default run length (steps): [`STEPS_PER_VOXEL`] x the spanning tree length, at least
    /// [`MIN_RUN_STEPS`].
    pub fn run_steps(&self) -> u64 {
        ((STEPS_PER_VOXEL * self.mst_voxels()).round() as u64).max(MIN_RUN_STEPS)
    }

    /// Default shrinkage window `[from, to]` (stage steps): [`SHRINK_WINDOW`] of
    /// [`run_steps`](Self::run_steps).
    pub fn shrink_window(&self) -> [u64; 2] {
        let n = self.run_steps() as f64;
        [
            (SHRINK_WINDOW[0] * n).round() as u64,
            (SHRINK_WINDOW[1] * n).round() as u64,
        ]
    }
}

/// Cues closer than [`FACE_MARGIN`] voxels to a face of a `dims` grid: `(cue index, distance)`
/// in voxels. `centres` are in voxel coordinates.
pub fn cues_near_faces(centres: &[DVec3], dims: [usize; 3]) -> Vec<(usize, f64)> {
    centres
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            let d = (0..3)
                .map(|a| c[a].min(dims[a] as f64 - c[a]))
                .fold(f64::INFINITY, f64::min);
            (d < FACE_MARGIN).then_some((i, d))
        })
        .collect()
}
