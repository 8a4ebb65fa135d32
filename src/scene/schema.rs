//! The RON scene schema: a named list of stages over an optional voxel field.

use super::entry::{SpawnEntry, SystemEntry};
use crate::field::FieldSpec;
use serde::Deserialize;

/// A scene file.
///
/// ```ron
/// Scene(
///     name: "quickstart",
///     seed: 1,
///     field: Field(dims: (96, 96, 32), voxel_size: 0.05),
///     stages: [
///         Stage(
///             name: "trails",
///             spawn: [Cues(cues: [Point(at: (1.0, 1.0, 0.8))]), Agents(count: 2000)],
///             run: Steps(1500),
///             systems: [EmitCues(), Sense(), Move(), Deposit(), Diffuse()],
///         ),
///     ],
/// )
/// ```
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A name for the run (summary.json `scene`).
    pub name: String,
    /// Seed of all random streams (default 1); `--seed` overrides it.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// The voxel field of chemo-attractant shared by the stages (none by default).
    #[serde(default)]
    pub field: Option<FieldSpec>,
    /// Stages, run in order.
    pub stages: Vec<StageSpec>,
}

fn default_seed() -> u64 {
    1
}

/// One stage: what it spawns when it starts, how long it runs, and its systems.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "Stage")]
pub struct StageSpec {
    /// Stage name (unique in the scene).
    pub name: String,
    /// Spawners run once when the stage starts, in order.
    #[serde(default)]
    pub spawn: Vec<SpawnEntry>,
    /// When the stage ends.
    pub run: RunSpec,
    /// Behaviours; within a phase they run in this order.
    #[serde(default)]
    pub systems: Vec<SystemEntry>,
}

/// How long a stage runs.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub enum RunSpec {
    /// Exactly this many steps.
    Steps(u64),
    /// Until a check system reports convergence, at most `max_steps`.
    Until {
        /// Step cap.
        max_steps: u64,
    },
    /// Only the stage's `Finish` systems run (no steps): for analysis or hand-off stages.
    Once,
}
