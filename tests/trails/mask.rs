//! Tests of `trails::network::mask` (clean-up of the binary mask before thinning).

use deep_trails::trails::network::KeepComponents;
use deep_trails::trails::network::grid::Grid;
use glam::DVec3;

use deep_trails::trails::network::mask::*;

use crate::support::networks::unit_cube_grid as grid;

#[test]
fn a_hollow_ball_is_filled_and_an_open_cup_is_not() {
    let g = grid(15);
    let c = DVec3::splat(7.5);
    let shell = |i: usize| {
        let d = Grid::centre(g.coords(i)).distance(c);
        (4.0..6.0).contains(&d)
    };
    let mut mask: Vec<bool> = (0..g.len()).map(shell).collect();
    fill_cavities(&mut mask, &g);
    assert!(mask[g.index(7, 7, 7)], "the cavity is filled");
    // Open the top: the inside now reaches the border and stays background.
    let mut cup: Vec<bool> = (0..g.len())
        .map(|i| shell(i) && g.coords(i)[2] < 10)
        .collect();
    fill_cavities(&mut cup, &g);
    assert!(!cup[g.index(7, 7, 7)]);
}

#[test]
fn components_are_kept_by_rule() {
    let g = grid(12);
    let mut mask = vec![false; g.len()];
    for x in 1..4 {
        mask[g.index(x, 1, 1)] = true; // 3 voxels near the origin
    }
    for x in 5..11 {
        mask[g.index(x, 8, 8)] = true; // 6 voxels far away
    }
    let mut largest = mask.clone();
    keep_components(&mut largest, &g, &[], KeepComponents::Largest);
    assert_eq!(largest.iter().filter(|m| **m).count(), 6);
    let mut near_cue = mask.clone();
    let cue = (DVec3::new(1.5, 1.5, 1.5), 1.0);
    keep_components(&mut near_cue, &g, &[cue], KeepComponents::CueComponents);
    assert_eq!(near_cue.iter().filter(|m| **m).count(), 3);
    let (_, sizes) = label_components(&mask, &g);
    assert_eq!(sizes, vec![0, 3, 6]);
}
