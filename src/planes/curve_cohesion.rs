//! `CurveCohesion(...)`: planes move toward the closest point on the nearest trajectory within
//! a radius (paper: "curve cohesion", adapting Reynolds' seek/arrival).

use super::curve_hits::{curve_needs, curve_steering_system};
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError};
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Curve cohesion parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CurveCohesion {
    /// Spring gain toward the closest point (acceleration = weight × offset) [1/step^2].
    pub weight: f32,
    /// Search radius around the plane origin [m].
    pub radius: f32,
}
}

impl Default for CurveCohesion {
    fn default() -> Self {
        Self {
            weight: 0.1,
            radius: 1.0,
        }
    }
}

impl SimSystem for CurveCohesion {
    const NAME: &'static str = "CurveCohesion";
    const PHASE: Phase = Phase::Steer;
    const DOC: &'static str = "Planes are pulled toward the closest point (on a segment) of the nearest trajectory in range.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        curve_needs()
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.weight >= 0.0 && self.weight <= 1.0) {
            return Err(SystemError::invalid("weight", "in [0, 1]", self.weight));
        }
        if !(self.radius > 0.0 && self.radius.is_finite()) {
            return Err(SystemError::invalid("radius", "> 0 m", self.radius));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        let p = self.clone();
        curve_steering_system(world, move |state, i, hit| {
            (cohesion(&p, state.origins[i], hit), Vec3::ZERO)
        })
    }
}

/// Acceleration toward the closest point `hit` if it lies within the radius: a linear spring,
/// Reynolds' "arrival" steering without the speed ramp (Reynolds, GDC 1999, "Steering Behaviors
/// for Autonomous Characters"; the damping in `PlaneIntegrate` supplies the braking).
fn cohesion(p: &CurveCohesion, origin: Vec3, hit: Option<&super::trajectories::CurveHit>) -> Vec3 {
    match hit {
        Some(h) if h.distance <= p.radius => (h.point - origin) * p.weight,
        _ => Vec3::ZERO,
    }
}
