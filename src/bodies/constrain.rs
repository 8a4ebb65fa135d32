//! `SurfaceConstraint()`: tips stay on the shell (moved to the closest point of its triangles).

use super::surface::BodySurface;
use super::tips::{TipQuery, bodies_need};
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Surface constraint (no parameters).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurfaceConstraint {}
}

impl SimSystem for SurfaceConstraint {
    const NAME: &'static str = "SurfaceConstraint";
    const PHASE: Phase = Phase::Integrate;
    const DOC: &'static str = "Every tip moves to the closest point of the shell surface.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        bodies_need()
    }
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        Ok(system(
            |mut tips: TipQuery, surface: Option<Res<BodySurface>>| {
                let Some(surface) = surface else { return };
                for (.., mut tip) in &mut tips {
                    if !tip.is_locked() {
                        tip.position = surface.closest(tip.position).point;
                    }
                }
            },
        ))
    }
}
