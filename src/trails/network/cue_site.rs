//! A cue (food source) as the network analysis sees it: a world-space centre and a radius.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A cue site: where a food source sits and how far it reaches.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CueSite {
    /// Centre of the cue in world coordinates (metres).
    pub centre: DVec3,
    /// Radius of the cue (metres, >= 0; 0 for a point cue).
    pub radius: f64,
}

impl CueSite {
    /// A cue at `centre` (metres) with `radius` (metres).
    pub fn new(centre: DVec3, radius: f64) -> Self {
        Self { centre, radius }
    }
}
