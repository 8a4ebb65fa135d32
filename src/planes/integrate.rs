//! `PlaneIntegrate(...)`: gathers the plane components into the [`PlaneState`] (so edits made
//! by other systems earlier in the step are the base), applies the behaviours' sums (velocity
//! damping, speed and turn caps), writes the plane components, re-indexes and ends the stage at
//! equilibrium.
//!
//! Equilibrium is measured on the net drift: the mean distance each plane moved from where it
//! was `window` steps before, per step, below `tolerance`. Planes at rest still jitter (the
//! separation and the cohesions trade a few tenths of a millimetre every step), so their
//! per-step displacement never falls below a tight tolerance while their net drift does; a
//! plane still travelling toward the surface drifts as far as it moves.
//!
//! The drift budget says which behaviour keeps the planes moving. Summing the update
//! v ← (1 − c)(v + a), x ← x + v over a window of W steps gives each plane's net move
//! D = ((1 − c)/c) (Σ a + v₀ − v_W) exactly while the speed cap does not bind (a geometric
//! series of the damped velocity; Hairer, Lubich & Wanner 2006, §I.1 for the scheme). Split
//! Σ a by behaviour and project on the move's direction D/|D|: the projections of the
//! behaviours and of the velocity change add up to |D|, so their means over the planes, per
//! step, add up to the mean drift ([`PlanesStats::contributions`]).

use super::plane::{AgentPlane, CHUNK, PlaneState, PlaneVelocity, Steering};
use super::stats::{DriftSpread, PlanesStats};
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Converged, Fault, Phase, StableId};
use bevy_ecs::prelude::*;
use glam::{Quat, Vec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Integration and equilibrium parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlaneIntegrate {
    /// Fraction of the velocity removed per step, [0, 1) [1/step].
    pub damping: f32,
    /// Speed cap [m/step].
    pub max_speed: f32,
    /// Turn cap [deg/step].
    pub max_turn_deg: f32,
    /// Equilibrium: mean net drift of the origins over the window, per step, below this
    /// [m/step].
    pub tolerance: f32,
    /// Equilibrium: the window the drift is measured over [steps].
    pub window: u64,
}
}

impl Default for PlaneIntegrate {
    fn default() -> Self {
        Self {
            damping: 0.3,
            max_speed: 0.05,
            max_turn_deg: 10.0,
            tolerance: 1e-4,
            window: 20,
        }
    }
}

