//! The length scales of a trail network that the analysis thresholds follow: the tube radius,
//! measured on the thresholded field, and the shortest distance between cues. Distances are in
//! voxels, so every rule scales with the resolution (voxel size) by construction.
//!
//! The fixed thresholds they replace were set for the 2.5-voxel tubes of rasterised test trees
//! and held for converged fields only while the tubes kept that radius; trail tubes of the
//! Physarum model are 4-6 voxels in radius (sensor offset 9 voxels), so a fixed 5-voxel start
//! of the direction-fit window lies inside the junction blob there.

use glam::DVec3;

/// Length scales of one analysed field (voxels).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NetworkScale {
    /// Mean tube radius (voxels): [`tube_radius`] of the mask and its skeleton.
    pub tube_radius: f64,
    /// Shortest distance between two cue centres (voxels); `None` with fewer than 2 cues.
    pub cue_spacing: Option<f64>,
}

/// The thresholds the clean-up and the angle measurement use (voxels), each either given in
/// the scene or derived from a [`NetworkScale`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// Free terminal branches shorter than this are pruned (voxels).
    pub spur_length: f64,
    /// Junctions joined by a shorter branch are merged (voxels).
    pub junction_merge_distance: f64,
    /// Arc-length window of the branch direction fit (voxels from the junction).
    pub angle_window: [f64; 2],
}

/// Mean radius (voxels) of a tube network of `foreground` mask voxels whose curve skeleton has
/// `skeleton` voxels: the cylinder volume `V = pi r^2 L` solved for `r`, with the skeleton's
/// voxel count as its length `L` (a digital curve has one voxel per unit of its longest axis, so
/// `L` is under-counted by at most `sqrt 3` on a diagonal and `r` over-estimated by at most
/// `3^(1/4)`, 1.32 x; by about 1.08 x on a line at 22.5 degrees). At least 1 voxel; 1 for an
/// empty skeleton.
pub fn tube_radius(foreground: usize, skeleton: usize) -> f64 {
    if skeleton == 0 {
        return 1.0;
    }
    (foreground as f64 / (std::f64::consts::PI * skeleton as f64))
        .sqrt()
        .max(1.0)
}

impl NetworkScale {
    /// The scale of a mask of `foreground` voxels, its skeleton of `skeleton` voxels and cues
    /// at `centres` (voxel coordinates).
    pub fn new(foreground: usize, skeleton: usize, centres: &[DVec3]) -> Self {
        let mut spacing: Option<f64> = None;
        for (i, a) in centres.iter().enumerate() {
            for b in &centres[i + 1..] {
                let d = a.distance(*b);
                spacing = Some(spacing.map_or(d, |s| s.min(d)));
            }
        }
        Self {
            tube_radius: tube_radius(foreground, skeleton),
            cue_spacing: spacing,
        }
    }

    /// Default spur length (voxels): three tube radii, at most half the shortest cue spacing.
    /// A stub that thinning leaves where a tube bulges (its rounded end, the blob of a junction)
    /// is about a radius plus the bulge long; three radii (7.5 voxels on 2.5-voxel tubes, where
    /// a fixed 8 voxels was set) prune them on tubes of any radius. The cap keeps a real free
    /// arm, a trail that leaves a cue and stops halfway to the nearest other, in the report.
    pub fn spur_length(&self) -> f64 {
        let r = 3.0 * self.tube_radius;
        self.cue_spacing.map_or(r, |s| r.min(0.5 * s))
    }

    /// Default junction merge distance (voxels): 1.5 tube radii. Where tubes of radius `r`
    /// meet at 120 degrees their union's medial ball at the junction has radius `2r / sqrt 3`
    /// (1.15 r, the distance from the junction to the three reflex edges between the tubes,
    /// Blum 1967): the skeleton may split that one blob into junction voxels within it, which
    /// 1.5 r merges (with the digital skeleton's one voxel of play) while two real junctions a
    /// tube diameter or more apart stay two.
    pub fn junction_merge_distance(&self) -> f64 {
        1.5 * self.tube_radius
    }

    /// Default direction-fit window (voxels from the junction): `[w, 3 w]` with
    /// `w = 2 r / sqrt 3`. Two tubes of radius `r` meeting at an angle `theta` overlap out to
    /// `r / sin(theta / 2)` from the junction, `w` at the 120 degrees of a Steiner tree; inside
    /// that the medial axis of the union bends toward the bisectors (it is made of bisector
    /// segments and parabolic arcs around the reflex edges, Lee 1982), so the fit starts there
    /// and runs over two more such lengths, enough points to average the skeleton's one-voxel
    /// zigzag; on a short branch the measurement also stops `w` before the far node's blob
    /// (see [`measure`](super::report::measure)). On the study's trail fields (tubes of 4.3-6.2 voxels) windows from [3, 10] to
    /// [7, 21] voxels change the pass share of the angle check by 3 of 20 layouts at most: the
    /// window is not what sets the junction angles there.
    pub fn angle_window(&self) -> [f64; 2] {
        let w = 2.0 * self.tube_radius / 3f64.sqrt();
        [w, 3.0 * w]
    }
}
