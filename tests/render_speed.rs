//! Speed floor of the rasteriser: 100 352 Lambert-shaded triangles (a UV sphere) into a
//! 1024 x 1024 canvas must take well under a second (the requirement). The assertion
//! allows 1 s so a busy shared machine does not make it flaky; `benches/render_triangles.rs`
//! has the careful measurement.

use std::f32::consts::{PI, TAU};
use std::time::Instant;

use deep_trails::render::{Camera, Canvas, Shading, View};
use glam::Vec3;

#[test]
fn hundred_thousand_triangles_at_1024_in_under_a_second() {
    let n = 224;
    let p = |i: usize, j: usize| {
        let (u, v) = (TAU * i as f32 / n as f32, PI * j as f32 / n as f32);
        Vec3::new(v.sin() * u.cos(), v.sin() * u.sin(), v.cos())
    };
    let mut tris = Vec::with_capacity(2 * n * n);
    for i in 0..n {
        for j in 0..n {
            tris.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
            tris.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    assert!(tris.len() >= 100_000);
    let cam = Camera::fit(Vec3::splat(-1.0), Vec3::splat(1.0), View::Iso, 1024, 1024);
    let mut best = f64::INFINITY;
    let mut images = Vec::new();
    for _ in 0..3 {
        let t0 = Instant::now();
        let mut c = Canvas::new(1024, 1024, [255, 255, 255]).with_shading(Shading::LAMBERT);
        for t in &tris {
            c.triangle(&cam, *t, [180, 120, 60]);
        }
        best = best.min(t0.elapsed().as_secs_f64());
        images.push(c);
    }
    eprintln!(
        "{} triangles at 1024x1024: best of 3 = {:.1} ms",
        tris.len(),
        best * 1e3
    );
    assert!(best < 1.0, "took {best} s");
    // Deterministic: identical buffers every time.
    assert!(images.windows(2).all(|w| w[0].as_rgb() == w[1].as_rgb()));
    // The sphere's silhouette: a disc of radius ~ (1024/2 - margin) / sqrt(3)-ish fit; the
    // centre is covered and the corners are background.
    assert_ne!(images[0].pixel(512, 512), [255, 255, 255]);
    assert_eq!(images[0].pixel(2, 2), [255, 255, 255]);
}
