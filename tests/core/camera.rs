//! Tests of `render::camera` (orthographic camera fitted to a bounding box).

use glam::Vec3;

use deep_trails::render::camera::*;

const EPS: f32 = 1e-4;

#[test]
fn top_view_maps_box_to_pixels_without_margin() {
    // A 100 x 50 box fills a 100 x 50 image exactly: x -> x, y -> 50 - y (screen y down).
    let cam = Camera::fit_with_margin(
        Vec3::ZERO,
        Vec3::new(100.0, 50.0, 10.0),
        View::Top,
        100,
        50,
        0.0,
    );
    let (x, y, _) = cam.project(Vec3::new(0.0, 0.0, 0.0));
    assert!((x - 0.0).abs() < EPS && (y - 50.0).abs() < EPS, "{x} {y}");
    let (x, y, _) = cam.project(Vec3::new(100.0, 50.0, 0.0));
    assert!((x - 100.0).abs() < EPS && (y - 0.0).abs() < EPS, "{x} {y}");
    // Looking down -Z: higher z is nearer (smaller depth).
    let (_, _, d_hi) = cam.project(Vec3::new(0.0, 0.0, 10.0));
    let (_, _, d_lo) = cam.project(Vec3::new(0.0, 0.0, 0.0));
    assert!(d_hi < d_lo);
}

#[test]
fn named_views_have_documented_axes() {
    let b = (Vec3::splat(-1.0), Vec3::splat(1.0));
    let f = Camera::fit(b.0, b.1, View::Front, 64, 64);
    assert!((f.right - Vec3::X).length() < EPS && (f.up - Vec3::Z).length() < EPS);
    let s = Camera::fit(b.0, b.1, View::Side, 64, 64);
    assert!((s.right - Vec3::Y).length() < EPS && (s.up - Vec3::Z).length() < EPS);
    let t = Camera::fit(b.0, b.1, View::Top, 64, 64);
    assert!((t.right - Vec3::X).length() < EPS && (t.up - Vec3::Y).length() < EPS);
    let i = Camera::fit(b.0, b.1, View::Iso, 64, 64);
    assert!(i.up.z > 0.0 && i.right.dot(i.up).abs() < EPS);
}

#[test]
fn fit_keeps_all_corners_inside_margin() {
    let (min, max) = (Vec3::new(-3.0, 2.0, 0.0), Vec3::new(5.0, 4.0, 7.0));
    for view in [View::Iso, View::Top, View::Front, View::Side] {
        let cam = Camera::fit_with_margin(min, max, view, 200, 120, 10.0);
        for i in 0..8 {
            let c = Vec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            );
            let (x, y, _) = cam.project(c);
            assert!((10.0 - EPS..=190.0 + EPS).contains(&x), "{view:?} x={x}");
            assert!((10.0 - EPS..=110.0 + EPS).contains(&y), "{view:?} y={y}");
        }
    }
}

#[test]
fn custom_view_with_parallel_up_is_still_orthonormal() {
    let v = View::Custom {
        dir: Vec3::Z,
        up: Vec3::Z,
    };
    let cam = Camera::fit(Vec3::ZERO, Vec3::ONE, v, 32, 32);
    assert!(cam.right.dot(cam.forward).abs() < EPS);
    assert!(cam.up.dot(cam.forward).abs() < EPS);
    assert!((cam.right.length() - 1.0).abs() < EPS);
}
