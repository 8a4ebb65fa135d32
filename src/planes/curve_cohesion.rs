//! `CurveCohesion(...)`: planes move toward the closest point on the nearest trajectory within
//! a radius (paper: "curve cohesion", adapting Reynolds' seek/arrival).

use super::curve_hits::curve_steering_system;
use crate::sim::Phase;
use crate::sim::registry::{ParamDoc, SimSystem, SystemConfig, param};
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Curve cohesion parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CurveCohesion {
    /// Spring gain toward the closest point, 1/step² (acceleration = weight × offset; default 0.1).
    pub weight: f32,
    /// Search radius around the plane origin, m (default 1.0).
    pub radius: f32,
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
    const PARAMS: &'static [ParamDoc] = &[
        param("weight", "1/step^2", "spring gain toward the closest point"),
        param("radius", "m", "search radius"),
    ];
    fn validate(&self) -> Result<(), String> {
        if !(self.weight >= 0.0 && self.weight <= 1.0) {
            return Err(format!("weight must be in [0, 1] (got {})", self.weight));
        }
        if !(self.radius > 0.0 && self.radius.is_finite()) {
            return Err(format!("radius must be > 0 m (got {})", self.radius));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, String> {
        let p = self.clone();
        curve_steering_system(world, Self::NAME, move |state, i, hit| {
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
