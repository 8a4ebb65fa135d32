//! Spawners: `Trajectories(...)` loads the curves the planes follow (the trails of an earlier
//! stage, or an `.obj` of polylines); `Planes(...)` scatters agent planes with random frames.

use super::obj_curves::read_obj_polylines;
use super::plane::{AgentPlane, PlaneState, PlaneVelocity, Steering};
use super::trajectories::{Trajectories, moving_average};
use crate::field::VoxelField;
use crate::scene::Region;
use crate::sim::registry::{Need, SimSpawner, SystemError};
use crate::sim::{IdAllocator, Seed, StableId, StreamRng};
use crate::trails::Trails;
use bevy_ecs::prelude::*;
use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Where trajectories come from.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub enum TrajectorySource {
    /// The `Trails` recorded by `RecordTrails` in an earlier stage (default).
    #[default]
    Trails,
    /// Polylines (`l` elements) of a Wavefront OBJ file, metres; a relative path is taken from
    /// the scene file's folder.
    Obj(PathBuf),
}

crate::sim_params! {
/// Trajectories spawner (scene name `Trajectories`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoadTrajectories {
    /// `Trails` (recorded in an earlier stage) or `Obj("path.obj")` [-].
    pub source: TrajectorySource,
    /// Resampling spacing along the curves [m].
    pub spacing: f32,
    /// Moving-average window along each polyline before resampling, in polyline points (the
    /// recorded trail points, or the `.obj` vertices), counted after repeats of the previous
    /// point are dropped (an agent that stood still adds no geometry); the endpoints are kept.
    /// 0 = off [points].
    pub smoothing: u32,
    /// Points dropped from the start of each polyline before smoothing: a recorded trail
    /// begins with the agent's walk from its spawn point to the network, scattered off the
    /// sheet the rest of the trail spans (on `scenes/deep_trails.ron` the first ten recorded
    /// points lie a median 0.09-0.18 m and a 90th percentile 0.15-0.41 m from the shell, the
    /// later ones 0.07 and 0.10 m). A polyline left with fewer than two points is skipped.
    /// 0 = keep all [points].
    pub trim_start: u32,
    /// Points dropped from the end of each polyline before smoothing, as `trim_start` [points].
    pub trim_end: u32,
}
}

impl Default for LoadTrajectories {
    fn default() -> Self {
        Self {
            source: TrajectorySource::Trails,
            spacing: 0.05,
            smoothing: 0,
            trim_start: 0,
            trim_end: 0,
        }
    }
}

impl LoadTrajectories {
    fn load(&self, world: &World) -> Result<Trajectories, String> {
        let polylines = match &self.source {
            TrajectorySource::Obj(path) => read_obj_polylines(&crate::sim::scene_path(world, path))
                .map_err(|e| e.to_string())?,
            TrajectorySource::Trails => {
                let trails = world.get_resource::<Trails>().ok_or(
                    "source `Trails` needs `RecordTrails` in an earlier stage (or use `Obj(\"curves.obj\")`)",
                )?;
                trails.polylines().cloned().collect()
            }
        };
        let (start, end) = (self.trim_start as usize, self.trim_end as usize);
        let polylines: Vec<Vec<Vec3>> = polylines
            .into_iter()
            .map(|mut l| {
                // A non-finite point is left for `from_polylines` to report at its own index.
                if !l.iter().all(|p| p.is_finite()) {
                    return l;
                }
                l.truncate(l.len().saturating_sub(end));
                l.drain(..start.min(l.len()));
                match self.smoothing {
                    0 | 1 => l,
                    window => {
                        l.dedup();
                        moving_average(&l, window as usize)
                    }
                }
            })
            .collect();
        Trajectories::from_polylines(&polylines, self.spacing).map_err(|e| match &self.source {
            TrajectorySource::Obj(path) => format!("{}: {e}", path.display()),
            TrajectorySource::Trails => format!("trails: {e}"),
        })
    }
}

impl SimSpawner for LoadTrajectories {
    const NAME: &'static str = "Trajectories";
    const DOC: &'static str = "Curves the planes follow: the recorded trails or an .obj of polylines, resampled with rotation-minimising frames.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        match self.source {
            TrajectorySource::Trails => vec![Need {
                what: "recorded trails (or use `Obj(\"curves.obj\")`)",
                providers: &["RecordTrails"],
            }],
            TrajectorySource::Obj(_) => Vec::new(),
        }
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.spacing > 0.0 && self.spacing.is_finite()) {
            return Err(SystemError::invalid("spacing", "> 0 m", self.spacing));
        }
        Ok(())
    }
    fn check(&self, world: &World) -> Result<(), SystemError> {
        match &self.source {
            // Read and validate the whole file now, before any stage runs.
            TrajectorySource::Obj(_) => Ok(self.load(world).map(|_| ())?),
            TrajectorySource::Trails => crate::sim::require_resource::<Trails>(
                world,
                Self::NAME,
                "`RecordTrails` in an earlier stage",
            ),
        }
    }
    fn spawn(&self, world: &mut World) -> Result<(), SystemError> {
        let tr = self.load(world)?;
        tracing::info!(
            "trajectories: {} polylines, {} samples",
            tr.lines(),
            tr.samples().len()
        );
        world.insert_resource(tr);
        Ok(())
    }
}

