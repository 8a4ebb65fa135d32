//! `RelaxLocked(...)`: the shared tip of a locked pair slides toward the midpoint of the two
//! cores, straightening the locked line (shorter ribs) while both tentacles keep their limits.

use super::components::{BodyCore, TipState};
use super::surface::BodySurface;
use super::tips::{TipQuery, bodies_need, partner_pairs, snapshot};
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Relaxation of locked lines.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RelaxLocked {
    /// Fraction of the way to the cores' midpoint a lock point moves per step [1].
    pub rate: f32,
}
}

impl Default for RelaxLocked {
    fn default() -> Self {
        Self { rate: 0.1 }
    }
}

impl SimSystem for RelaxLocked {
    const NAME: &'static str = "RelaxLocked";
    const PHASE: Phase = Phase::End;
    const DOC: &'static str = "Lock points slide toward the midpoint of their two cores, on the surface and within both stretch limits.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        bodies_need()
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.rate >= 0.0 && self.rate <= 1.0) {
            return Err(SystemError::invalid("rate", "in [0, 1]", self.rate));
        }
        Ok(())
    }
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        let rate = self.rate;
        Ok(system(
            move |mut tips: TipQuery,
                  cores: Query<&BodyCore>,
                  surface: Option<Res<BodySurface>>| {
                let Some(surface) = surface else { return };
                let all = snapshot(&tips, &cores);
                let mut moves = Vec::new();
                let locked = |s| match s {
                    TipState::Locked(e) => Some(e),
                    _ => None,
                };
                for (i, j) in partner_pairs(&all, locked) {
                    let (a, b) = (&all[i], &all[j]);
                    let target = surface
                        .closest(0.5 * (a.core_position + b.core_position))
                        .point;
                    let m = surface.closest(a.position.lerp(target, rate)).point;
                    if m.distance(a.core_position) <= a.max_length
                        && m.distance(b.core_position) <= b.max_length
                    {
                        moves.push((a.entity, b.entity, m));
                    }
                }
                for (a, b, m) in moves {
                    for e in [a, b] {
                        if let Ok((.., mut tip)) = tips.get_mut(e) {
                            tip.position = m;
                            tip.previous = m;
                        }
                    }
                }
            },
        ))
    }
}
