//! The simulation clock.

use bevy_ecs::prelude::*;

/// Step counters, advanced by the engine at the start of every step.
#[derive(Resource, Debug, Clone, Default)]
pub struct Clock {
    /// Steps run since the simulation started (all stages), counting the current one from 1.
    pub step: u64,
    /// Steps run in the current stage, counting the current one from 1.
    pub stage_step: u64,
    /// Index of the current stage in the scene.
    pub stage: usize,
}

/// Set by a check system when its convergence criterion is met; a stage with `until`
/// ends at the end of the step in which this became true.
#[derive(Resource, Debug, Clone, Default)]
pub struct Converged {
    /// True once the stage's criterion holds.
    pub done: bool,
    /// Which system said so, and why.
    pub reason: String,
}

pub(crate) fn advance_clock(mut clock: ResMut<Clock>) {
    clock.step += 1;
    clock.stage_step += 1;
}
