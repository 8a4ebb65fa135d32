//! `Separation(...)`: planes push apart from neighbours closer than a radius, for the even
//! spacing ball pivoting needs to close a surface (Reynolds 1987, "separation").

use super::plane::{PlaneState, PlaneView, Steering, add_steering, require_planes};
use crate::geom::Hit;
use crate::sim::registry::{ParamDoc, SimSystem, SystemConfig, param, system};
use crate::sim::{Phase, Seed, StreamRng};
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Separation parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Separation {
    /// Gain, m/step² at zero distance (default 0.02).
    pub weight: f32,
    /// Range: neighbours closer than this push, m (default 0.1).
    pub radius: f32,
    /// Push only within the plane's own XY plane, so separation spreads planes over the surface
    /// without thickening it (default true).
    pub in_plane: bool,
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
    const PARAMS: &'static [ParamDoc] = &[
        param("weight", "m/step^2", "push at zero distance"),
        param("radius", "m", "range of the push"),
        param("in_plane", "-", "push only within the plane's XY"),
    ];
    fn validate(&self) -> Result<(), String> {
        if !(self.weight >= 0.0 && self.weight.is_finite()) {
            return Err(format!("weight must be >= 0 (got {})", self.weight));
        }
        if !(self.radius > 0.0 && self.radius.is_finite()) {
            return Err(format!("radius must be > 0 m (got {})", self.radius));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, String> {
        require_planes(world, Self::NAME)?;
        world.init_resource::<Steering>();
        let p = self.clone();
        Ok(system(
            move |seed: Res<Seed>, mut view: PlaneView, mut steering: ResMut<Steering>| {
                let Some(state) = view.current() else { return };
                let (seed, state) = (seed.0, &*state);
                add_steering::<Vec<Hit>>(&mut steering, |i, hits| {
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
