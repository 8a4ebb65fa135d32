//! `Agents(...)`: spawn physarum agents on free voxels of a region.

use super::agent::{Agent, Heading, Moved, Occupancy, Position};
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
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Agents {
    /// Number of agents (give this or `fraction`) [agents].
    pub count: Option<u64>,
    /// Population as a fraction of the region's free voxels, in (0, 1] (Jones' %p, e.g. 0.15) [1].
    pub fraction: Option<f32>,
    /// Where: Box(min, max), Sphere(center, radius) or Field (the whole field) [m].
    pub region: Region,
}
}

impl SimSpawner for Agents {
    const NAME: &'static str = "Agents";
    const DOC: &'static str =
        "Physarum agents on free voxels of a region, by count or population fraction.";
    fn validate(&self) -> Result<(), SystemError> {
        match (self.count, self.fraction) {
            (Some(_), Some(_)) => return Err("give either count or fraction, not both".into()),
            (None, None) => return Err("give count or fraction".into()),
            (_, Some(f)) if !(f > 0.0 && f <= 1.0) => {
                return Err(SystemError::invalid("fraction", "in (0, 1]", f));
            }
            (Some(0), _) => return Err("count must be >= 1".into()),
            _ => {}
        }
        Ok(self.region.validate()?)
    }
    fn check(&self, world: &World) -> Result<(), SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")
    }
    fn spawn(&self, world: &mut World) -> Result<(), SystemError> {
        let n = world.resource::<VoxelField>().len();
        if !world.contains_resource::<Occupancy>() {
            world.insert_resource(Occupancy::new(n));
        }
        let seed = world.resource::<Seed>().0;
        let spawn_key = world.resource::<IdAllocator>().count();
        let (chosen, field_dims) = {
            let field = world.resource::<VoxelField>();
            let occ = world.resource::<Occupancy>();
            let mut free: Vec<usize> = field
                .voxels_in(&self.region)
                .into_iter()
                .filter(|&i| field.is_inside(i) && occ.0[i] == 0)
                .collect();
            let want = match (self.count, self.fraction) {
                (Some(c), _) => c as usize,
                (_, Some(f)) => ((free.len() as f64 * f as f64).round() as usize).max(1),
                _ => unreachable!("validated"),
            };
            if want > free.len() {
                return Err(format!(
                    "the region has {} free voxels inside the domain, fewer than the {want} agents asked for",
                    free.len()
                )
                .into());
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
            world.resource_mut::<Occupancy>().0[v] = id.0 as u32 + 1;
            batch.push((Agent, id, Position(pos), Heading(heading), Moved(false)));
        }
        world.spawn_batch(batch);
        Ok(())
    }
}
