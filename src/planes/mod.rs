//! Agent planes: oriented planes drawn to the trajectories that flock into an implicit surface
//! and hand on an oriented point cloud (paper: "Agent planes and implicit surface", Fig. 5).
//!
//! The [`AgentPlane`] and [`PlaneVelocity`] components are the truth: a user system may edit
//! them (or spawn and despawn planes) in any phase, and the next planes system gathers the
//! change into the dense [`PlaneState`] the behaviours read (see [`PlaneView`]).
//!
//! # What one step does
//! 1. `Steer`: the first behaviour gathers the components into [`PlaneState`]; each behaviour
//!    reads the planes as they were at the start of the step and adds its contribution to
//!    [`Steering`]:
//!    [`CurveCohesion`] (toward the closest point on the nearest trajectory),
//!    [`FrameAlignment`] (tripod toward the trajectory frame there), [`SurfaceCohesion`]
//!    (onto the quadric surface fitted to the neighbours and nearby curve samples, Z toward its
//!    normal), [`Separation`] (even spacing).
//! 2. `Integrate`: [`PlaneIntegrate`] gathers again (edits made since are honoured), applies
//!    damping and caps, writes the [`AgentPlane`] and [`PlaneVelocity`] components, rebuilds the
//!    k-d tree and ends an `Until` stage at equilibrium: the planes' mean net drift over
//!    `window` steps, per step, is below `tolerance` (jitter in place does not count); the
//!    stage's `max_steps` is the cap. The `planes`
//!    summary section says which of the two ended the stage.
//! 3. `Finish` (once): [`PlaneCloud`] orients the normals consistently (Hoppe et al. 1992,
//!    [`crate::geom::orient_normals`]; the only orientation pass of a scene) and inserts the
//!    [`PointCloud`] for the mesh stage.
//!
//! Every planes system needs a `Planes(...)` spawner in its stage or an earlier one; the curve
//! behaviours also a `Trajectories(...)`. Without them the scene does not build.
//!
//! # Planes that wrap the trajectories
//! Planes are born anywhere in the trajectories' bounding volume. Those out of range of every
//! curve are pulled to the nearest curve by [`CurveCohesion`]'s `fallback_weight` (not culled
//! and respawned: see there why). Near the curves, [`SurfaceCohesion`]'s quadric fit puts them
//! on the surface the curves span, without the inward pull of centroid averaging on convex
//! sheets (Taubin 1995), and [`CurveCohesion`]'s `slack` lets them spread between curves.
//!
//! Spawn with `Trajectories(source: Trails | Obj("curves.obj"), spacing, smoothing, trim_start,
//! trim_end)` then `Planes(count)`. `smoothing` (points, default 0 = off) averages each polyline
//! over that many points before resampling: wiggly curves a few mm apart otherwise make a
//! washboard of nearest-point wells the planes creep across without settling. `trim_start` and
//! `trim_end` (points, default 0) drop a polyline's first and last points first: a recorded
//! trail starts with the agent's walk from its spawn point to the network, off the sheet.
//!
//! ```ron
//! Stage(
//!     name: "planes",
//!     spawn: [Trajectories(source: Obj("scenes/curves/saddle.obj"), spacing: 0.05), Planes(count: 2000)],
//!     run: Until(max_steps: 600),
//!     systems: [CurveCohesion(), FrameAlignment(), SurfaceCohesion(), Separation(), PlaneIntegrate(), PlaneCloud()],
//! )
//! ```

mod axis;
mod cloud;
mod curve_cohesion;
mod curve_hits;
mod frame_alignment;
mod integrate;
pub mod local_quadric;
pub mod obj_curves;
pub mod outputs;
mod plane;
pub mod render;
mod separation;
mod spawn;
pub mod stats;
mod surface_cohesion;
pub mod trajectories;

pub use axis::Axis;
pub use cloud::{PlaneCloud, PointCloud};
pub use curve_cohesion::CurveCohesion;
pub use curve_hits::CurveHits;
pub use frame_alignment::FrameAlignment;
pub use integrate::PlaneIntegrate;
pub use plane::{
    AgentPlane, CHUNK, PlaneRows, PlaneState, PlaneVelocity, PlaneView, Steering, add_steering,
    turn_toward,
};
pub use render::planes_png;
pub use separation::Separation;
pub use spawn::{LoadTrajectories, Planes, TrajectorySource, random_rotation, refresh_state};
pub use stats::{DriftSpread, PlanesStats, planes_section};
pub use surface_cohesion::{SurfaceCohesion, SurfaceFit};
pub use trajectories::{CurveHit, FrameSample, Trajectories};

use crate::sim::registry::RegisterSim;

/// Registers the agent-plane behaviours and spawners.
pub struct PlanesPlugin;

impl bevy_app::Plugin for PlanesPlugin {
    fn build(&self, app: &mut bevy_app::App) {
        app.add_sim_spawner::<LoadTrajectories>()
            .add_sim_spawner::<Planes>()
            .add_sim_system::<CurveCohesion>()
            .add_sim_system::<FrameAlignment>()
            .add_sim_system::<SurfaceCohesion>()
            .add_sim_system::<Separation>()
            .add_sim_system::<PlaneIntegrate>()
            .add_sim_system::<PlaneCloud>();
        use crate::sim::RegisterOutputs;
        app.add_output("planes", outputs::planes_ply)
            .add_output("planes picture", outputs::planes_picture)
            .add_summary_section("planes", planes_section);
    }
}
