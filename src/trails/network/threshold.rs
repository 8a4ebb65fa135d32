//! The binary mask of the network: a fraction of a high percentile of the field, with the
//! percentile computed away from the cue peaks (the cue peaks would swamp it otherwise).

use glam::DVec3;

use super::grid::Grid;

/// `p`-th percentile (0-100) of `values` with linear interpolation between closest ranks
/// (Hyndman & Fan 1996, definition 7, numpy's default). `None` when `values` is empty.
pub fn percentile(values: &mut [f32], p: f64) -> Option<f32> {
    if values.is_empty() {
        return None;
    }
    let rank = (p / 100.0).clamp(0.0, 1.0) * (values.len() - 1) as f64;
    let lo = rank.floor() as usize;
    let frac = rank - lo as f64;
    let (_, lo_value, upper) = values.select_nth_unstable_by(lo, f32::total_cmp);
    let lo_value = *lo_value;
    let hi_value = upper.iter().copied().fold(f32::INFINITY, f32::min);
    if frac == 0.0 || upper.is_empty() {
        return Some(lo_value);
    }
    Some((lo_value as f64 + frac * (hi_value as f64 - lo_value as f64)) as f32)
}

/// The reference level: the `p`-th percentile of the field values of voxels farther than
/// `radius + exclusion` (voxel units) from every cue (`(centre, radius)` in voxel coordinates).
/// Falls back to all voxels when the cues cover the whole grid. `None` for an empty grid.
pub fn reference_level(
    field: &[f32],
    grid: &Grid,
    cues: &[(DVec3, f64)],
    exclusion: f64,
    p: f64,
) -> Option<f32> {
    let mut excluded = vec![false; field.len()];
    for &(centre, radius) in cues {
        for i in grid.voxels_within(centre, radius + exclusion) {
            excluded[i] = true;
        }
    }
    let mut kept: Vec<f32> = field
        .iter()
        .zip(&excluded)
        .filter(|(_, e)| !**e)
        .map(|(v, _)| *v)
        .collect();
    if kept.is_empty() {
        kept = field.to_vec();
    }
    percentile(&mut kept, p)
}

/// Voxels strictly above `threshold`. A threshold <= 0 (an empty field) gives an empty mask:
/// a field of zeros holds no network.
pub fn binary_mask(field: &[f32], threshold: f32) -> Vec<bool> {
    if threshold <= 0.0 {
        return vec![false; field.len()];
    }
    field.iter().map(|&v| v > threshold).collect()
}
