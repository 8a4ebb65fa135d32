//! Physarum trails: 3D Jones-type agents, cues, sensing, motor, deposition, trail recording and
//! network analysis of the converged field, and its 3D picture ([`picture`]).
//!
//! One step with the usual scene systems: `EmitCues` (cues feed the field), `Sense` (17-sensor
//! cone, turn toward the best sensor), `Move` (step into a free voxel, one agent per voxel),
//! `Deposit` (depT where the agent moved), `Diffuse` (field kernel), `RecordTrails`;
//! `Shrink` (population shrinkage) and `Recycle` (walls that absorb agents) shape the network
//! toward the Steiner tree of the cues.
//! See [`TrailsPlugin`].

pub mod agent;
mod analyse_system;
mod cue;
pub mod deposit;
pub mod layout;
pub mod motor;
pub mod network;
pub mod outputs;
pub mod picture;
mod record;
mod recycle;
pub mod sampling;
pub mod sense;
pub mod sensor;
mod shrink;
mod spawn;
mod steady;

pub use agent::{Agent, Heading, Moved, Occupancy, Position, TrailsStats};
pub use analyse_system::Network;
pub use cue::{Cue, CueSpec, Cues, EmitCues, SphereCover};
pub use deposit::Deposit;
pub use motor::{Border, Move};
pub use record::{RecordTrails, Trails};
pub use recycle::{RECYCLE_MARGIN, Recycle};
pub use sampling::Sampling;
pub use sense::{Sense, SenseKernel};
pub use shrink::Shrink;
pub use spawn::Agents;
pub use steady::FieldSteady;

use crate::sim::registry::RegisterSim;

/// Registers the physarum behaviours and spawners.
pub struct TrailsPlugin;

impl bevy_app::Plugin for TrailsPlugin {
    fn build(&self, app: &mut bevy_app::App) {
        app.add_sim_spawner::<Agents>()
            .add_sim_spawner::<Cues>()
            .add_sim_system::<EmitCues>()
            .add_sim_system::<Sense>()
            .add_sim_system::<Move>()
            .add_sim_system::<Deposit>()
            .add_sim_system::<RecordTrails>()
            .add_sim_system::<FieldSteady>()
            .add_sim_system::<Shrink>()
            .add_sim_system::<Recycle>()
            .add_sim_system::<network::NetworkParams>();
        use crate::sim::RegisterOutputs;
        app.add_output("trails", outputs::trails_obj)
            .add_output("network", outputs::network_obj)
            .add_output("projections", outputs::field_projections)
            .add_output("trails_picture", outputs::trails_picture)
            .add_summary_section("trails", outputs::trails_section)
            .add_summary_section("network", outputs::network_section);
    }
}
