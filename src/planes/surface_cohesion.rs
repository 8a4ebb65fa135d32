//! `SurfaceCohesion(...)`: each plane expresses its neighbours in its own frame and moves along
//! its Z axis toward their average point (paper: "implicit surface cohesion"); optionally its Z
//! also turns toward the neighbourhood's tangent-plane normal, so the tripods agree on one surface.

use super::plane::{PlaneState, PlaneView, Steering, add_steering, turn_toward};
use crate::geom::{Hit, fit_plane};
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Implicit-surface cohesion parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurfaceCohesion {
    /// Gain along Z toward the neighbours' average point [1/step^2].
    pub weight: f32,
    /// Neighbour radius [m].
    pub radius: f32,
    /// Fraction per step by which Z turns toward the neighbourhood normal, [0, 1]; 0 disables
    /// it [1/step].
    pub align_rate: f32,
    /// Fewest neighbours (the plane itself not counted) for any effect [planes].
    pub min_neighbours: usize,
}
}

impl Default for SurfaceCohesion {
    fn default() -> Self {
        Self {
            weight: 0.1,
            radius: 0.5,
            align_rate: 0.2,
            min_neighbours: 3,
        }
    }
}

impl SimSystem for SurfaceCohesion {
    const NAME: &'static str = "SurfaceCohesion";
    const PHASE: Phase = Phase::Steer;
    const DOC: &'static str = "Planes move along their Z toward the average of their neighbours (in their own frame) and turn Z to the local normal.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![Need {
            what: "agent planes",
            providers: &["Planes"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.weight >= 0.0 && self.weight <= 1.0) {
            return Err(SystemError::invalid("weight", "in [0, 1]", self.weight));
        }
        if !(0.0..=1.0).contains(&self.align_rate) {
            return Err(SystemError::invalid(
                "align_rate",
                "in [0, 1]",
                self.align_rate,
            ));
        }
        if !(self.radius > 0.0 && self.radius.is_finite()) {
            return Err(SystemError::invalid("radius", "> 0 m", self.radius));
        }
        if self.min_neighbours < 2 {
            return Err("min_neighbours must be >= 2 (a plane needs 3 points)".into());
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        world.init_resource::<Steering>();
        let p = self.clone();
        Ok(system(
            move |mut view: PlaneView, mut steering: ResMut<Steering>| {
                let Some(state) = view.current() else { return };
                let state = &*state;
                add_steering::<Vec<Hit>>(&mut steering, |i, hits| surface(&p, state, i, hits));
            },
        ))
    }
}

/// Plane `i`'s (acceleration, spin). The neighbours' mean in the plane's frame is
/// `m = Rᵀ (mean_j p_j − p_i)`; the move is along Z by `weight · m_z` (paper, "implicit surface
/// cohesion"). Z turns toward the covariance normal of the neighbourhood (Hoppe et al. 1992, §3.2).
fn surface(p: &SurfaceCohesion, state: &PlaneState, i: usize, hits: &mut Vec<Hit>) -> (Vec3, Vec3) {
    let o = state.origins[i];
    state.index.within_into(o, p.radius, hits);
    let neighbours = || {
        hits.iter()
            .filter(move |h| h.index as usize != i)
            .map(|h| state.origins[h.index as usize])
    };
    let count = neighbours().count();
    if count < p.min_neighbours {
        return (Vec3::ZERO, Vec3::ZERO);
    }
    let q = state.rotations[i];
    let mean = neighbours().fold(Vec3::ZERO, |s, x| s + x) / count as f32;
    let local = q.conjugate() * (mean - o);
    let z = q * Vec3::Z;
    let accel = z * (local.z * p.weight);
    let spin = if p.align_rate > 0.0 {
        match fit_plane(neighbours().chain(std::iter::once(o)).map(Vec3::as_dvec3)) {
            Some(f) if !f.is_line_like() => {
                let normal = f.normal().as_vec3().normalize();
                turn_toward(z, normal * normal.dot(z).signum(), p.align_rate)
            }
            _ => Vec3::ZERO,
        }
    } else {
        Vec3::ZERO
    };
    (accel, spin)
}
