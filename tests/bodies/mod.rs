//! Agent bodies and the ornament: tip seeking on constructed cases, the stretch limit and the
//! surface constraint, the ornament network as a graph, the carbon-rib part (strain energy of a
//! two-part cantilever against beam theory, the two-part deck), and the ornament scene.
//!
//! The kernels' own tests: the carbon-rib cross-section.

mod carbon;
mod network;
mod ornament_scene;
mod rib_part;
mod seeking;
