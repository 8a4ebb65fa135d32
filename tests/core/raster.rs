//! Tests of `render::raster` (software z-buffer rasteriser).

use deep_trails::render::camera::Camera;
use glam::Vec3;

use deep_trails::render::camera::View;
use deep_trails::render::raster::*;

const BG: [u8; 3] = [0, 0, 0];
const RED: [u8; 3] = [255, 0, 0];
const BLUE: [u8; 3] = [0, 0, 255];

/// Top view of the box [0,W]x[0,H]x[-1,1] with no margin: world (x, y) -> pixel (x, H - y).
fn pixel_camera(w: u32, h: u32) -> Camera {
    Camera::fit_with_margin(
        Vec3::new(0.0, 0.0, -1.0),
        Vec3::new(w as f32, h as f32, 1.0),
        View::Top,
        w,
        h,
        0.0,
    )
}

/// World point for pixel coordinates (x right, y down) at height z.
fn px(x: f32, y: f32, z: f32, h: u32) -> Vec3 {
    Vec3::new(x, h as f32 - y, z)
}

#[test]
fn triangle_fills_exactly_the_pixels_whose_centres_are_inside() {
    // Right triangle (0,0)-(8,0)-(0,8) in pixel space: pixel (i, j) has its centre
    // (i+.5, j+.5) inside iff i + j + 1 < 8; centres on the hypotenuse (i + j = 7) lie on a
    // right edge, which the top-left rule excludes. So exactly 28 pixels, i + j <= 6.
    let (w, h) = (16, 16);
    let cam = pixel_camera(w, h);
    let mut c = Canvas::new(w, h, BG);
    c.triangle(
        &cam,
        [
            px(0.0, 0.0, 0.0, h),
            px(8.0, 0.0, 0.0, h),
            px(0.0, 8.0, 0.0, h),
        ],
        RED,
    );
    let mut count = 0;
    for j in 0..h {
        for i in 0..w {
            let expect = i + j <= 6;
            assert_eq!(c.pixel(i, j) == RED, expect, "pixel ({i}, {j})");
            count += (c.pixel(i, j) == RED) as u32;
        }
    }
    assert_eq!(count, 28);
}

#[test]
fn two_triangles_sharing_an_edge_tile_a_square_once() {
    // Square [2,10)^2 split on its diagonal; every pixel centre inside is covered, by exactly
    // one of the two (checked with a depth-free overlay counter drawn via colours).
    let (w, h) = (12, 12);
    let cam = pixel_camera(w, h);
    let mut a = Canvas::new(w, h, BG);
    let mut b = Canvas::new(w, h, BG);
    let s = [
        px(2.0, 2.0, 0.0, h),
        px(10.0, 2.0, 0.0, h),
        px(10.0, 10.0, 0.0, h),
        px(2.0, 10.0, 0.0, h),
    ];
    a.triangle(&cam, [s[0], s[1], s[2]], RED);
    b.triangle(&cam, [s[0], s[2], s[3]], BLUE);
    for j in 0..h {
        for i in 0..w {
            let inside = (2..10).contains(&i) && (2..10).contains(&j);
            let n = (a.pixel(i, j) == RED) as u32 + (b.pixel(i, j) == BLUE) as u32;
            assert_eq!(n, inside as u32, "pixel ({i}, {j})");
        }
    }
}

#[test]
fn nearer_triangle_wins_regardless_of_order() {
    let (w, h) = (20, 20);
    let cam = pixel_camera(w, h);
    // Looking down -Z: z = 0.5 is nearer than z = -0.5.
    let near = [
        px(0.0, 0.0, 0.5, h),
        px(20.0, 0.0, 0.5, h),
        px(0.0, 20.0, 0.5, h),
    ];
    let far = [
        px(0.0, 0.0, -0.5, h),
        px(20.0, 0.0, -0.5, h),
        px(20.0, 20.0, -0.5, h),
    ];
    let mut c1 = Canvas::new(w, h, BG);
    c1.triangle(&cam, near, RED);
    c1.triangle(&cam, far, BLUE);
    let mut c2 = Canvas::new(w, h, BG);
    c2.triangle(&cam, far, BLUE);
    c2.triangle(&cam, near, RED);
    assert_eq!(c1.as_rgb(), c2.as_rgb());
    // Overlap region (inside both): near colour. Far-only region: far colour.
    assert_eq!(c1.pixel(5, 2), RED);
    assert_eq!(c1.pixel(18, 15), BLUE);
}

#[test]
fn interpolated_depth_resolves_intersecting_triangles() {
    // Two triangles crossing at x = 10: A rises in z with x, B falls. Left of x=10 B is
    // nearer (higher z), right of it A is.
    let (w, h) = (20, 4);
    let cam = pixel_camera(w, h);
    let a = [
        px(0.0, 0.0, -1.0, h),
        px(20.0, 0.0, 1.0, h),
        px(20.0, 40.0, 1.0, h),
    ];
    let b = [
        px(0.0, 0.0, 1.0, h),
        px(20.0, 0.0, -1.0, h),
        px(0.0, 40.0, 1.0, h),
    ];
    for order in [[0, 1], [1, 0]] {
        let mut c = Canvas::new(w, h, BG);
        for k in order {
            if k == 0 {
                c.triangle(&cam, a, RED);
            } else {
                c.triangle(&cam, b, BLUE);
            }
        }
        assert_eq!(c.pixel(8, 1), BLUE);
        assert_eq!(c.pixel(12, 1), RED);
    }
}

