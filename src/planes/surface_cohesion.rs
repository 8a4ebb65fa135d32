//! `SurfaceCohesion(...)`: each plane moves onto the surface its neighbours span (paper:
//! "implicit surface cohesion"); optionally its Z also turns toward that surface's normal, so
//! the tripods agree on one surface.
//!
//! Two fits, chosen by `fit`:
//! - `Quadric` (default): a weighted least-squares quadric height field over the neighbours'
//!   tangent plane (the moving least squares projection of Levin 2003 and Alexa et al. 2003, see
//!   [`super::local_quadric`]); the plane moves along the fitted normal by its offset to that
//!   surface. The fit keeps the curvature, so a convex sheet does not shrink. Trajectory
//!   samples within the radius enter the fit too (weight `curve_weight` each): the curves lie
//!   on the surface they span, so they anchor it where planes are still scattered.
//! - `Centroid`: the paper's rule, a move along Z toward the neighbours' average point. That is
//!   a Laplacian step, which pulls a sheet of mean curvature H inward by about H r² per step
//!   share (Taubin, "A signal processing approach to fair surface design", SIGGRAPH 1995): kept
//!   for comparison and for clouds with too few neighbours for a quadric.

use super::local_quadric::fit_local_surface;
use super::plane::{PlaneState, PlaneView, Steering, add_steering, turn_toward};
use super::trajectories::Trajectories;
use crate::geom::{Hit, fit_plane};
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use glam::{DVec3, Vec3};
use serde::{Deserialize, Serialize};

/// The local surface a plane moves onto.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SurfaceFit {
    /// Weighted quadric height field (moving least squares); keeps curvature (default).
    #[default]
    Quadric,
    /// The neighbours' average point along Z (paper); shrinks convex sheets.
    Centroid,
}

crate::sim_params! {
/// Implicit-surface cohesion parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurfaceCohesion {
    /// `Quadric` (moving least squares, default) or `Centroid` (the paper's average) [-].
    pub fit: SurfaceFit,
    /// Gain toward the fitted surface (acceleration = weight × offset) [1/step^2].
    pub weight: f32,
    /// Neighbour radius [m].
    pub radius: f32,
    /// Fraction per step by which Z turns toward the neighbourhood normal, [0, 1]; 0 disables
    /// it [1/step].
    pub align_rate: f32,
    /// Fewest neighbours (the plane itself not counted; trajectory samples count in the
    /// `Quadric` fit) for any effect [planes].
    pub min_neighbours: usize,
    /// Weight of each trajectory sample within the radius in the `Quadric` fit, relative to a
    /// neighbour plane's 1; 0 fits the planes alone [-].
    pub curve_weight: f32,
}
}

impl Default for SurfaceCohesion {
    fn default() -> Self {
        Self {
            fit: SurfaceFit::Quadric,
            weight: 0.1,
            radius: 0.5,
            align_rate: 0.2,
            min_neighbours: 3,
            curve_weight: 20.0,
        }
    }
}

impl SimSystem for SurfaceCohesion {
    const NAME: &'static str = "SurfaceCohesion";
    const PHASE: Phase = Phase::Steer;
    const DOC: &'static str = "Planes move onto their neighbours' (and nearby trajectories') fitted quadric surface, or along Z toward the neighbours' average (fit: Centroid), and turn Z to the local normal.";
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
        if !(self.curve_weight >= 0.0 && self.curve_weight.is_finite()) {
            return Err(SystemError::invalid(
                "curve_weight",
                ">= 0",
                self.curve_weight,
            ));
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
            move |mut view: PlaneView,
                  trajectories: Option<Res<Trajectories>>,
                  mut steering: ResMut<Steering>| {
                let Some(state) = view.current() else { return };
                let state = &*state;
                let curves = trajectories.as_deref().filter(|_| p.curve_weight > 0.0);
                match p.fit {
                    SurfaceFit::Centroid => {
                        add_steering::<Vec<Hit>>(&mut steering, Self::NAME, |i, hits| {
                            centroid(&p, state, i, hits)
                        })
                    }
                    SurfaceFit::Quadric => {
                        add_steering::<Scratch>(&mut steering, Self::NAME, |i, s| {
                            quadric(&p, state, curves, i, s)
                        })
                    }
                }
            },
        ))
    }
}

/// Plane `i`'s (acceleration, spin). The neighbours' mean in the plane's frame is
/// `m = Rᵀ (mean_j p_j − p_i)`; the move is along Z by `weight · m_z` (paper, "implicit surface
/// cohesion"). Z turns toward the covariance normal of the neighbourhood (Hoppe et al. 1992, §3.2).
fn centroid(
    p: &SurfaceCohesion,
    state: &PlaneState,
    i: usize,
    hits: &mut Vec<Hit>,
) -> (Vec3, Vec3) {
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

/// Per-chunk buffers of the quadric fit: plane hits, trajectory hits, weighted points.
type Scratch = (Vec<Hit>, Vec<Hit>, Vec<(DVec3, f64)>);

/// Plane `i`'s (acceleration, spin) toward the moving least squares surface of its neighbour
/// planes and the trajectory samples within the radius (Alexa et al., IEEE TVCG 2003): the
/// move is `weight · offset` along the fitted normal, Z turns toward that normal. The fit's
/// prior normal is the sum of the plane's and its neighbours' Z (on Z's side), so a plane next
/// to a single straight curve lies in the sheet its neighbours agree on instead of standing
/// across it.
fn quadric(
    p: &SurfaceCohesion,
    state: &PlaneState,
    curves: Option<&Trajectories>,
    i: usize,
    (hits, curve_hits, points): &mut Scratch,
) -> (Vec3, Vec3) {
    let o = state.origins[i];
    state.index.within_into(o, p.radius, hits);
    points.clear();
    points.extend(
        hits.iter()
            .filter(|h| h.index as usize != i)
            .map(|h| (state.origins[h.index as usize].as_dvec3(), 1.0)),
    );
    if let Some(tr) = curves {
        tr.index().within_into(o, p.radius, curve_hits);
        let w = p.curve_weight as f64;
        let samples = tr.samples();
        points.extend(
            curve_hits
                .iter()
                .map(|h| (samples[h.index as usize].p.as_dvec3(), w)),
        );
    }
    if points.len() < p.min_neighbours {
        return (Vec3::ZERO, Vec3::ZERO);
    }
    let z = state.rotations[i] * Vec3::Z;
    // The prior normal of the fit: the plane's Z and its neighbours' (each turned to Z's side),
    // summed; it fixes the tangent plane where the points do not (along a single curve).
    let prior = hits
        .iter()
        .filter(|h| h.index as usize != i)
        .map(|h| state.rotations[h.index as usize] * Vec3::Z)
        .fold(z, |s, zj| s + zj * zj.dot(z).signum());
    let prior = prior.try_normalize().unwrap_or(z);
    let Some(s) = fit_local_surface(o.as_dvec3(), prior.as_dvec3(), p.radius as f64, points) else {
        return (Vec3::ZERO, Vec3::ZERO);
    };
    let normal = s.normal.as_vec3();
    let accel = normal * (s.offset as f32 * p.weight);
    let spin = if p.align_rate > 0.0 {
        turn_toward(z, normal, p.align_rate)
    } else {
        Vec3::ZERO
    };
    (accel, spin)
}
