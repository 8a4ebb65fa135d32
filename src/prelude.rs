//! What scene authors, tests and custom-system writers need in one import.

pub use crate::field::VoxelField;
pub use crate::sim::{
    Clock, Converged, Fault, ParamDoc, Phase, RegisterSim, Seed, SimSpawner, SimSystem, Simulation,
    SimulationBuilder, StableId, StreamRng, SystemConfig, param, system,
};
