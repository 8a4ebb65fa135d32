//! Tests of `trails::network::mst` (euclidean minimum spanning trees of point sets (any dimension,
//! here 3D)).

use glam::DVec3;

use deep_trails::trails::network::mst::*;

#[test]
fn square_and_triangle_match_analytic_lengths() {
    let a = 2.5;
    let sq = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(a, 0.0, 0.0),
        DVec3::new(a, a, 0.0),
        DVec3::new(0.0, a, 0.0),
    ];
    assert!((minimum_spanning_tree_length(&sq) - 3.0 * a).abs() < 1e-12);
    let tri = [
        DVec3::ZERO,
        DVec3::new(a, 0.0, 0.0),
        DVec3::new(a / 2.0, a * 3f64.sqrt() / 2.0, 0.0),
    ];
    assert!((minimum_spanning_tree_length(&tri) - 2.0 * a).abs() < 1e-12);
    assert_eq!(minimum_spanning_tree(&tri).len(), 2);
    assert_eq!(minimum_spanning_tree_length(&tri[..1]), 0.0);
}

#[test]
fn collinear_points_span_their_extent() {
    let pts: Vec<DVec3> = [3.0, -1.0, 7.0, 0.5]
        .iter()
        .map(|&x| DVec3::new(x, 2.0 * x, -x))
        .collect();
    let extent = DVec3::new(8.0, 16.0, -8.0).length();
    assert!((minimum_spanning_tree_length(&pts) - extent).abs() < 1e-12);
}
