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
    /// Per-plane net drift over the last full window, per step: its distribution.
    pub drift: DriftSpread,
    /// The drift budget of the last full window: (behaviour name, its share of the mean drift,
    /// m/step), then `"velocity change"`; the shares add up to `last_mean_drift` while the
    /// speed cap does not bind (see [`super::PlaneIntegrate`]). A positive share drives the
    /// planes where they went, a negative one holds them back.
    pub contributions: Vec<(String, f64)>,
}

/// Distribution of the planes' per-plane net drift per step over one window, m/step: where
/// the mean comes from (a whole sheet creeping, or a few planes chattering).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DriftSpread {
    /// Median, m/step.
    pub median: f64,
    /// 90th percentile, m/step.
    pub p90: f64,
    /// 99th percentile, m/step.
    pub p99: f64,
    /// Largest, m/step.
    pub max: f64,
    /// Planes per decade: drift below 1e-6, [1e-6, 1e-5), ..., [1e-3, 1e-2), 1e-2 and more.
    pub decades: [usize; 6],
}

impl DriftSpread {
    /// The spread of `drifts` (m/step, any order; sorted in place).
    pub fn of(drifts: &mut [f64]) -> Self {
        if drifts.is_empty() {
            return Self::default();
        }
        drifts.sort_unstable_by(f64::total_cmp);
        let n = drifts.len();
        let q = |f: f64| drifts[((f * (n - 1) as f64).round() as usize).min(n - 1)];
        let mut decades = [0usize; 6];
        for &d in drifts.iter() {
            let k = if d < 1e-6 {
                0
            } else {
                ((d.log10() + 7.0).floor() as usize).min(5)
            };
            decades[k] += 1;
        }
        Self {
            median: q(0.5),
            p90: q(0.9),
            p99: q(0.99),
            max: drifts[n - 1],
            decades,
        }
    }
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
/// `last_mean_displacement` m/step, `last_mean_drift` m/step over the last window, `drift`: per-plane drift `median`, `p90`, `p99`,
/// `max` m/step and `decades`, planes per decade from below 1e-6 to 1e-2 and more,
/// `contributions`: each behaviour's and the velocity change's share of the drift, m/step),
/// `mean_distance_to_trajectories`, `spacing_cv`,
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
            "drift": {
                "median": stats.drift.median,
                "p90": stats.drift.p90,
                "p99": stats.drift.p99,
                "max": stats.drift.max,
                "decades": stats.drift.decades,
            },
            "contributions": stats
                .contributions
                .iter()
                .map(|(name, share)| (name.clone(), json!(share)))
                .collect::<serde_json::Map<String, Value>>(),
        },
        "mean_distance_to_trajectories": mean_distance,
        "spacing_cv": spacing_cv(state),
        "flipped_normals_fixed": stats.flipped_normals_fixed,
    }))
}
