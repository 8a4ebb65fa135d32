//! `MigrateTips(...)`: paired tips move toward their common midpoint; free tips stretch along
//! their tentacle's direction.

use super::components::{BodyCore, TipState};
use super::tips::{TipQuery, bodies_need, snapshot};
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Tip migration and stretching.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MigrateTips {
    /// Largest step of a paired tip toward the midpoint of its pair [m/step].
    pub speed: f32,
    /// Growth of a free tip along its tentacle's direction [m/step].
    pub growth: f32,
}
}

impl Default for MigrateTips {
    fn default() -> Self {
        Self {
            speed: 0.02,
            growth: 0.01,
        }
    }
}

impl SimSystem for MigrateTips {
    const NAME: &'static str = "MigrateTips";
    const PHASE: Phase = Phase::Integrate;
    const DOC: &'static str =
        "Paired tips move toward their common midpoint; free tips stretch along their tentacle.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        bodies_need()
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.speed > 0.0 && self.speed.is_finite()) {
            return Err(SystemError::invalid("speed", "> 0 m/step", self.speed));
        }
        if !(self.growth >= 0.0 && self.growth.is_finite()) {
            return Err(SystemError::invalid("growth", ">= 0 m/step", self.growth));
        }
        Ok(())
    }
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        let p = self.clone();
        Ok(system(
            move |mut tips: TipQuery, cores: Query<&BodyCore>| {
                let all = snapshot(&tips, &cores);
                // Positions of this step's start, so a pair's two moves see the same midpoint.
                let position_of =
                    |e: Entity| all.iter().find(|t| t.entity == e).map(|t| t.position);
                let moves: Vec<(Entity, glam::Vec3)> = all
                    .iter()
                    .map(|t| {
                        let to = match t.state {
                            TipState::Seeking(other) => {
                                position_of(other).map_or(t.position, |q| {
                                    let d = 0.5 * (q - t.position);
                                    t.position + d.clamp_length_max(p.speed)
                                })
                            }
                            TipState::Free => t.position + p.growth * t.direction,
                            TipState::Locked(_) => t.position,
                        };
                        (t.entity, to)
                    })
                    .collect();
                for (e, to) in moves {
                    if let Ok((.., mut tip)) = tips.get_mut(e) {
                        tip.previous = tip.position;
                        tip.position = to;
                    }
                }
            },
        ))
    }
}
