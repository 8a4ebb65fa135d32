//! Tests of `mesh::isomesh::smooth_min` (the smooth minimum that blends the shell and the ribs).

use deep_trails::mesh::isomesh::smooth_min;

#[test]
fn smooth_min_is_the_minimum_away_from_the_blend_and_below_it_inside() {
    assert_eq!(smooth_min(1.0, 3.0, 0.5), 1.0);
    assert_eq!(smooth_min(1.0, 3.0, 0.0), 1.0);
    // at a = b the dip is k / 4
    assert!((smooth_min(2.0, 2.0, 0.4) - 1.9).abs() < 1e-6);
}
