//! `CurveCohesion(...)`: planes move toward the closest point on the nearest trajectory within
//! a radius (paper: "curve cohesion", adapting Reynolds' seek/arrival).
//!
//! Planes out of range of every curve are not left where they were born: beyond `radius` a
//! weaker spring (`fallback_weight`) pulls them toward the nearest curve point at any distance,
//! until the surface behaviours and separation take them over. This was chosen over culling
//! and respawning them in a tube around the trajectories because it keeps every plane entity
//! and its stable id (a user system or output that follows a plane keeps it, the count stays
//! the one the scene asked for) and needs nothing beyond the closest-point query every plane
//! already makes each step; the cost is a few more steps for the planes born far away.
//!
//! `slack` leaves a band around each curve where the spring does not pull (only the part of
//! the offset beyond it does): with it at about half the curve spacing, planes can spread over
//! the surface between neighbouring curves instead of bunching on them, while planes beyond
//! the outermost curves are still held back.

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
    /// Spring gain toward the nearest curve point beyond `radius`, at any distance; 0 leaves
    /// planes out of range where they are [1/step^2].
    pub fallback_weight: f32,
    /// Band around the curves where the spring does not pull: only the offset beyond it
    /// counts [m].
    pub slack: f32,
}
}

impl Default for CurveCohesion {
    fn default() -> Self {
        Self {
            weight: 0.1,
            radius: 1.0,
            fallback_weight: 0.02,
            slack: 0.0,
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
        if !(self.fallback_weight >= 0.0 && self.fallback_weight <= 1.0) {
            return Err(SystemError::invalid(
                "fallback_weight",
                "in [0, 1]",
                self.fallback_weight,
            ));
        }
        if !(self.slack >= 0.0 && self.slack < self.radius) {
            return Err(SystemError::invalid(
                "slack",
                "in [0 m, radius)",
                self.slack,
            ));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        let p = self.clone();
        curve_steering_system(world, Self::NAME, move |state, i, hit| {
            (cohesion(&p, state.origins[i], hit), Vec3::ZERO)
        })
    }
}

/// Acceleration toward the closest point `hit`: a linear spring on the offset beyond `slack`,
/// gain `weight` within the radius and `fallback_weight` beyond it; Reynolds' "arrival"
/// steering without the speed ramp (Reynolds, GDC 1999, "Steering Behaviors for Autonomous
/// Characters"; the damping in `PlaneIntegrate` supplies the braking).
fn cohesion(p: &CurveCohesion, origin: Vec3, hit: Option<&super::trajectories::CurveHit>) -> Vec3 {
    let Some(h) = hit else { return Vec3::ZERO };
    if h.distance <= p.slack {
        return Vec3::ZERO;
    }
    let gain = if h.distance <= p.radius {
        p.weight
    } else {
        p.fallback_weight
    };
    (h.point - origin) * (gain * (1.0 - p.slack / h.distance))
}
