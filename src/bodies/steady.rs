//! `BodiesSteady(...)`: ends the bodies stage when the share of locked tips stops changing, and
//! keeps the stage's counts and rate ([`BodiesStats`]).

use super::components::{BodyCore, Tip};
use super::tips::bodies_need;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Converged, Phase};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;

crate::sim_params! {
/// Convergence of the bodies stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BodiesSteady {
    /// Steps over which the share of locked tips must stay the same [steps].
    pub window: u64,
}
}

impl Default for BodiesSteady {
    fn default() -> Self {
        Self { window: 100 }
    }
}

/// Counts of the bodies stage, updated every step.
#[derive(Resource, Debug, Clone, Default)]
pub struct BodiesStats {
    /// Steps run.
    pub steps: u64,
    /// Tips in total.
    pub tips: usize,
    /// Locked tips.
    pub locked: usize,
    /// Wall time from the first step to the last [s].
    pub seconds: f64,
}

impl BodiesStats {
    /// Locked share of the tips [1].
    pub fn locked_share(&self) -> f64 {
        if self.tips == 0 {
            0.0
        } else {
            self.locked as f64 / self.tips as f64
        }
    }
}

impl SimSystem for BodiesSteady {
    const NAME: &'static str = "BodiesSteady";
    const PHASE: Phase = Phase::Check;
    const DOC: &'static str =
        "Converged when the share of locked tips has not changed for `window` steps.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        bodies_need()
    }
    fn validate(&self) -> Result<(), SystemError> {
        if self.window == 0 {
            return Err(SystemError::invalid("window", ">= 1 step", self.window));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        world.init_resource::<BodiesStats>();
        let window = self.window;
        let mut start: Option<Instant> = None;
        let mut unchanged = 0u64;
        Ok(system(
            move |clock: Res<Clock>,
                  tips: Query<&Tip>,
                  cores: Query<&BodyCore>,
                  mut stats: ResMut<BodiesStats>,
                  mut conv: ResMut<Converged>| {
                if clock.stage_step == 1 {
                    start = Some(Instant::now());
                    unchanged = 0;
                }
                let locked = tips.iter().filter(|t| t.is_locked()).count();
                if clock.stage_step > 1 && locked == stats.locked {
                    unchanged += 1;
                } else {
                    unchanged = 0;
                }
                *stats = BodiesStats {
                    steps: clock.stage_step,
                    tips: tips.iter().count(),
                    locked,
                    seconds: start.map_or(0.0, |s| s.elapsed().as_secs_f64()),
                };
                if unchanged >= window {
                    conv.done = true;
                    conv.reason = format!(
                        "{locked} of {} tips of {} bodies locked, unchanged for {window} steps",
                        stats.tips,
                        cores.iter().count()
                    );
                }
            },
        ))
    }
}
