//! `Recycle(...)`: walls that absorb agents. An agent that reaches the field's margin is taken
//! back to a random free voxel near a random cue, with a random heading.
//!
//! Why: in Jones' transport networks (Jones 2010, "Characteristics of pattern formation and
//! evolution in approximations of Physarum transport networks", Artificial Life 16(2)) the
//! network shrinks toward the Steiner tree of the food sources because a trail that leads
//! nowhere loses its agents and fades. A closed face does the opposite: an agent that walks
//! into it turns round and walks back along its own trail, so an arm that once reached a wall
//! keeps its traffic and stays, and the junctions it pulls on sit off the Steiner points. With
//! absorbing walls the traffic of such an arm drains at its end, and the agents it loses feed
//! the trails between the cues instead. The population is kept (population changes are
//! [`Shrink`](super::Shrink)'s).

use super::agent::{Agent, Heading, Occupancy, Position};
use super::cue::Cue;
use super::layout::{CueLayout, SPAWN_RADIUS};
use crate::field::VoxelField;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Phase, Seed, StableId, StreamRng};
use bevy_ecs::prelude::*;
use glam::{DVec3, Vec3};
use serde::{Deserialize, Serialize};

/// Default width of the absorbing margin (voxels): the outermost two voxel layers, where a
/// `Clamp` border turns agents round.
pub const RECYCLE_MARGIN: f32 = 2.0;

/// Offset of the recycling streams' seed, so that they never repeat the motor's draws.
const STREAM: u64 = 0x5245_4359_434c_4531;

/// Random picks of a free voxel in the ball before an agent is left where it is for a step.
const TRIES: usize = 32;

crate::sim_params! {
/// Absorbing walls for agents: each step, agents within `margin` voxels of a face of the field
/// move to a free voxel in a ball of `radius` voxels around a random cue (uniform over the
/// cues), with a random heading. Agents are handled in stable-id order, so the result never
/// depends on the thread count.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Recycle {
    /// Width of the absorbing margin; omitted: 2 voxels [voxels].
    pub margin: Option<f32>,
    /// Radius of the ball around the cue where the agent reappears; omitted: the layout
    /// default spawn radius, 10 voxels [voxels].
    pub radius: Option<f32>,
}
}

impl SimSystem for Recycle {
    const NAME: &'static str = "Recycle";
    const PHASE: Phase = Phase::End;
    const DOC: &'static str =
        "Absorbing walls: agents reaching the field margin reappear near a random cue.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![
            Need {
                what: "physarum agents",
                providers: &["Agents"],
            },
            Need {
                what: "cues",
                providers: &["Cues"],
            },
        ]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if let Some(m) = self.margin
            && !(m.is_finite() && m > 0.0)
        {
            return Err(SystemError::invalid("margin", "a width > 0 (voxels)", m));
        }
        if let Some(r) = self.radius
            && !(r.is_finite() && r >= 1.0)
        {
            return Err(SystemError::invalid("radius", "a radius >= 1 (voxels)", r));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        let margin = self.margin.unwrap_or(RECYCLE_MARGIN);
        let radius = self.radius.map_or(SPAWN_RADIUS, f64::from);
        let mut layout: Option<CueLayout> = None;
        let mut leaving: Vec<(u64, Entity)> = Vec::new();
        Ok(system(
            move |cues: Query<(&StableId, &Cue)>,
                  clock: Res<Clock>,
                  seed: Res<Seed>,
                  field: Res<VoxelField>,
                  occupancy: Option<ResMut<Occupancy>>,
                  mut agents: Query<
                (Entity, &StableId, &mut Position, &mut Heading),
                With<Agent>,
            >| {
                let Some(mut occ) = occupancy else { return };
                if clock.stage_step == 1 {
                    layout = None;
                }
                let centres = &layout
                    .get_or_insert_with(|| CueLayout::of_cues(&field, &cues))
                    .centres;
                if centres.is_empty() {
                    return;
                }
                let dims = field.dims().map(|d| d as f32);
                let in_margin = |p: Vec3| (0..3).any(|a| p[a] < margin || p[a] > dims[a] - margin);
                leaving.clear();
                leaving.extend(
                    agents
                        .iter()
                        .filter(|(_, _, p, _)| in_margin(p.0))
                        .map(|(e, id, _, _)| (id.0, e)),
                );
                leaving.sort_unstable_by_key(|&(id, _)| id);
                for &(id, e) in &leaving {
                    let mut rng = StreamRng::new(seed.0.wrapping_add(STREAM), id, clock.step);
                    let Some(target) =
                        free_voxel_near(centres, radius, &field, &occ, &in_margin, &mut rng)
                    else {
                        continue;
                    };
                    let Ok((_, _, mut pos, mut heading)) = agents.get_mut(e) else {
                        continue;
                    };
                    if let Some(from) = field.index_of(pos.0) {
                        occ.clear(from);
                    }
                    occ.set(target);
                    let [x, y, z] = field.coords(target);
                    pos.0 = Vec3::new(x as f32, y as f32, z as f32) + 0.5;
                    heading.0 = rng.unit_vec3();
                }
            },
        ))
    }
}

/// A free voxel inside the field, out of the margin, in the ball of `radius` voxels around a
/// random cue of `centres`; `None` after [`TRIES`] picks that all failed.
fn free_voxel_near(
    centres: &[DVec3],
    radius: f64,
    field: &VoxelField,
    occ: &Occupancy,
    in_margin: &dyn Fn(Vec3) -> bool,
    rng: &mut StreamRng,
) -> Option<usize> {
    for _ in 0..TRIES {
        let c = centres[(rng.next_u64() % centres.len() as u64) as usize];
        // Uniform in the ball: a uniform direction and a radius with density r^2.
        let r = radius * rng.f64().cbrt();
        let p = (c + rng.unit_vec3().as_dvec3() * r).as_vec3();
        let Some(i) = field.index_of(p) else { continue };
        let [x, y, z] = field.coords(i);
        let centre = Vec3::new(x as f32, y as f32, z as f32) + 0.5;
        if field.is_inside(i) && !in_margin(centre) && !occ.is_set(i) {
            return Some(i);
        }
    }
    None
}