crate::sim_params! {
/// Agent-plane spawner (scene name `Planes`): `count` planes uniformly in a region, each with a
/// uniformly random frame and zero velocity.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Planes {
    /// How many planes [planes].
    pub count: u64,
    /// Where: Box, Sphere or Field; `None` = the trajectories' bounding box grown by `margin` [m].
    pub region: Option<Region>,
    /// Growth of the trajectories' bounding box on every side [m].
    pub margin: f32,
}
}

impl Default for Planes {
    fn default() -> Self {
        Self {
            count: 1000,
            region: None,
            margin: 0.1,
        }
    }
}

impl SimSpawner for Planes {
    const NAME: &'static str = "Planes";
    const DOC: &'static str = "Agent planes with random frames, in the trajectories' bounding volume (+ margin) or a region.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        match self.region {
            // Without a region the planes fill the trajectories' bounds.
            None => vec![Need {
                what: "trajectories (or give a region)",
                providers: &["Trajectories"],
            }],
            Some(_) => Vec::new(),
        }
    }
    fn validate(&self) -> Result<(), SystemError> {
        if self.count == 0 || self.count > u32::MAX as u64 {
            return Err(SystemError::invalid(
                "count",
                format!("in [1, {}]", u32::MAX),
                self.count,
            ));
        }
        if !(self.margin >= 0.0 && self.margin.is_finite()) {
            return Err(SystemError::invalid("margin", ">= 0 m", self.margin));
        }
        Ok(self.region.as_ref().map_or(Ok(()), Region::validate)?)
    }
    fn check(&self, world: &World) -> Result<(), SystemError> {
        if self.region == Some(Region::Field) {
            crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        }
        Ok(())
    }
    fn spawn(&self, world: &mut World) -> Result<(), SystemError> {
        let region = match self.region {
            Some(Region::Field) => {
                let (lo, hi) = world
                    .get_resource::<VoxelField>()
                    .ok_or("region Field needs a `field:` section")?
                    .bounds();
                Region::Box {
                    min: lo.to_array(),
                    max: hi.to_array(),
                }
            }
            Some(r) => r,
            None => {
                let tr = world.get_resource::<Trajectories>().ok_or(
                    "without a region the planes fill the trajectories' bounds: put a `Trajectories(...)` spawner before `Planes` (or give a region)",
                )?;
                let (lo, hi) = tr.bounds();
                Region::Box {
                    min: (lo - self.margin).to_array(),
                    max: (hi + self.margin).to_array(),
                }
            }
        };
        let seed = world.resource::<Seed>().0;
        let mut batch = Vec::with_capacity(self.count as usize);
        for _ in 0..self.count {
            let id = world.resource_mut::<IdAllocator>().next_id();
            let mut rng = StreamRng::new(seed, id.0, 0);
            let origin = sample_region(&region, &mut rng);
            let rotation = random_rotation(&mut rng);
            batch.push((
                id,
                AgentPlane { origin, rotation },
                PlaneVelocity::default(),
            ));
        }
        world.spawn_batch(batch);
        Ok(refresh_state(world)?)
    }
}

/// A uniform point of a box or ball (rejection sampling from the bounding box for the ball).
fn sample_region(region: &Region, rng: &mut StreamRng) -> Vec3 {
    let (lo, hi) = region.bounds((Vec3::ZERO, Vec3::ZERO));
    let draw = |rng: &mut StreamRng| {
        Vec3::new(
            rng.range_f32(lo.x, hi.x),
            rng.range_f32(lo.y, hi.y),
            rng.range_f32(lo.z, hi.z),
        )
    };
    let mut p = draw(rng);
    // The ball fills π/6 of its box: 64 tries fail with probability < 1e-20.
    for _ in 0..64 {
        if region.contains(p) {
            break;
        }
        p = draw(rng);
    }
    p
}

/// A uniformly distributed rotation (Shoemake, "Uniform random rotations", Graphics Gems III, 1992).
pub fn random_rotation(rng: &mut StreamRng) -> Quat {
    let (u1, u2, u3) = (rng.f32(), rng.f32(), rng.f32());
    let tau = std::f32::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    Quat::from_xyzw(
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
        b * (tau * u3).cos(),
    )
    .normalize()
}

/// Rebuild the [`PlaneState`] from all plane entities, in stable-id order, and size the
/// [`Steering`] buffers.
pub fn refresh_state(world: &mut World) -> Result<(), String> {
    let mut state = PlaneState::default();
    state.fill(
        world
            .query::<(Entity, &StableId, &AgentPlane, &PlaneVelocity)>()
            .iter(world)
            .map(|(e, id, p, v)| (id.0, e, *p, v.0)),
    );
    state.reindex()?;
    let n = state.len();
    world.insert_resource(state);
    world.get_resource_or_init::<Steering>().reset(n);
    Ok(())
}