impl SimSystem for PlaneIntegrate {
    const NAME: &'static str = "PlaneIntegrate";
    const PHASE: Phase = Phase::Integrate;
    const DOC: &'static str = "Moves and turns the planes (damping, caps); converged when the mean net drift over a window, per step, is below tolerance.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![Need {
            what: "agent planes",
            providers: &["Planes"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(0.0..1.0).contains(&self.damping) {
            return Err(SystemError::invalid("damping", "in [0, 1)", self.damping));
        }
        if !(self.max_speed > 0.0 && self.max_speed.is_finite()) {
            return Err(SystemError::invalid(
                "max_speed",
                "> 0 m/step",
                self.max_speed,
            ));
        }
        if !(self.max_turn_deg > 0.0 && self.max_turn_deg <= 180.0) {
            return Err(SystemError::invalid(
                "max_turn_deg",
                "in (0, 180]",
                self.max_turn_deg,
            ));
        }
        if self.tolerance.is_nan() || self.tolerance <= 0.0 || self.window == 0 {
            return Err("tolerance > 0 and window >= 1 are needed".into());
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        world.init_resource::<Steering>();
        world.init_resource::<PlanesStats>();
        let p = self.clone();
        // origins at the start of the current window, and the steps since
        let mut anchor: Vec<Vec3> = Vec::new();
        let mut since: u64 = 0;
        let mut budget = DriftBudget::default();
        Ok(system(
            move |clock: Res<Clock>,
                  state: Option<ResMut<PlaneState>>,
                  mut steering: ResMut<Steering>,
                  mut stats: ResMut<PlanesStats>,
                  mut conv: ResMut<Converged>,
                  mut fault: ResMut<Fault>,
                  mut planes: Query<(
                Entity,
                &'static StableId,
                &'static mut AgentPlane,
                &'static mut PlaneVelocity,
            )>| {
                let Some(mut state) = state else { return };
                if clock.stage_step == 1 {
                    anchor.clear();
                }
                if let Err(e) = state.gather(&planes.as_readonly(), clock.step) {
                    fault.raise(e);
                    return;
                }
                let n = state.len();
                if steering.accel.len() != n {
                    steering.reset(n);
                }
                let moved = integrate(&p, &mut state, &steering);
                budget.add(&steering);
                steering.reset(n);
                if let Some(k) = (0..n).find(|&k| {
                    !(state.origins[k].is_finite()
                        && state.velocities[k].is_finite()
                        && state.rotations[k].is_finite())
                }) {
                    fault.raise(format!(
                        "plane {} became non-finite (origin {}, velocity {})",
                        state.ids[k], state.origins[k], state.velocities[k]
                    ));
                    return;
                }
                for k in 0..n {
                    if let Ok((_, _, mut plane, mut vel)) = planes.get_mut(state.entities[k]) {
                        plane.origin = state.origins[k];
                        plane.rotation = state.rotations[k];
                        vel.0 = state.velocities[k];
                    }
                }
                if let Err(e) = state.reindex() {
                    fault.raise(e);
                    return;
                }
                // Sequential sum in index order: the same for any thread count.
                let mean = if n > 0 {
                    moved.iter().sum::<f64>() / n as f64
                } else {
                    0.0
                };
                stats.steps += 1;
                stats.tolerance = p.tolerance as f64;
                stats.window = p.window;
                stats.last_mean_displacement = mean;
                if anchor.len() != n {
                    anchor = state.origins.clone();
                    since = 0;
                    budget.restart(&state.velocities);
                    return;
                }
                since += 1;
                if since < p.window {
                    return;
                }
                // Sequential sum in index order, as above.
                let mut drifts: Vec<f64> = state
                    .origins
                    .iter()
                    .zip(&anchor)
                    .map(|(o, a)| o.distance(*a) as f64)
                    .collect();
                let drift = drifts.iter().sum::<f64>() / (n as f64 * since as f64);
                stats.last_mean_drift = drift;
                // per plane and step, for the spread
                drifts.iter_mut().for_each(|d| *d /= since as f64);
                stats.drift = DriftSpread::of(&mut drifts);
                stats.contributions = budget.shares(&p, &state, &anchor, since);
                budget.restart(&state.velocities);
                anchor.copy_from_slice(&state.origins);
                since = 0;
                if drift < p.tolerance as f64 {
                    stats.converged = true;
                    conv.done = true;
                    conv.reason = format!(
                        "planes: mean drift {drift:.2e} m/step over {} steps below {:.1e}",
                        p.window, p.tolerance
                    );
                }
            },
        ))
    }
}

/// Semi-implicit Euler with linear damping: v ← (1 − c)(v + a), |v| ≤ v_max, x ← x + v; the
/// frame turns by the summed rotation vector, capped, and is renormalised (Hairer, Lubich &
/// Wanner, Geometric Numerical Integration, 2006, §I.1: symplectic Euler). Returns each plane's
/// displacement, m.
fn integrate(p: &PlaneIntegrate, state: &mut PlaneState, steering: &Steering) -> Vec<f64> {
    let max_turn = p.max_turn_deg.to_radians();
    let mut moved = vec![0.0f64; state.len()];
    let PlaneState {
        origins,
        rotations,
        velocities,
        ..
    } = state;
    origins
        .par_chunks_mut(CHUNK)
        .zip(rotations.par_chunks_mut(CHUNK))
        .zip(velocities.par_chunks_mut(CHUNK))
        .zip(moved.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(c, (((o, r), v), m))| {
            for k in 0..o.len() {
                let i = c * CHUNK + k;
                let mut vel = (v[k] + steering.accel[i]) * (1.0 - p.damping);
                let speed = vel.length();
                if speed > p.max_speed {
                    vel *= p.max_speed / speed;
                }
                v[k] = vel;
                o[k] += vel;
                m[k] = vel.length() as f64;
                let mut spin: Vec3 = steering.spin[i];
                let angle = spin.length();
                if angle > max_turn {
                    spin *= max_turn / angle;
                }
                if angle > 0.0 {
                    r[k] = (Quat::from_scaled_axis(spin) * r[k]).normalize();
                }
            }
        });
    moved
}

/// The behaviours' accelerations summed over the current window, per plane, and the velocities
/// at its start: the terms of the drift budget (see the module doc).
#[derive(Default)]
struct DriftBudget {
    /// (behaviour, Σ a per plane over the window, m/step²); one entry per behaviour name.
    sums: Vec<(&'static str, Vec<Vec3>)>,
    /// Velocities at the window's start, m/step.
    start_velocity: Vec<Vec3>,
}

impl DriftBudget {
    /// Start a window at the planes' current `velocities`.
    fn restart(&mut self, velocities: &[Vec3]) {
        self.sums.clear();
        self.start_velocity = velocities.to_vec();
    }

    /// Add this step's parts (same-named behaviours share one sum).
    fn add(&mut self, steering: &Steering) {
        for (name, part) in &steering.parts {
            let k = match self.sums.iter().position(|(n, _)| n == name) {
                Some(k) => k,
                None => {
                    self.sums.push((name, vec![Vec3::ZERO; part.len()]));
                    self.sums.len() - 1
                }
            };
            let sum = &mut self.sums[k].1;
            if sum.len() != part.len() {
                sum.clear();
                sum.resize(part.len(), Vec3::ZERO);
            }
            sum.iter_mut().zip(part).for_each(|(s, a)| *s += *a);
        }
    }

    /// Each behaviour's share of the mean drift over the `steps`-step window that began at
    /// `anchor`, m/step, then the velocity change's as `"velocity change"`: the mean over the
    /// planes of ((1 − c)/c) Σ a · D/|D| per step (see the module doc). Empty when the damping
    /// is 0 (the budget needs c > 0) or the planes changed in the window. Sequential sums in
    /// index order: the same for any thread count.
    fn shares(
        &self,
        p: &PlaneIntegrate,
        state: &PlaneState,
        anchor: &[Vec3],
        steps: u64,
    ) -> Vec<(String, f64)> {
        let n = state.len();
        if p.damping <= 0.0
            || self.start_velocity.len() != n
            || self.sums.iter().any(|(_, s)| s.len() != n)
        {
            return Vec::new();
        }
        let gain = f64::from((1.0 - p.damping) / p.damping) / (n as f64 * steps as f64);
        let dirs: Vec<Vec3> = state
            .origins
            .iter()
            .zip(anchor)
            .map(|(o, a)| (*o - *a).normalize_or_zero())
            .collect();
        let share = |terms: &mut dyn Iterator<Item = Vec3>| {
            gain * terms
                .zip(&dirs)
                .map(|(t, d)| f64::from(t.dot(*d)))
                .sum::<f64>()
        };
        let mut out: Vec<(String, f64)> = self
            .sums
            .iter()
            .map(|(name, sum)| (name.to_string(), share(&mut sum.iter().copied())))
            .collect();
        let dv = &mut self
            .start_velocity
            .iter()
            .zip(&state.velocities)
            .map(|(v0, v)| *v0 - *v);
        out.push(("velocity change".to_string(), share(dv)));
        out
    }
}
