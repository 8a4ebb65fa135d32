//! `StretchLimit()`: no tentacle is longer than its maximum length (core-to-tip distance), and the
//! tip stays on the surface.

use super::components::BodyCore;
use super::surface::BodySurface;
use super::tips::{TipQuery, bodies_need, limited};
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Stretch limit (no parameters: each tentacle carries its maximum length).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StretchLimit {}
}

impl SimSystem for StretchLimit {
    const NAME: &'static str = "StretchLimit";
    const PHASE: Phase = Phase::Integrate;
    const DOC: &'static str =
        "A tip beyond its tentacle's maximum length is pulled back along its move, on the surface.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        bodies_need()
    }
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        Ok(system(
            |mut tips: TipQuery, cores: Query<&BodyCore>, surface: Option<Res<BodySurface>>| {
                let Some(surface) = surface else { return };
                for (_, _, tentacle, of, mut tip) in &mut tips {
                    let Ok(core) = cores.get(of.0) else { continue };
                    if tip.position.distance(core.position) > tentacle.max_length {
                        tip.position = limited(
                            &surface,
                            core.position,
                            tentacle.max_length,
                            tip.previous,
                            tip.position,
                        );
                    }
                }
            },
        ))
    }
}
