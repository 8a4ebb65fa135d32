//! The voxel field of chemo-attractant: a double-buffered f32 grid resource with boundary
//! policies and an optional domain mask, and its diffusion + evaporation kernel.
//!
//! See [`VoxelField`] for the layout and [`Diffuse`] for the kernel; [`FieldPlugin`] registers
//! the `Diffuse` behaviour.

pub mod coverage;
pub mod diffuse;
pub mod grid;
pub mod outputs;
mod spec;

pub use diffuse::{Coefficients, Diffuse, Stencil};
pub use grid::{BYTES_PER_VOXEL, Boundary, VoxelField};
pub use spec::FieldSpec;

use crate::sim::registry::RegisterSim;

/// Registers the field behaviours.
pub struct FieldPlugin;

impl bevy_app::Plugin for FieldPlugin {
    fn build(&self, app: &mut bevy_app::App) {
        use crate::sim::RegisterOutputs;
        app.add_sim_system::<Diffuse>();
        app.add_streamed_output("field", "field.vti", outputs::field_vti)
            .add_summary_section("field", outputs::field_section);
    }
}
