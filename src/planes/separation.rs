//! `Separation(...)`: planes push apart from neighbours closer than a radius, for the even
//! spacing ball pivoting needs to close a surface (Reynolds 1987, "separation").

use super::plane::{PlaneState, PlaneView, Steering, add_steering};
use crate::geom::Hit;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Phase, Seed, StreamRng};
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Separation parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Separation {
    /// Gain at zero distance [m/step^2].
    pub weight: f32,
    /// Range: neighbours closer than this push [m].
    pub radius: f32,
    /// Push only within the plane's own XY plane, so separation spreads planes over the surface
    /// without thickening it [bool].
    pub in_plane: bool,
}
}

impl Default for Separation {
    fn default() -> Self {
        Self {
            weight: 0.02,
            radius: 0.1,
            in_plane: true,
        }
    }
}

impl SimSystem for Separation {
    const NAME: &'static str = "Separation";
    const PHASE: Phase = Phase::Steer;
    const DOC: &'static str =
        "Planes push apart from neighbours closer than `radius` (linear fall-off).";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![Need {
            what: "agent planes",
            providers: &["Planes"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.weight >= 0.0 && self.weight.is_finite()) {
            return Err(SystemError::invalid("weight", ">= 0", self.weight));
        }
        if !(self.radius > 0.0 && self.radius.is_finite()) {
            return Err(SystemError::invalid("radius", "> 0 m", self.radius));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        world.init_resource::<Steering>();
        let p = self.clone();
        Ok(system(
            move |seed: Res<Seed>, mut view: PlaneView, mut steering: ResMut<Steering>| {
                let Some(state) = view.current() else { return };
                let (seed, state) = (seed.0, &*state);
                add_steering::<Vec<Hit>>(&mut steering, Self::NAME, |i, hits| {
                    (separation(&p, seed, state, i, hits), Vec3::ZERO)
                });
            },
        ))
    }
}

/// Sum of pushes `weight (1 − d/r) (p_i − p_j)/d` over neighbours at d < r (Reynolds 1987,
/// "Flocks, herds and schools", separation with linear fall-off). Coincident planes push along
/// a direction drawn from the stream of the pair, opposite for the two.
fn separation(
    p: &Separation,
    seed: u64,
    state: &PlaneState,
    i: usize,
    hits: &mut Vec<Hit>,
) -> Vec3 {
    let o = state.origins[i];
    state.index.within_into(o, p.radius, hits);
    let mut push = Vec3::ZERO;
    for h in hits.iter() {
        let j = h.index as usize;
        if j == i || h.distance >= p.radius {
            continue;
        }
        let dir = if h.distance > 1e-9 {
            (o - state.origins[j]) / h.distance
        } else {
            let (a, b) = (
                state.ids[i].min(state.ids[j]),
                state.ids[i].max(state.ids[j]),
            );
            let d = StreamRng::new(seed, a, b).unit_vec3();
            if state.ids[i] == a { d } else { -d }
        };
        push += dir * (1.0 - h.distance / p.radius);
    }
    push *= p.weight;
    if p.in_plane {
        let z = state.rotations[i] * Vec3::Z;
        push -= z * push.dot(z);
    }
    push
}
