//! The design study: many cue layouts of one base scene, each run through the chain (trails,
//! planes, mesh, structure), filtered, measured and ranked, on one machine or spread over a
//! cluster.
//!
//! Casalnuovo & Erioli (Deep Trails, sec. 3.3) tested "94 geometries ... obtained as the
//! multiple possible orientations of the meshes computed by the multi-agent systems ... by
//! varying the cues distribution in space", filtered out layouts whose cues share an X, Y or Z
//! coordinate, and chose meshes by "maximum surface area, minimum stress, minimum displacement
//! and maximum horizontality". Here:
//! 1. [`spec`]: the study file names a base scene and lists the layouts (listed, seeded random
//!    in a box, a grid), the filter, the orientations, the criteria's thresholds and the weights;
//! 2. [`layout`]: the layouts become variants `v000`, `v001`, ...;
//! 3. [`filter`]: a layout with three cues sharing a coordinate is rejected before it runs, a
//!    non-manifold mesh or one in pieces after the mesh stage;
//! 4. [`variant`]: the base scene with the variant's cues ([`scene_text`]) runs stage by stage;
//!    the [`criteria`] are measured per orientation;
//! 5. [`runner`]: variants run in parallel on the rayon pool, each written atomically to
//!    `DIR/variants/<id>/`; finished ones are skipped on a rerun; a [`shard`] runs every N-th;
//! 6. [`ranking`] and [`table`]: the Pareto front and the weighted score, `study.csv`;
//!    [`outputs`]: summary, contact sheet, scatter plots, the best variant's scene.

pub mod criteria;
pub mod filter;
pub mod layout;
pub mod outputs;
pub mod ranking;
pub mod runner;
pub mod scene_text;
pub mod shard;
pub mod spec;
pub mod table;
pub mod variant;

pub use runner::{Prepared, RunReport, collect, prepare, run};
pub use shard::Shard;
pub use spec::StudySpec;

/// Why a study could not run or collect.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A bad study file, base scene or study folder (file, line and column when known).
    #[error("{0}")]
    Input(crate::scene::SceneError),
    /// Reading or writing the study folder failed.
    #[error("{0}")]
    Io(String),
}
