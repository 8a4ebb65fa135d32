//! What scene authors, tests and custom-system writers need in one import.

pub use crate::field::VoxelField;
pub use crate::sim::{
    Clock, Converged, Fault, Need, ParamDoc, Params, Phase, RegisterSim, Seed, SimSpawner,
    SimSystem, Simulation, SimulationBuilder, StableId, StreamRng, SystemConfig, SystemError,
    system,
};
pub use crate::sim_params;
