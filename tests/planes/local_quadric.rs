//! Tests of `planes::local_quadric` (the local surface of a neighbourhood).

use glam::DVec3;

use deep_trails::planes::local_quadric::*;

/// Points on a sphere of radius `r` about the origin, near its north pole.
fn cap(r: f64, spread: f64) -> Vec<(DVec3, f64)> {
    let mut pts = Vec::new();
    for i in -6..=6 {
        for j in -6..=6 {
            let (x, y) = (i as f64 * spread / 6.0, j as f64 * spread / 6.0);
            pts.push((DVec3::new(x, y, (r * r - x * x - y * y).sqrt()), 1.0));
        }
    }
    pts
}

#[test]
fn a_point_inside_a_sphere_projects_onto_it_not_onto_the_chord() {
    // 0.1 m below the pole of a 1.2 m sphere, neighbours within 0.5 m. The chord plane of
    // the neighbours sits about r²/(4R) ≈ 0.05 m below the pole; the quadric finds the pole.
    let (r, o) = (1.2, DVec3::new(0.0, 0.0, 1.1));
    let s = fit_local_surface(o, DVec3::Z, 0.6, &cap(r, 0.4)).unwrap();
    let foot = o + s.normal * s.offset;
    assert!(
        (foot.length() - r).abs() < 1e-3,
        "foot at {}",
        foot.length()
    );
    assert!(s.normal.dot(DVec3::Z) > 0.9999, "normal {}", s.normal);
    assert!((s.offset - 0.1).abs() < 1e-3, "offset {}", s.offset);
}

#[test]
fn the_normal_follows_a_tilted_plane_and_the_up_side() {
    let n = DVec3::new(0.2, -0.3, 1.0).normalize();
    let t = n.any_orthonormal_vector();
    let s = n.cross(t);
    let pts: Vec<_> = (0..49)
        .map(|k| {
            (
                t * ((k % 7) as f64 * 0.05 - 0.15) + s * ((k / 7) as f64 * 0.05 - 0.15),
                2.0,
            )
        })
        .collect();
    let fit = fit_local_surface(n * 0.07, -DVec3::Z, 0.4, &pts).unwrap();
    assert!((fit.normal + n).length() < 1e-9, "normal {}", fit.normal);
    // 1 um: the normal equations of the 6-term quadric square the condition number of
    // the 0.3 m patch (about 1e8), so f64 keeps some 1e-8 m of the offset
    assert!((fit.offset - 0.07).abs() < 1e-6, "offset {}", fit.offset);
}

#[test]
fn collinear_points_give_the_plane_through_them_nearest_the_prior() {
    // Ten points on the x axis: the line fixes the tangent plane up to a turn about x, which the
    // prior normal `up` decides: the plane through the line whose normal is `up` with its x part
    // removed, (0, 0.6, 0.8). The point o is o . n = 0.05 m above it.
    let pts: Vec<_> = (0..10).map(|k| (DVec3::X * k as f64 * 0.01, 1.0)).collect();
    let up = DVec3::new(0.5, 0.6, 0.8).normalize();
    let n = DVec3::new(0.0, 0.6, 0.8);
    let o = DVec3::new(0.05, 0.03, 0.04);
    let s = fit_local_surface(o, up, 0.5, &pts).unwrap();
    assert!((s.normal - n).length() < 1e-9, "normal {}", s.normal);
    assert!((s.offset + 0.05).abs() < 1e-9, "offset {}", s.offset);
    // A prior along the line itself fixes nothing.
    assert!(fit_local_surface(o, DVec3::X, 0.5, &pts).is_none());
}
