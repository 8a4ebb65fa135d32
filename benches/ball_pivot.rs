//! Ball pivoting of a 200 000-point evenly spaced torus (issue 4 "Speed": target <= 0.7 s, one
//! tenth of Open3D 0.20's 7.25 s), and quad remeshing of the resulting mesh (seconds per
//! 100 000 triangles).

use criterion::{Criterion, criterion_group, criterion_main};
use deep_trails::mesh::ball_pivot::ball_pivot;
use deep_trails::mesh::quad::{QuadParams, remesh_quads};
use deep_trails::mesh::radius::auto_radii;
use deep_trails::mesh::samples;
use deep_trails::mesh::spatial::PointIndex;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let cloud = samples::torus(200_000, 1.0, 0.4);
    let index = PointIndex::new(&cloud.points);
    let radii = auto_radii(&cloud.points, &index, &[1.8, 2.7]);
    let mut g = c.benchmark_group("mesh");
    g.sample_size(10);
    g.bench_function("ball_pivot_torus_200k", |b| {
        b.iter(|| ball_pivot(black_box(&cloud.points), &cloud.normals, &radii).unwrap())
    });
    let (mut tri, _) = ball_pivot(&cloud.points, &cloud.normals, &radii).unwrap();
    tri.compact();
    let ntri = tri.triangles.len();
    g.bench_function(format!("quad_remesh_{ntri}_triangles"), |b| {
        b.iter(|| remesh_quads(black_box(&tri), &QuadParams::default()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
