//! Surface reconstruction: mesh types, ball pivoting, normal orientation, cleaning, hole
//! filling, quad remeshing, element quality, mesh metrics, a quality picture, and the isomesh
//! (shell and ribs fused into one closed mesh).
//!
//! The one call for a pipeline is [`stage::reconstruct`] (oriented cloud + [`stage::MeshParams`]
//! -> mesh + [`stage::MeshReport`]).

pub mod ball_pivot;
pub mod cells;
pub mod clean;
pub mod cloud;
pub mod edges;
pub mod error;
pub mod holes;
pub mod isomesh;
pub mod load;
pub mod lscm;
pub mod metrics;
pub mod normals;
pub mod outputs;
pub mod quad;
pub mod quadmesh;
pub mod quality;
pub mod radius;
pub mod render;
pub mod sheet;
pub mod stage;
pub mod system;
pub mod trimesh;
pub mod unfold;
pub mod vertex_faces;

pub use cloud::OrientedCloud;
pub use error::MeshError;
pub use quadmesh::{PolyMesh, QuadMesh};
pub use stage::{MeshMethod, MeshParams, MeshReport, reconstruct};
pub use system::ShellMesh;
pub use trimesh::TriMesh;

/// Registers the `ReconstructMesh`, `LoadMesh` and `Isomesh` stage systems and their outputs.
pub struct MeshPlugin;

impl bevy_app::Plugin for MeshPlugin {
    fn build(&self, app: &mut bevy_app::App) {
        use crate::sim::RegisterSim;
        app.add_sim_system::<MeshParams>();
        app.add_sim_system::<load::LoadMesh>();
        app.add_sim_system::<isomesh::Isomesh>();
        use crate::sim::RegisterOutputs;
        app.add_output("mesh", outputs::mesh_files)
            .add_summary_section("mesh", outputs::mesh_section);
        app.add_output("isomesh", outputs::isomesh_files)
            .add_summary_section("isomesh", outputs::isomesh_section);
    }
}
