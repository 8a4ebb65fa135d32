//! `Agents(...)`: spawn physarum agents on free voxels of a region.

use super::agent::{Agent, Heading, Moved, Occupancy, Position};
use super::layout::{CueLayout, SPAWN_RADIUS};
use crate::field::VoxelField;
use crate::scene::Region;
use crate::sim::registry::{SimSpawner, SystemError};
use crate::sim::{IdAllocator, Seed, StreamRng};
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Agent spawner: `count` agents, or a `fraction` of the region's free voxels, one per voxel,
/// at voxel centres with uniformly random headings.
///
/// With neither `count`, `fraction` nor `region` (`Agents()`, after the `Cues`), the
/// population follows the cue layout: [`CueLayout::agent_count`] agents (22 per voxel of the
/// cues' spanning tree length), shared equally among balls of 10 voxels around the cues, so
/// that trails grow out of every cue from the start. Without cues that is an error.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Agents {
    /// Number of agents (give this or `fraction`; both omitted: from the cue layout) [agents].
    pub count: Option<u64>,
    /// Population as a fraction of the region's free voxels, in (0, 1] (Jones' %p, e.g. 0.15) [1].
    pub fraction: Option<f32>,
    /// Where: Box(min, max), Sphere(center, radius) or Field (the whole field); omitted: the
    /// whole field, or around the cues when `count` and `fraction` are omitted too [m].
    pub region: Option<Region>,
    /// With the layout default (no `count`, `fraction` or `region`): radius of the spawn ball
    /// around each cue; omitted: 10 voxels [voxels].
    pub cue_radius: Option<f32>,
}
}

impl SimSpawner for Agents {
    const NAME: &'static str = "Agents";
    const DOC: &'static str =
        "Physarum agents on free voxels of a region, by count or population fraction.";
    fn validate(&self) -> Result<(), SystemError> {
        match (self.count, self.fraction) {
            (Some(_), Some(_)) => return Err("give either count or fraction, not both".into()),
            (None, None) if self.region.is_some() => {
                return Err(
                    "give count or fraction (or neither, and no region, to spawn around the cues)"
                        .into(),
                );
            }
            (_, Some(f)) if !(f > 0.0 && f <= 1.0) => {
                return Err(SystemError::invalid("fraction", "in (0, 1]", f));
            }
            (Some(0), _) => return Err("count must be >= 1".into()),
            _ => {}
        }
        if let Some(r) = self.cue_radius {
            if self.count.is_some() || self.fraction.is_some() || self.region.is_some() {
                return Err(
                    "cue_radius only applies to the layout default (no count, fraction or region)"
                        .into(),
                );
            }
            if !(r.is_finite() && r >= 1.0) {
                return Err(SystemError::invalid(
                    "cue_radius",
                    "a radius >= 1 (voxels)",
                    r,
                ));
            }
        }
        match &self.region {
            Some(r) => r.validate().map_err(|e| format!("region.{e}").into()),
            None => Ok(()),
        }
    }
    /// The field exists and, for a `count` or `fraction`, the region overlaps it with enough
    /// free voxels: what spawning would reject, found when the scene loads (`validate` too).
    /// Agents of earlier spawners are not counted (the field is still empty then).
    fn check(&self, world: &World) -> Result<(), SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        if self.count.is_none() && self.fraction.is_none() {
            return Ok(());
        }
        let field = world.resource::<VoxelField>();
        let region = self.region.unwrap_or_default();
        let free = field
            .voxels_in(&region)
            .into_iter()
            .filter(|&i| field.is_inside(i))
            .count();
        if free == 0 {
            let (lo, hi) = field.bounds();
            return Err(SystemError::invalid(
                "region",
                format!("a region holding free voxels of the field ({lo} .. {hi} m)"),
                format!("{region:?}, which holds none"),
            ));
        }
        match self.count {
            Some(c) if c as usize > free => Err(SystemError::invalid(
                "count",
                format!("at most {free}, the free voxels of the region inside the domain"),
                c,
            )),
            _ => Ok(()),
        }
    }
    fn spawn(&self, world: &mut World) -> Result<(), SystemError> {
        let n = world.resource::<VoxelField>().len();
        if !world.contains_resource::<Occupancy>() {
            world.insert_resource(Occupancy::new(n));
        }
        if self.count.is_none() && self.fraction.is_none() {
            return Ok(self.spawn_around_cues(world)?);
        }
        let region = self.region.unwrap_or_default();
        Ok(self.spawn_in(world, &region, self.count.map(|c| c as usize))?)
    }
}

