//! Tests of `geom::normal` (tangent plane of a neighbourhood).

use glam::DVec3;

use deep_trails::geom::normal::*;

#[test]
fn tilted_grid_gives_its_normal_and_a_line_is_line_like() {
    let nrm = DVec3::new(0.3, -0.2, 1.0).normalize();
    let u = nrm.any_orthonormal_vector();
    let v = nrm.cross(u);
    let pts: Vec<DVec3> = (0..25)
        .map(|k| u * (k % 5) as f64 * 0.1 + v * (k / 5) as f64 * 0.1 + DVec3::ONE)
        .collect();
    let f = fit_plane(pts.iter().copied()).unwrap();
    assert!(f.normal().dot(nrm).abs() > 1.0 - 1e-12);
    assert!(!f.is_line_like());
    // A 5 x 5 grid of spacing 0.1 has variance 0.02 m² along each in-plane axis.
    assert!((f.eigenvalues[1] - 0.02).abs() < 1e-12 && (f.eigenvalues[2] - 0.02).abs() < 1e-12);
    assert!(f.centroid.distance(DVec3::ONE + (u + v) * 0.2) < 1e-12);
    let line: Vec<DVec3> = (0..5).map(|k| u * k as f64).collect();
    assert!(fit_plane(line.iter().copied()).unwrap().is_line_like());
    assert!(fit_plane(line[..2].iter().copied()).is_none());
}
