//! `Move(...)`: the motor stage of Jones (2010): step forward if the target voxel is free,
//! otherwise stay and pick a random heading; with probability pCD take a random heading instead.

use super::agent::{Agent, Heading, Moved, Occupancy, Position, TrailsStats};
use crate::field::VoxelField;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Phase, Seed, StableId, StreamRng};
use bevy_ecs::prelude::*;
use glam::Vec3;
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
        let p = self.clone();
        Ok(system(
            move |field: Res<VoxelField>,
                  occupancy: Option<ResMut<Occupancy>>,
                  seed: Res<Seed>,
                  clock: Res<Clock>,
                  mut stats: ResMut<TrailsStats>,
                  mut agents: Query<AgentMut, With<Agent>>| {
                let Some(mut occ) = occupancy else { return };
                // Agents move one at a time in stable-id order: who takes a contested voxel
                // never depends on scheduling.
                let n = in_id_order(&mut agents, |(_, id, mut pos, mut h, mut moved)| {
                    let mut rng = StreamRng::new(seed.0, id.0, clock.step);
                    let (p2, h2, m) = motor(&p, &field, &mut occ.0, id.0, pos.0, h.0, &mut rng);
                    if pos.0 != p2 {
                        pos.0 = p2;
                    }
                    if h.0 != h2 {
                        h.0 = h2;
                    }
                    moved.0 = m;
                });
                stats.agent_steps += n as u64;
                stats.steps += 1;
                if stats.stages.last() != Some(&clock.stage) {
                    stats.stages.push(clock.stage);
                }
            },
        ))
    }
}

/// The query data the motor stage writes.
pub type AgentMut = (
    Entity,
    &'static StableId,
    &'static mut Position,
    &'static mut Heading,
    &'static mut Moved,
);

/// Visit the query's agents in increasing [`StableId`]; uses the query's own order when it is
/// already sorted (the usual case: agents are spawned in id order and never change archetype),
/// otherwise sorts the entities by id. Returns the number visited.
pub fn in_id_order(
    q: &mut Query<AgentMut, With<Agent>>,
    mut f: impl FnMut(<AgentMut as bevy_ecs::query::QueryData>::Item<'_, '_>),
) -> usize {
    let mut last = None;
    let sorted = q.iter().all(|(_, id, ..)| {
        let ok = last.is_none_or(|l| l < id.0);
        last = Some(id.0);
        ok
    });
    if sorted {
        let mut n = 0;
        q.iter_mut().for_each(|item| {
            n += 1;
            f(item)
        });
        n
    } else {
        let mut ids: Vec<(u64, Entity)> = q.iter().map(|(e, id, ..)| (id.0, e)).collect();
        ids.sort_unstable();
        for &(_, e) in &ids {
            if let Ok(item) = q.get_mut(e) {
                f(item);
            }
        }
        ids.len()
    }
}

/// One agent's motor step: returns (position, heading, moved). Updates the occupancy grid.
#[allow(clippy::too_many_arguments)]
pub fn motor(
    p: &Move,
    field: &VoxelField,
    occ: &mut [u32],
    id: u64,
    pos: Vec3,
    heading: Vec3,
    rng: &mut StreamRng,
) -> (Vec3, Vec3, bool) {
    if p.random_turn > 0.0 && rng.f32() < p.random_turn {
        return (pos, rng.unit_vec3(), false);
    }
    let dims = field.dims();
    let size = Vec3::new(dims[0] as f32, dims[1] as f32, dims[2] as f32);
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
            Border::Clamp => return (pos, rng.unit_vec3(), false),
            Border::Reflect => {
                for a in 0..3 {
                    if target[a] < 0.0 || target[a] >= size[a] {
                        h[a] = -h[a];
                    }
                }
                target = pos + h * p.step;
                if (target.cmplt(Vec3::ZERO) | target.cmpge(size)).any() {
                    return (pos, h, false);
                }
            }
        }
    }
    let (Some(from), Some(to)) = (field.index_of(pos), field.index_of(target)) else {
        return (pos, rng.unit_vec3(), false);
    };
    if !field.is_inside(to) {
        return (pos, rng.unit_vec3(), false);
    }
    let me = id as u32 + 1;
    if to != from {
        if occ[to] != 0 {
            return (pos, rng.unit_vec3(), false);
        }
        occ[from] = 0;
        occ[to] = me;
    }
    (target, h, true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Boundary;

    #[test]
    fn blocked_by_an_occupied_voxel_and_by_walls() {
        let f = VoxelField::new([5, 5, 5], 1.0, Vec3::ZERO, Boundary::Closed);
        let mut occ = vec![0u32; f.len()];
        let a = Vec3::new(1.5, 1.5, 1.5);
        let b = Vec3::new(2.5, 1.5, 1.5);
        occ[f.index_of(a).unwrap()] = 1;
        occ[f.index_of(b).unwrap()] = 2;
        let p = Move::default();
        let mut rng = StreamRng::new(1, 0, 0);
        let (pa, _, moved) = motor(&p, &f, &mut occ, 0, a, Vec3::X, &mut rng);
        assert!(!moved && pa == a, "target held by agent 1");
        let (pb, _, moved) = motor(&p, &f, &mut occ, 1, b, Vec3::Y, &mut rng);
        assert!(moved && pb == b + Vec3::Y);
        assert_eq!(occ[f.index_of(pb).unwrap()], 2);
        assert_eq!(occ[f.index_of(b).unwrap()], 0);
        let edge = Vec3::new(4.5, 1.5, 1.5);
        occ[f.index_of(edge).unwrap()] = 3;
        let (pe, _, moved) = motor(&p, &f, &mut occ, 2, edge, Vec3::X, &mut rng);
        assert!(!moved && pe == edge, "clamped at the wall");
        let wrap = Move {
            border: Border::Wrap,
            ..Default::default()
        };
        let (pw, _, moved) = motor(&wrap, &f, &mut occ, 2, edge, Vec3::X, &mut rng);
        assert!(moved && (pw.x - 0.5).abs() < 1e-5, "wrapped to {pw}");
    }
}
