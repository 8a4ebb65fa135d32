//! Tests of `trails::network::threshold` (the binary mask of the network).

use deep_trails::trails::network::grid::Grid;
use glam::DVec3;

use deep_trails::trails::network::threshold::*;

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