#[test]
fn lambert_shading_darkens_tilted_faces_and_is_two_sided() {
    let cam = Camera::fit(Vec3::splat(-1.0), Vec3::splat(1.0), View::Front, 8, 8);
    let mut c = Canvas::new(8, 8, BG).with_shading(Shading::LAMBERT);
    let facing = c.shade(&cam, -cam.forward, [200, 200, 200]);
    let back = c.shade(&cam, cam.forward, [200, 200, 200]);
    let edge_on = c.shade(&cam, cam.right.cross(cam.light_dir()), [200, 200, 200]);
    assert_eq!(facing, back);
    // Edge-on to the light keeps only the ambient part: 0.25 * 200 = 50.
    assert_eq!(edge_on, [50, 50, 50]);
    assert!(facing[0] > 150);
    c.set_shading(Shading::Flat);
    assert_eq!(c.shade(&cam, cam.forward, RED), RED);
}

#[test]
fn line_over_surface_is_visible_and_hidden_behind_it() {
    let (w, h) = (20, 20);
    let cam = pixel_camera(w, h);
    let mut c = Canvas::new(w, h, BG);
    c.quad(
        &cam,
        [
            px(0.0, 0.0, 0.0, h),
            px(20.0, 0.0, 0.0, h),
            px(20.0, 20.0, 0.0, h),
            px(0.0, 20.0, 0.0, h),
        ],
        BLUE,
    );
    // On the surface: visible thanks to the bias.
    c.line(&cam, px(2.0, 5.5, 0.0, h), px(18.0, 5.5, 0.0, h), RED, 1.0);
    // Below the surface: hidden.
    c.line(
        &cam,
        px(2.0, 12.5, -0.5, h),
        px(18.0, 12.5, -0.5, h),
        RED,
        1.0,
    );
    assert_eq!(c.pixel(10, 5), RED);
    assert_eq!(c.pixel(10, 12), BLUE);
    // A 1 px horizontal line through row centres covers exactly one row.
    assert_eq!(c.pixel(10, 4), BLUE);
    assert_eq!(c.pixel(10, 6), BLUE);
}

#[test]
fn disc_covers_centres_within_radius() {
    let (w, h) = (21, 21);
    let cam = pixel_camera(w, h);
    let mut c = Canvas::new(w, h, BG);
    c.disc(&cam, px(10.5, 10.5, 0.0, h), 3.0, RED);
    for j in 0..h {
        for i in 0..w {
            let d2 = (i as f32 - 10.0).powi(2) + (j as f32 - 10.0).powi(2);
            assert_eq!(c.pixel(i, j) == RED, d2 <= 9.0, "({i},{j})");
        }
    }
}

#[test]
fn oriented_square_facing_camera_covers_its_area() {
    let (w, h) = (40, 40);
    let cam = pixel_camera(w, h);
    let mut c = Canvas::new(w, h, BG);
    // Normal along Z (towards the top-view camera); half size 5 -> area 100 px^2 whatever the
    // in-plane rotation chosen by any_orthonormal_pair.
    c.oriented_square(&cam, px(20.0, 20.0, 0.0, h), Vec3::Z, 5.0, RED);
    let n = (0..h)
        .flat_map(|j| (0..w).map(move |i| (i, j)))
        .filter(|&(i, j)| c.pixel(i, j) == RED)
        .count();
    assert!((90..=110).contains(&n), "{n} pixels, expected ~100");
    // Edge-on square (normal in the screen plane) covers nothing.
    let mut e = Canvas::new(w, h, BG);
    e.oriented_square_frame(&cam, px(20.0, 20.0, 0.0, h), Vec3::X, Vec3::Z, 5.0, RED);
    assert!(e.as_rgb().iter().all(|&b| b == 0));
}

#[test]
fn nan_vertices_are_skipped() {
    let cam = pixel_camera(8, 8);
    let mut c = Canvas::new(8, 8, BG);
    c.triangle(
        &cam,
        [
            Vec3::NAN,
            Vec3::new(8.0, 0.0, 0.0),
            Vec3::new(0.0, 8.0, 0.0),
        ],
        RED,
    );
    c.line(&cam, Vec3::NAN, Vec3::ONE, RED, 2.0);
    c.disc(&cam, Vec3::NAN, 3.0, RED);
    assert!(c.as_rgb().iter().all(|&b| b == 0));
}

#[test]
fn png_round_trip_preserves_pixels() {
    let (w, h) = (13, 7);
    let mut c = Canvas::new(w, h, [10, 20, 30]);
    for j in 0..h {
        for i in 0..w {
            c.put_pixel(
                i as i64,
                j as i64,
                [(i * 19) as u8, (j * 37) as u8, (i + j) as u8],
            );
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.png");
    c.save_png(&path).unwrap();
    let back = Canvas::read_png(&path).unwrap();
    assert_eq!((back.width(), back.height()), (w, h));
    assert_eq!(back.as_rgb(), c.as_rgb());
    assert_eq!(std::fs::read(&path).unwrap(), c.to_png_bytes());
}
