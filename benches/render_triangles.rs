//! Rasteriser throughput: 100 352 shaded triangles (a UV sphere) into a 1024 x 1024 canvas,
//! and 20 000 depth-tested lines; the target is 100 000 triangles well under a second.

use std::f32::consts::{PI, TAU};
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use deep_trails::render::{Camera, Canvas, Shading, View};
use glam::Vec3;

/// UV sphere of radius 1 as `2 * n * n` triangles.
fn sphere(n: usize) -> Vec<[Vec3; 3]> {
    let p = |i: usize, j: usize| {
        let (u, v) = (TAU * i as f32 / n as f32, PI * j as f32 / n as f32);
        Vec3::new(v.sin() * u.cos(), v.sin() * u.sin(), v.cos())
    };
    let mut t = Vec::with_capacity(2 * n * n);
    for i in 0..n {
        for j in 0..n {
            t.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
            t.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    t
}

fn triangles(c: &mut Criterion) {
    let tris = sphere(224);
    assert_eq!(tris.len(), 100_352);
    let cam = Camera::fit(Vec3::splat(-1.0), Vec3::splat(1.0), View::Iso, 1024, 1024);
    c.bench_function("100k_triangles_1024", |b| {
        b.iter(|| {
            let mut canvas =
                Canvas::new(1024, 1024, [255, 255, 255]).with_shading(Shading::LAMBERT);
            for t in &tris {
                canvas.triangle(&cam, *t, [180, 120, 60]);
            }
            black_box(canvas.pixel(512, 512))
        })
    });
    let lines: Vec<(Vec3, Vec3)> = tris.iter().step_by(5).map(|t| (t[0], t[1])).collect();
    c.bench_function("20k_lines_1024", |b| {
        b.iter(|| {
            let mut canvas = Canvas::new(1024, 1024, [255, 255, 255]);
            for (a, e) in &lines {
                canvas.line(&cam, *a, *e, [0, 0, 0], 1.5);
            }
            black_box(canvas.pixel(512, 512))
        })
    });
    let canvas = {
        let mut c = Canvas::new(1024, 1024, [255, 255, 255]).with_shading(Shading::LAMBERT);
        for t in &tris {
            c.triangle(&cam, *t, [180, 120, 60]);
        }
        c
    };
    c.bench_function("png_encode_1024", |b| {
        b.iter(|| black_box(canvas.to_png_bytes().len()))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = triangles
}
criterion_main!(benches);
