//! Explicit shell finite elements: Belytschko-Tsay shells, materials, loads, central-difference
//! integration, LS-DYNA keyword decks (issue 5; formulas in `reference/fe.md`).
//!
//! How a run goes:
//! 1. a [`Model`] comes from a keyword deck ([`deck::read_deck`]) or a shell mesh ([`stage`]);
//! 2. [`Solver::new`] validates it and builds the world: node and shell entities, the dense
//!    [`state::FeState`] resource, loads, clock and the per-cycle [`world::FeStep`] schedule;
//! 3. [`Solver::run`] optionally relaxes (dynamic relaxation), then steps the transient with the
//!    central-difference scheme and samples histories and frames;
//! 4. [`FeResults`] holds everything; [`output`] writes `nodout.csv`, `glstat.csv`, `.vtu`/`.pvd`
//!    and the `fe` summary; [`render`] draws `deformed.png` and `history.png`.
//!
//! In a scene, the `Structure(...)` system ([`system`]) does the same on the shell mesh of a
//! mesh stage and leaves the FE node and shell entities, with their results, in the scene world.

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "negated comparisons such as !(x > 0.0) deliberately reject NaN as well"
)]

pub mod constraints;
pub mod damping;
pub mod deck;
pub mod error;
pub mod hourglass;
pub mod integrator;
pub mod lanes;
pub mod loads;
pub mod mass;
pub mod material;
pub mod model;
pub mod output;
pub mod outputs;
pub mod render;
pub mod shell;
pub mod solver;
pub mod stage;
pub mod state;
pub mod system;
pub mod timestep;
pub mod warping;
pub mod world;

pub use error::{ModelError, RunError};
pub use model::Model;
pub use output::{FeResults, FeSummary};
pub use solver::{Solver, run_model};
pub use system::StructureResults;

/// Registers the `Structure` stage system.
pub struct FePlugin;

impl bevy_app::Plugin for FePlugin {
    fn build(&self, app: &mut bevy_app::App) {
        use crate::sim::RegisterSim;
        app.add_sim_system::<stage::StructureParams>();
        use crate::sim::RegisterOutputs;
        app.add_output("fe", outputs::fe_files)
            .add_summary_section("fe", outputs::fe_section);
    }
}

/// Any failure of an FE run (model or run).
#[derive(Debug, thiserror::Error)]
pub enum FeError {
    /// The model is invalid.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The run stopped.
    #[error(transparent)]
    Run(#[from] RunError),
}
