//! Network analysis of a converged field: how long is the trail network, where are its
//! junctions and at what angles do branches meet, are all cues connected, and how does it
//! compare with the Steiner minimal tree and the minimum spanning tree of the cues.
//!
//! The pipeline ([`analyse`]):
//! 1. [`threshold`]: a fraction of a high percentile of the field computed away from the
//!    cue peaks; [`mask`]: cavity filling and component selection.
//! 2. [`thinning`]: Lee, Kashyap & Chu (1994) 3D thinning to a curve skeleton, with
//!    [`simple_point`] tests by topological numbers.
//! 3. [`graph`]: the skeleton graph; [`scale`]: the tube radius and cue spacing that the
//!    omitted thresholds follow; [`prune`]: cue joining, junction merging, spur pruning.
//! 4. [`simplify`]: lengths on Douglas-Peucker polylines; [`angles`]: junction angles;
//!    [`report`]: the result. [`steiner`] and [`mst`] are usable on their own.

pub mod analyse;
pub mod angles;
mod cue_site;
mod error;
pub mod graph;
pub mod grid;
pub mod mask;
pub mod mst;
pub mod params;
pub mod prune;
pub mod report;
pub mod scale;
pub mod simple_point;
pub mod simplify;
pub mod steiner;
pub mod thinning;
pub mod threshold;

pub use analyse::analyse;
pub use cue_site::CueSite;
pub use error::NetworkError;
pub use mst::{minimum_spanning_tree, minimum_spanning_tree_length};
pub use params::{KeepComponents, NetworkParams};
pub use report::{NetworkBranch, NetworkGraph, NetworkNode, NetworkReport};
pub use scale::{NetworkScale, Thresholds};
pub use steiner::{
    SteinerTree, fermat_torricelli_length, steiner_minimal_tree, steiner_minimal_tree_length,
};
