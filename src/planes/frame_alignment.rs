//! `FrameAlignment(...)`: each plane's tripod turns toward the trajectory frame at the closest
//! point of the nearest trajectory (paper: "frame alignment", adapting Reynolds' alignment).

use super::axis::Axis;
use super::curve_hits::{curve_needs, curve_steering_system};
use super::plane::turn_toward;
use super::trajectories::CurveHit;
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError};
use bevy_ecs::prelude::*;
use glam::{Mat3, Quat, Vec3};
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Frame alignment parameters.
///
/// Trajectories have no inside or outside, so each target axis is taken with the sign closest
/// to the plane's current axis (a plane never flips to follow a curve's direction).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrameAlignment {
    /// Fraction of the remaining rotation applied per step, in [0, 1] [1/step].
    pub rate: f32,
    /// Search radius around the plane origin [m].
    pub radius: f32,
    /// Plane axis aligned with the trajectory tangent: X, Y or Z [-].
    pub tangent_axis: Axis,
    /// Plane axis aligned with the trajectory's rotation-minimising normal; `None` aligns only
    /// the tangent and leaves the turn about it free (for surface cohesion to set) [-].
    pub normal_axis: Option<Axis>,
}
}

impl Default for FrameAlignment {
    fn default() -> Self {
        Self {
            rate: 0.2,
            radius: 1.0,
            tangent_axis: Axis::X,
            normal_axis: None,
        }
    }
}

impl SimSystem for FrameAlignment {
    const NAME: &'static str = "FrameAlignment";
    const PHASE: Phase = Phase::Steer;
    const DOC: &'static str =
        "Plane tripods turn toward the trajectory frame (tangent, normal) at the closest point.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        curve_needs()
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(0.0..=1.0).contains(&self.rate) {
            return Err(SystemError::invalid("rate", "in [0, 1]", self.rate));
        }
        if !(self.radius > 0.0 && self.radius.is_finite()) {
            return Err(SystemError::invalid("radius", "> 0 m", self.radius));
        }
        if self.normal_axis == Some(self.tangent_axis) {
            return Err("normal_axis must differ from tangent_axis".into());
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        let p = self.clone();
        curve_steering_system(world, Self::NAME, move |state, i, hit| match hit {
            Some(h) if h.distance <= p.radius => {
                (Vec3::ZERO, alignment_spin(&p, state.rotations[i], h))
            }
            _ => (Vec3::ZERO, Vec3::ZERO),
        })
    }
}

/// World-frame rotation vector turning frame `q` a fraction `rate` of the way toward the
/// trajectory frame: the shortest arc for one axis (Rodrigues), or the relative rotation
/// `q_target q⁻¹` in axis-angle form for two (Shoemake, "Animating rotation with quaternion
/// curves", SIGGRAPH 1985).
fn alignment_spin(p: &FrameAlignment, q: Quat, hit: &CurveHit) -> Vec3 {
    let a = p.tangent_axis.of(q);
    let t = hit.frame.t * hit.frame.t.dot(a).signum();
    let Some(na) = p.normal_axis else {
        return turn_toward(a, t, p.rate);
    };
    let c = na.of(q);
    let n = hit.frame.n * hit.frame.n.dot(c).signum();
    let mut cols = [Vec3::ZERO; 3];
    cols[p.tangent_axis.index()] = t;
    cols[na.index()] = n;
    let k = 3 - p.tangent_axis.index() - na.index();
    cols[k] = cols[(k + 1) % 3].cross(cols[(k + 2) % 3]);
    let target = Quat::from_mat3(&Mat3::from_cols(cols[0], cols[1], cols[2])).normalize();
    let mut rel = target * q.conjugate();
    if rel.w < 0.0 {
        rel = -rel;
    }
    rel.to_scaled_axis() * p.rate
}
