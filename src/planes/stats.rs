//! The `planes` section of `summary.json` and the counters behind it.

use super::plane::PlaneState;
use super::trajectories::Trajectories;
use bevy_ecs::prelude::*;
use serde_json::{Value, json};

/// Counters kept by the planes systems.
#[derive(Resource, Debug, Clone, Default)]
pub struct PlanesStats {
    /// Plane steps integrated.
    pub steps: u64,
    /// True once the equilibrium criterion held.
    pub converged: bool,
    /// Mean displacement in the last step, m.
    pub last_mean_displacement: f64,
    /// Normals flipped by the consistent orientation.
    pub flipped_normals_fixed: u64,
    /// Mean net drift per step over the last full window, m/step.
    pub last_mean_drift: f64,
    /// Equilibrium tolerance on the mean drift, m/step.
    pub tolerance: f64,
    /// Steps the drift is measured over.
    pub window: u64,
}

/// Coefficient of variation (standard deviation / mean) of nearest-neighbour distances of the
/// plane origins; `None` with fewer than two planes.
pub fn spacing_cv(state: &PlaneState) -> Option<f64> {
    if state.len() < 2 {
        return None;
    }
    let d: Vec<f64> = state
        .origins
        .iter()
        .map(|&o| {
            state
                .index
                .nearest_n(o, 2)
                .get(1)
                .map_or(0.0, |h| h.distance as f64)
        })
        .collect();
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    (mean > 0.0).then(|| var.sqrt() / mean)
}

/// Mean distance from the plane origins to the closest point of the trajectories, m.
pub fn mean_distance_to_trajectories(state: &PlaneState, tr: &Trajectories) -> Option<f64> {
    if state.is_empty() {
        return None;
    }
    let mut scratch = Vec::new();
    let sum: f64 = state
        .origins
        .iter()
        .map(|&o| {
            tr.nearest(o, &mut scratch)
                .map_or(0.0, |h| h.distance as f64)
        })
        .sum();
    Some(sum / state.len() as f64)
}

/// The `planes` summary section: `count`, `steps`, `converged`, `stopped_by` (`"equilibrium"`
/// or `"step cap"`), `equilibrium` (`tolerance` m/step, `window` steps,
/// `last_mean_displacement` m/step, `last_mean_drift` m/step over the last window), `mean_distance_to_trajectories`, `spacing_cv`,
/// `flipped_normals_fixed`; `None` when no planes ran. [`super::PlanesPlugin`]
/// registers it as the `planes` section.
pub fn planes_section(world: &World) -> Option<Value> {
    let stats = world.get_resource::<PlanesStats>()?;
    let state = world.get_resource::<PlaneState>()?;
    let mean_distance = world
        .get_resource::<Trajectories>()
        .and_then(|tr| mean_distance_to_trajectories(state, tr));
    Some(json!({
        "count": state.len(),
        "steps": stats.steps,
        "converged": stats.converged,
        "stopped_by": if stats.converged { "equilibrium" } else { "step cap" },
        "equilibrium": {
            "tolerance": stats.tolerance,
            "window": stats.window,
            "last_mean_displacement": stats.last_mean_displacement,
            "last_mean_drift": stats.last_mean_drift,
        },
        "mean_distance_to_trajectories": mean_distance,
        "spacing_cv": spacing_cv(state),
        "flipped_normals_fixed": stats.flipped_normals_fixed,
    }))
}
