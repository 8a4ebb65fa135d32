//! Agent bodies and the performative ornament (after Snooks' behavioural formation): bodies
//! placed on a shell from its stress grow tentacles whose tips seek, meet and lock with the tips
//! of neighbouring bodies; the locked lines form the [`OrnamentNetwork`], built as carbon-fibre
//! ribs and re-analysed with the shell.
//!
//! A stage of bodies spawns them with `Bodies(...)` ([`place`]: density proportional to the bare
//! shell's stress, cores along the principal stress direction) and runs one system per
//! behaviour, in this order within a step:
//! 1. `SeekTips` (Sense, [`seek`]): free tips pair with the nearest free tip of another body in
//!    range and field of view, the next closest when the nearest is taken;
//! 2. `MigrateTips` (Integrate, [`migrate`]): paired tips move toward their midpoint, free tips
//!    stretch along their tentacle;
//! 3. `SurfaceConstraint` ([`constrain`]): tips go back onto the shell (closest point);
//! 4. `StretchLimit` ([`stretch`]): no tentacle is longer than its maximum length;
//! 5. `LockTips` ([`lock`]): paired tips closer than the lock distance fuse;
//! 6. `BodiesSteady` (Check, [`steady`]): the stage ends when the locked share stops changing;
//! 7. `RelaxLocked` (End, [`relax`]): lock points slide to straighten their lines;
//! 8. `BuildOrnament` (Finish, [`build`]): the locked lines become the [`OrnamentNetwork`].
//!
//! `OrnamentAnalysis(...)` ([`ornament`]) then runs the bare shell's FE model again with the
//! elements under the network as a thicker carbon-fibre part ([`carbon`]).

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "negated comparisons such as !(x > 0.0) deliberately reject NaN as well"
)]

pub mod build;
pub mod carbon;
pub mod components;
pub mod constrain;
pub mod lock;
pub mod migrate;
pub mod network;
pub mod ornament;
pub mod outputs;
pub mod place;
pub mod relax;
pub mod render;
pub mod seek;
pub mod steady;
pub mod stress;
pub mod stretch;
pub mod surface;
pub mod tips;

pub use components::{BodyCore, BodyTentacles, Tentacle, TentacleOf, Tip, TipState};
pub use network::OrnamentNetwork;
pub use ornament::{OrnamentResults, OrnamentSummary};
pub use surface::BodySurface;

/// Errors of the bodies stage.
#[derive(Debug, thiserror::Error)]
pub enum BodiesError {
    /// The shell cannot carry bodies.
    #[error("bodies: {0}")]
    Surface(String),
}

impl From<BodiesError> for crate::sim::SystemError {
    fn from(e: BodiesError) -> Self {
        Self::Other(e.to_string())
    }
}

/// Registers the bodies spawner, behaviours, ornament analysis, outputs and summary sections.
pub struct BodiesPlugin;

impl bevy_app::Plugin for BodiesPlugin {
    fn build(&self, app: &mut bevy_app::App) {
        use crate::sim::{RegisterOutputs, RegisterSim};
        app.add_sim_spawner::<place::Bodies>()
            .add_sim_system::<seek::SeekTips>()
            .add_sim_system::<migrate::MigrateTips>()
            .add_sim_system::<constrain::SurfaceConstraint>()
            .add_sim_system::<stretch::StretchLimit>()
            .add_sim_system::<lock::LockTips>()
            .add_sim_system::<steady::BodiesSteady>()
            .add_sim_system::<relax::RelaxLocked>()
            .add_sim_system::<build::BuildOrnament>()
            .add_sim_system::<ornament::OrnamentAnalysis>();
        app.add_output("bodies", outputs::network_files)
            .add_summary_section("bodies", outputs::bodies_section)
            .add_output("ornament", outputs::ornament_files)
            .add_summary_section("ornament", outputs::ornament_section);
    }
}
