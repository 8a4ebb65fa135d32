//! `BuildOrnament(...)`: when the bodies stage ends, the locked tentacles become the
//! [`OrnamentNetwork`] (lines on the shell from each core to each lock point).

use super::components::{BodyCore, BodyTentacles, Tip, TipState};
use super::network::OrnamentNetwork;
use super::surface::BodySurface;
use super::tips::bodies_need;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Fault, Phase, StableId};
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

crate::sim_params! {
/// The ornament network of the locked lines.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BuildOrnament {
    /// Radius of the round rib section around every line (the carbon rib's half depth) [m].
    pub rib_radius: f32,
    /// Longest straight piece of a line; longer tentacles are split and each point put on the
    /// surface [m].
    pub segment: f32,
}
}

impl Default for BuildOrnament {
    fn default() -> Self {
        Self {
            rib_radius: 0.02,
            segment: 0.1,
        }
    }
}

impl SimSystem for BuildOrnament {
    const NAME: &'static str = "BuildOrnament";
    const PHASE: Phase = Phase::Finish;
    const DOC: &'static str = "When the bodies stage ends: the locked tentacles as the ornament network (core to lock point lines on the surface).";
    fn needs(&self, _world: &World) -> Vec<Need> {
        bodies_need()
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.rib_radius > 0.0 && self.rib_radius.is_finite()) {
            return Err(SystemError::invalid("rib_radius", "> 0 m", self.rib_radius));
        }
        if !(self.segment > 0.0 && self.segment.is_finite()) {
            return Err(SystemError::invalid("segment", "> 0 m", self.segment));
        }
        Ok(())
    }
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        let p = self.clone();
        Ok(system(move |world: &mut World| {
            match build_network(world, &p) {
                Ok(net) => {
                    world.insert_resource(net);
                }
                Err(e) => world.resource_mut::<Fault>().raise(e),
            }
        }))
    }
}

/// The network of the bodies in `world` (bodies and tentacles in stable-id order).
pub fn build_network(world: &mut World, p: &BuildOrnament) -> Result<OrnamentNetwork, String> {
    let mut bodies: Vec<(StableId, BodyCore, Vec<Entity>)> = world
        .query::<(&StableId, &BodyCore, &BodyTentacles)>()
        .iter(world)
        .map(|(id, c, t)| (*id, *c, t.tentacles().to_vec()))
        .collect();
    bodies.sort_by_key(|b| b.0);
    let surface = world
        .get_resource::<BodySurface>()
        .ok_or("BuildOrnament needs the bodies of a `Bodies` spawner")?;
    let mut net = OrnamentNetwork {
        rib_radius: p.rib_radius,
        ..Default::default()
    };
    let mut lock_node: BTreeMap<(StableId, StableId), u32> = BTreeMap::new();
    for (_, core, tentacles) in &bodies {
        let mut locked: Vec<(StableId, StableId, Vec3)> = tentacles
            .iter()
            .filter_map(|&e| {
                let tip = world.get::<Tip>(e)?;
                let TipState::Locked(other) = tip.state else {
                    return None;
                };
                Some((
                    *world.get::<StableId>(e)?,
                    *world.get::<StableId>(other)?,
                    tip.position,
                ))
            })
            .collect();
        locked.sort_by_key(|l| l.0);
        if locked.is_empty() {
            continue;
        }
        let core_node = net.nodes.len() as u32;
        net.nodes.push(core.position);
        for (me, other, tip) in locked {
            let key = (me.min(other), me.max(other));
            let end = *lock_node.entry(key).or_insert_with(|| {
                net.nodes.push(tip);
                net.nodes.len() as u32 - 1
            });
            let n = (core.position.distance(tip) / p.segment).ceil().max(1.0) as u32;
            let mut prev = core_node;
            for k in 1..n {
                let q = surface
                    .closest(core.position.lerp(tip, k as f32 / n as f32))
                    .point;
                net.nodes.push(q);
                let here = net.nodes.len() as u32 - 1;
                net.edges.push([prev, here]);
                prev = here;
            }
            net.edges.push([prev, end]);
        }
    }
    Ok(net)
}
