//! Knobs of the network analysis, readable from a scene (RON) with defaults for every field.

use serde::{Deserialize, Serialize};

use super::NetworkError;
use super::scale::{NetworkScale, Thresholds};
use super::simplify::Measure;

/// Which connected components of the thresholded mask are analysed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum KeepComponents {
    /// Every component.
    All,
    /// Components that reach a cue (within cue radius + `cue_tolerance`); every component when
    /// there are no cues. Default.
    #[default]
    CueComponents,
    /// The component with the most voxels (the first one in index order on a tie).
    Largest,
}

crate::sim_params! {
/// Parameters of [`analyse`](super::analyse). Distances on the skeleton are in voxels (they
/// scale with the resolution); every field has a default. The spur length, junction merge
/// distance and angle window default to rules on the field's tube radius and the cues' spacing
/// ([`NetworkScale`](super::scale::NetworkScale)); values given in a scene win.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NetworkParams {
    /// Threshold as a fraction of the reference percentile of the field (dimensionless, in
    /// (0, 1]); fractions of 0.1-0.3 give the same skeleton on converged fields [1].
    pub threshold_fraction: f64,
    /// Percentile (in (0, 100]) of the field values away from the cues that the threshold is a
    /// fraction of [%].
    pub percentile: f64,
    /// Voxels whose centre lies within cue radius + this margin (voxels) of a cue centre are
    /// left out of the percentile, so that the cue peaks do not swamp it [voxels].
    pub cue_exclusion: f64,
    /// Fill enclosed cavities of the mask (background not connected to the grid border)
    /// before thinning [bool].
    pub fill_holes: bool,
    /// Which mask components to analyse: All, CueComponents or Largest [-].
    pub keep: KeepComponents,
    /// Terminal branches shorter than this (voxels, measured along the simplified polyline)
    /// that end at no cue are pruned, shortest first, until none is left; omitted: three tube
    /// radii, at most half the shortest cue spacing
    /// ([`NetworkScale::spur_length`](super::scale::NetworkScale::spur_length)) [voxels].
    pub spur_length: Option<f64>,
    /// With cues, prune every terminal branch that ends at no cue, whatever its length
    /// (shortest first, until none is left): every leaf of a Steiner tree is a cue, so a free
    /// end is no part of the network joining them (arms grown past a cue into a wall of the
    /// field, stubs of a thinned blob). Default false: free ends of `spur_length` or more are
    /// kept, so that the report shows such arms [bool].
    pub prune_free_ends: bool,
    /// Junctions joined by a branch shorter than this (voxels) are merged into one node at the
    /// centroid of their junction voxels; omitted: 1.5 tube radii
    /// ([`NetworkScale::junction_merge_distance`](super::scale::NetworkScale::junction_merge_distance))
    /// [voxels].
    pub junction_merge_distance: Option<f64>,
    /// A terminal node within cue radius + this tolerance (voxels) of a cue centre is joined
    /// to the cue centre (a skeleton stops short of a thick tube's end) [voxels].
    pub cue_tolerance: f64,
    /// Cue snapping distance (voxels, beyond the cue radius): a cue that no skeleton end
    /// reaches but a branch passes this close to is put on that branch, and a junction joined
    /// to a cue by a branch shorter than this moves onto the cue. Where the Steiner tree runs
    /// through a cue (an angle of 120 degrees or more there) the trail tube, some 5 voxels in
    /// radius, rounds the corner; its skeleton passes the cue a few voxels off or forks into a
    /// stub toward it. 8 voxels: the tube's radius plus the skeleton's few voxels of
    /// play; a real junction nearer a cue than that cannot be told from one on the cue [voxels].
    pub cue_snap: f64,
    /// Half-width (in chain points) of the symmetric moving average applied to a branch's
    /// voxel chain before simplification; damps the skeleton's one-voxel zigzag [points].
    pub smoothing: usize,
    /// Douglas-Peucker tolerance (voxels) of the branch polylines that lengths are measured
    /// on [voxels].
    pub simplify_tolerance: f64,
    /// Arc-length window `[from, to]` (voxels from the junction) over which a branch's initial
    /// direction is fitted (on the smoothed chain) for the junction angles: past the voxels
    /// where a thick junction bends the skeleton; omitted: 1.15 to 3.46 tube radii
    /// ([`NetworkScale::angle_window`](super::scale::NetworkScale::angle_window)) [voxels].
    pub angle_window: Option<[f64; 2]>,
}
}

impl Default for NetworkParams {
    fn default() -> Self {
        Self {
            threshold_fraction: 0.2,
            percentile: 99.5,
            cue_exclusion: 4.0,
            fill_holes: true,
            keep: KeepComponents::CueComponents,
            spur_length: None,
            prune_free_ends: false,
            junction_merge_distance: None,
            cue_tolerance: 4.0,
            cue_snap: 8.0,
            smoothing: 3,
            simplify_tolerance: 1.0,
            angle_window: None,
        }
    }
}

impl NetworkParams {
    /// How branch polylines are measured.
    pub fn measure(&self) -> Measure {
        Measure {
            tolerance: self.simplify_tolerance,
            smoothing: self.smoothing,
        }
    }

    /// Check every field's range; the error names the field and what was expected.
    pub fn validate(&self) -> Result<(), NetworkError> {
        let check = |field: &'static str, value: f64, ok: bool, expected: &'static str| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(NetworkError::Param {
                    field,
                    value,
                    expected,
                })
            }
        };
        let f = self.threshold_fraction;
        check(
            "threshold_fraction",
            f,
            f > 0.0 && f <= 1.0,
            "a fraction in (0, 1]",
        )?;
        let p = self.percentile;
        check(
            "percentile",
            p,
            p > 0.0 && p <= 100.0,
            "a percentile in (0, 100]",
        )?;
        for (field, v) in [
            ("cue_exclusion", Some(self.cue_exclusion)),
            ("spur_length", self.spur_length),
            ("junction_merge_distance", self.junction_merge_distance),
            ("cue_tolerance", Some(self.cue_tolerance)),
            ("cue_snap", Some(self.cue_snap)),
        ] {
            if let Some(v) = v {
                check(field, v, v >= 0.0, "a distance >= 0 (voxels)")?;
            }
        }
        let t = self.simplify_tolerance;
        check("simplify_tolerance", t, t > 0.0, "a distance > 0 (voxels)")?;
        if let Some([a, b]) = self.angle_window {
            check("angle_window", a, a >= 0.0, "a start >= 0 (voxels)")?;
            check("angle_window", b, b > a, "an end > the start (voxels)")?;
        }
        Ok(())
    }

    /// The clean-up and angle thresholds: the values given, the omitted ones derived from
    /// `scale` (the tube radius and cue spacing of the analysed field).
    pub fn thresholds(&self, scale: &NetworkScale) -> Thresholds {
        Thresholds {
            spur_length: self.spur_length.unwrap_or_else(|| scale.spur_length()),
            junction_merge_distance: self
                .junction_merge_distance
                .unwrap_or_else(|| scale.junction_merge_distance()),
            angle_window: self.angle_window.unwrap_or_else(|| scale.angle_window()),
        }
    }
}
