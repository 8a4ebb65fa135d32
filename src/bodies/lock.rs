//! `LockTips(...)`: a pair of tips closer than the lock distance fuses at its midpoint.

use super::components::{BodyCore, TipState};
use super::surface::BodySurface;
use super::tips::{TipQuery, bodies_need, partner_pairs, snapshot};
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Locking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LockTips {
    /// Two paired tips closer than this lock at their midpoint (on the surface) [m].
    pub distance: f32,
}
}

impl Default for LockTips {
    fn default() -> Self {
        Self { distance: 0.02 }
    }
}

impl SimSystem for LockTips {
    const NAME: &'static str = "LockTips";
    const PHASE: Phase = Phase::Integrate;
    const DOC: &'static str = "Paired tips closer than `distance` lock at their midpoint on the surface (when both tentacles reach it).";
    fn needs(&self, _world: &World) -> Vec<Need> {
        bodies_need()
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.distance > 0.0 && self.distance.is_finite()) {
            return Err(SystemError::invalid("distance", "> 0 m", self.distance));
        }
        Ok(())
    }
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        let distance = self.distance;
        Ok(system(
            move |mut tips: TipQuery,
                  cores: Query<&BodyCore>,
                  surface: Option<Res<BodySurface>>| {
                let Some(surface) = surface else { return };
                let all = snapshot(&tips, &cores);
                let mut locks = Vec::new();
                let seeking = |s| match s {
                    TipState::Seeking(e) => Some(e),
                    _ => None,
                };
                for (i, j) in partner_pairs(&all, seeking) {
                    let (a, b) = (&all[i], &all[j]);
                    if b.state != TipState::Seeking(a.entity)
                        || a.position.distance(b.position) > distance
                    {
                        continue;
                    }
                    let m = surface.closest(0.5 * (a.position + b.position)).point;
                    if m.distance(a.core_position) <= a.max_length
                        && m.distance(b.core_position) <= b.max_length
                    {
                        locks.push((a.entity, b.entity, m));
                    }
                }
                for (a, b, m) in locks {
                    for (me, other) in [(a, b), (b, a)] {
                        if let Ok((.., mut tip)) = tips.get_mut(me) {
                            tip.position = m;
                            tip.previous = m;
                            tip.state = TipState::Locked(other);
                        }
                    }
                }
            },
        ))
    }
}
