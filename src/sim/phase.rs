//! The ordered phases of one simulation step.

use bevy_ecs::schedule::SystemSet;

/// Phases of one step, run in this order (chained once by the engine).
///
/// Behaviours put their systems into a phase; inside a phase the scene's order decides.
/// `Finish` systems do not run every step: they run once when their stage ends
/// (network analysis, hand-off of trails to the next stage...).
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub enum Phase {
    /// Clock advance and per-step bookkeeping.
    Begin,
    /// Spatial indices (KD-trees) rebuilt from current positions.
    Spatial,
    /// Fixed emitters (cues) add stimulus to the field.
    Emit,
    /// Agents sample their environment.
    Sense,
    /// Agents change heading or velocity from what they sensed.
    Steer,
    /// Positions are advanced.
    Integrate,
    /// Agents deposit into shared fields.
    Deposit,
    /// Field kernels (diffusion, evaporation).
    Field,
    /// Recording of histories (trails, samples).
    Record,
    /// Convergence and sanity checks.
    Check,
    /// Last phase of a step.
    End,
    /// Runs once when the stage ends, not every step.
    Finish,
}
