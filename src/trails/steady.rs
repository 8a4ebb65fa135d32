//! `FieldSteady(...)`: ends an `Until` stage when the field's total stops changing.

use crate::field::VoxelField;
use crate::sim::registry::{SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Converged, Phase};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Convergence check on the field total.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FieldSteady {
    /// Relative change of the total over one window below which the field counts as steady [1].
    pub tolerance: f64,
    /// Comparison window [steps].
    pub window: u64,
}
}

impl Default for FieldSteady {
    fn default() -> Self {
        Self {
            tolerance: 1e-3,
            window: 200,
        }
    }
}

impl SimSystem for FieldSteady {
    const NAME: &'static str = "FieldSteady";
    const PHASE: Phase = Phase::Check;
    const DOC: &'static str =
        "Converged when the field total changes by less than `tolerance` over `window` steps.";
    fn validate(&self) -> Result<(), SystemError> {
        if self.tolerance.is_nan() || self.tolerance <= 0.0 || self.window == 0 {
            return Err("tolerance > 0 and window >= 1 are needed".into());
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        let p = self.clone();
        let mut last: Option<f64> = None;
        Ok(system(
            move |clock: Res<Clock>, field: Res<VoxelField>, mut conv: ResMut<Converged>| {
                if clock.stage_step == 1 {
                    last = None;
                }
                if !clock.stage_step.is_multiple_of(p.window) {
                    return;
                }
                let t = field.total();
                if let Some(prev) = last
                    && prev > 0.0
                    && ((t - prev) / prev).abs() < p.tolerance
                {
                    conv.done = true;
                    conv.reason = format!(
                        "field total steady to {:.2e} over {} steps",
                        p.tolerance, p.window
                    );
                }
                last = Some(t);
            },
        ))
    }
}
