//! Quad remeshing for shells: triangle pairing by matching, all-quad split, tangential smoothing
//! re-projected onto the input surface (pairing after Remacle et al., "Blossom-Quad", IJNME 2012,
//! then the split of every face into quads, then smoothing).
//!
//! What [`remesh_quads`] does:
//! 1. [`matching`]: score every pair of edge-adjacent triangles by the quality of the quad they
//!    would form and pair them by an approximate maximum-weight matching (greedy by weight, then
//!    augmenting paths to pair the left-over triangles, as in Blossom-Quad, Remacle et al.,
//!    IJNME 89:1102, 2012, without the blossom shrinking).
//! 2. [`split`]: every quad into 4 and every left-over triangle into 3 quads (edge midpoints and
//!    face centres, shared so the mesh stays conforming): the result is all-quad.
//! 3. [`smooth`]: tangential area-weighted centroid smoothing, each step projected back onto
//!    the input triangle surface; boundary vertices stay fixed.

pub mod matching;
pub mod smooth;
pub mod split;

use super::{QuadMesh, TriMesh};

/// Settings of quad remeshing.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QuadParams {
    /// Smoothing iterations after the split (default 8).
    pub smoothing_iterations: usize,
    /// Longest alternating path searched to pair a left-over triangle (edges; default 12).
    pub augment_depth: usize,
}

impl Default for QuadParams {
    fn default() -> Self {
        Self {
            smoothing_iterations: 8,
            augment_depth: 12,
        }
    }
}

/// Counts from quad remeshing.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct QuadStats {
    /// Triangle pairs merged into quads.
    pub paired: usize,
    /// Triangles left unpaired (each became 3 quads).
    pub unpaired: usize,
}

/// Remesh a triangle mesh into an all-quad mesh on the same surface.
pub fn remesh_quads(mesh: &TriMesh, params: &QuadParams) -> (QuadMesh, QuadStats) {
    let pairs = matching::pair_triangles(mesh, params.augment_depth);
    let stats = QuadStats {
        paired: pairs.quads.len(),
        unpaired: pairs.single.len(),
    };
    let mut quads = split::split_all_quad(mesh, &pairs.quads, &pairs.single);
    smooth::smooth_on_surface(&mut quads, mesh, params.smoothing_iterations);
    (quads, stats)
}
