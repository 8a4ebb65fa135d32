//! Tests of `trails::network::grid` (geometry of the dense voxel field the analysis reads).

use glam::DVec3;

use deep_trails::trails::network::grid::*;

#[test]
fn index_round_trips_and_centres_follow_the_convention() {
    let g = Grid {
        dims: [4, 3, 2],
        origin: DVec3::new(1.0, 2.0, 3.0),
        voxel_size: 0.5,
    };
    for i in 0..g.len() {
        let c = g.coords(i);
        assert_eq!(g.index(c[0], c[1], c[2]), i);
    }
    assert_eq!(g.index(1, 2, 1), 1 + 4 * (2 + 3));
    let w = g.to_world(Grid::centre([1, 2, 1]));
    assert!((w - DVec3::new(1.75, 3.25, 3.75)).length() < 1e-12);
    assert!((g.to_voxel(w) - DVec3::new(1.5, 2.5, 1.5)).length() < 1e-12);
}

#[test]
fn voxels_within_matches_brute_force() {
    let g = Grid {
        dims: [9, 8, 7],
        origin: DVec3::ZERO,
        voxel_size: 1.0,
    };
    let c = DVec3::new(2.2, 7.9, 3.1);
    let fast = g.voxels_within(c, 2.7);
    let slow: Vec<usize> = (0..g.len())
        .filter(|&i| Grid::centre(g.coords(i)).distance(c) <= 2.7)
        .collect();
    assert_eq!(fast, slow);
}
