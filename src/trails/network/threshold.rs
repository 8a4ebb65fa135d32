//! The binary mask of the network: a fraction of a high percentile of the field, with the
//! percentile computed away from the cue peaks (the cue peaks would swamp it otherwise).

use glam::DVec3;

use super::grid::Grid;

/// `p`-th percentile (0-100) of `values` with linear interpolation between closest ranks
/// (Hyndman & Fan 1996, definition 7, numpy's default). `None` when `values` is empty.
pub(crate) fn percentile(values: &mut [f32], p: f64) -> Option<f32> {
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
pub(crate) fn reference_level(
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
pub(crate) fn binary_mask(field: &[f32], threshold: f32) -> Vec<bool> {
    if threshold <= 0.0 {
        return vec![false; field.len()];
    }
    field.iter().map(|&v| v > threshold).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_interpolates_like_numpy() {
        // numpy.percentile([1, 2, 3, 4, 5], 62.5) == 3.5; 100 -> 5; 0 -> 1.
        let mut v = [5.0, 3.0, 1.0, 4.0, 2.0];
        assert_eq!(percentile(&mut v, 62.5), Some(3.5));
        assert_eq!(percentile(&mut v, 100.0), Some(5.0));
        assert_eq!(percentile(&mut v, 0.0), Some(1.0));
        assert_eq!(percentile(&mut [], 50.0), None);
    }

    #[test]
    fn cue_peaks_are_left_out_of_the_reference() {
        // A 20^3 field: 2% of voxels at 1.0 (a "network"), one cue ball at 1000.
        let grid = Grid {
            dims: [20, 20, 20],
            origin: DVec3::ZERO,
            voxel_size: 1.0,
        };
        let mut field = vec![0.0f32; grid.len()];
        for (i, v) in field.iter_mut().enumerate() {
            if i % 50 == 0 {
                *v = 1.0;
            }
        }
        let cue = (DVec3::new(10.0, 10.0, 10.0), 2.0);
        for i in grid.voxels_within(cue.0, cue.1 + 1.0) {
            field[i] = 1000.0;
        }
        let with = reference_level(&field, &grid, &[cue], 2.0, 99.5).unwrap();
        let without = reference_level(&field, &grid, &[], 2.0, 99.5).unwrap();
        assert_eq!(with, 1.0);
        assert_eq!(without, 1000.0);
    }
}