impl Agents {
    /// The layout default: [`CueLayout::agent_count`] agents, an equal share (the first cues
    /// take the remainder) in a ball of `cue_radius` (default [`SPAWN_RADIUS`]) voxels around
    /// each cue, in cue id order.
    fn spawn_around_cues(&self, world: &mut World) -> Result<(), String> {
        let layout = CueLayout::of_world(world);
        if layout.centres.is_empty() {
            return Err("Agents() without count or fraction spawns around the cues, but there are none: put Cues(...) before it".into());
        }
        let total = layout.agent_count();
        let k = layout.centres.len();
        let in_voxels = self.cue_radius.map_or(SPAWN_RADIUS, f64::from);
        let radius = (in_voxels * world.resource::<VoxelField>().voxel_size() as f64) as f32;
        for (i, c) in layout.centres.iter().enumerate() {
            let centre = {
                let field = world.resource::<VoxelField>();
                field.to_world(c.as_vec3())
            };
            let region = Region::Sphere {
                center: centre.to_array(),
                radius,
            };
            let share = total / k + usize::from(i < total % k);
            self.spawn_in(world, &region, Some(share))?;
        }
        tracing::info!(
            agents = total,
            cues = k,
            "agents spawned around the cues (layout default)"
        );
        Ok(())
    }

    /// Spawn `count` agents (or the `fraction`) on free voxels of `region`.
    fn spawn_in(
        &self,
        world: &mut World,
        region: &Region,
        count: Option<usize>,
    ) -> Result<(), String> {
        let seed = world.resource::<Seed>().0;
        let spawn_key = world.resource::<IdAllocator>().count();
        let (chosen, field_dims) = {
            let field = world.resource::<VoxelField>();
            let occ = world.resource::<Occupancy>();
            let mut free: Vec<usize> = field
                .voxels_in(region)
                .into_iter()
                .filter(|&i| field.is_inside(i) && !occ.is_set(i))
                .collect();
            let want = match (count, self.fraction) {
                (Some(c), _) => c,
                (_, Some(f)) => ((free.len() as f64 * f as f64).round() as usize).max(1),
                _ => unreachable!("validated"),
            };
            if want > free.len() {
                return Err(format!(
                    "the region has {} free voxels inside the domain, fewer than the {want} agents asked for",
                    free.len()
                ));
            }
            // Partial Fisher-Yates shuffle from a stream keyed by the spawn's first id.
            let mut rng = StreamRng::new(seed, u64::MAX - spawn_key, 0);
            for k in 0..want {
                let j = k + (rng.next_u64() % (free.len() - k) as u64) as usize;
                free.swap(k, j);
            }
            free.truncate(want);
            free.sort_unstable();
            (free, field.dims())
        };
        let _ = field_dims;
        let mut batch = Vec::with_capacity(chosen.len());
        for &v in &chosen {
            let id = world.resource_mut::<IdAllocator>().next_id();
            let [x, y, z] = world.resource::<VoxelField>().coords(v);
            let pos = Vec3::new(x as f32, y as f32, z as f32) + 0.5;
            let heading = StreamRng::new(seed, id.0, 0).unit_vec3();
            world.resource_mut::<Occupancy>().set(v);
            batch.push((Agent, id, Position(pos), Heading(heading), Moved(false)));
        }
        world.spawn_batch(batch);
        Ok(())
    }
}
