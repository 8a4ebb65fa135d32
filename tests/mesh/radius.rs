//! The automatic ball radius: the k-NN density spacing of an even cloud is its hexagonal spacing.

use crate::support::samples;
use deep_trails::geom::PointIndex;
use deep_trails::mesh::radius::spacing;

#[test]
fn spacing_of_even_sphere_matches_hexagonal_spacing() {
    let n = 5000;
    let c = samples::sphere(n, 1.0);
    let idx = PointIndex::build(&c.points).unwrap();
    let s = spacing(&c.points, &idx);
    let hex = samples::hex_spacing(4.0 * std::f64::consts::PI, n);
    assert!((s / hex - 1.0).abs() < 0.1, "{s} vs {hex}");
}
