//! `Deposit(...)`: agents that moved add chemo-attractant at their voxel (Jones 2010 depT).

use super::agent::{Agent, Moved, Position};
use crate::field::VoxelField;
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Deposition parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Deposit {
    /// depT: amount added per successful move (Jones 2010) [field units].
    pub amount: f32,
}
}

impl Default for Deposit {
    fn default() -> Self {
        Self { amount: 5.0 }
    }
}

impl SimSystem for Deposit {
    const NAME: &'static str = "Deposit";
    const PHASE: Phase = Phase::Deposit;
    const DOC: &'static str = "Agents that moved deposit depT into their voxel.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![Need {
            what: "physarum agents",
            providers: &["Agents"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.amount.is_finite() && self.amount >= 0.0) {
            return Err(SystemError::invalid("amount", ">= 0", self.amount));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        let amount = self.amount;
        Ok(system(
            move |mut field: ResMut<VoxelField>,
                  agents: Query<(&Position, &Moved), With<Agent>>| {
                // One agent per voxel, so no two deposits land on the same voxel: the sum does not
                // depend on visiting order.
                let field = &mut *field;
                for (p, m) in &agents {
                    if m.0
                        && let Some(i) = field.index_of(p.0)
                    {
                        field.values_mut()[i] += amount;
                    }
                }
            },
        ))
    }
}
