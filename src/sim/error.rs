//! Errors while a simulation runs.

/// A run that cannot go on.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum SimError {
    /// A spawner failed when its stage started.
    #[error("stage `{stage}`: spawner `{spawner}` failed: {message}")]
    Spawn {
        /// Stage name.
        stage: String,
        /// Spawner name.
        spawner: String,
        /// Why.
        message: String,
    },
    /// A system reported a failure.
    #[error("stage `{stage}` at step {step}: {message}")]
    Failed {
        /// Stage name.
        stage: String,
        /// Global step.
        step: u64,
        /// Why.
        message: String,
    },
    /// `run_stage` named a stage the scene does not have, or one already run.
    #[error("no stage `{0}` left to run")]
    NoSuchStage(String),
}

/// A fault raised by a system during a step; the simulation stops after the step.
#[derive(bevy_ecs::resource::Resource, Debug, Default)]
pub struct Fault(pub Option<String>);

impl Fault {
    /// Record the first fault of a step.
    pub fn raise(&mut self, message: impl Into<String>) {
        if self.0.is_none() {
            self.0 = Some(message.into());
        }
    }
}
