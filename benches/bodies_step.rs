//! One step of the bodies stage (seek, migrate, surface constraint, stretch limit, lock) with
//! 100, 400 and 1600 bodies of four tentacles on a 6 m x 6 m shell of 60 x 60 quads (a shallow
//! dome, so the surface constraint projects for real). Throughput is in body-steps per second;
//! steps per second are its inverse time per iteration.
//!
//! `cargo bench --features bench --bench bodies_step -- --warm-up-time 1 --measurement-time 3 --sample-size 10`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use deep_trails::mesh::load::measure;
use deep_trails::mesh::{MeshParams, PolyMesh, ShellMesh};
use deep_trails::sim::Simulation;
use glam::DVec3;
use std::fmt::Write as _;

/// Half the side of the shell [m].
const HALF: f64 = 3.0;

/// An n x n quad dome z = 0.5 (1 - (x^2 + y^2) / (2 HALF^2)) over [-HALF, HALF]^2.
fn dome(n: usize) -> PolyMesh {
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (
                -HALF + 2.0 * HALF * i as f64 / n as f64,
                -HALF + 2.0 * HALF * j as f64 / n as f64,
            );
            positions.push(DVec3::new(
                x,
                y,
                0.5 * (1.0 - (x * x + y * y) / (2.0 * HALF * HALF)),
            ));
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut quads = Vec::new();
    for j in 0..n {
        for i in 0..n {
            quads.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    PolyMesh {
        positions,
        triangles: Vec::new(),
        quads,
    }
}

/// A running bodies stage of `side` x `side` bodies on a square lattice, axes alternating.
fn stage(side: usize) -> Simulation {
    let spacing = 2.0 * HALF * 0.9 / side as f64;
    let mut list = String::new();
    for j in 0..side {
        for i in 0..side {
            let (x, y) = (
                -0.9 * HALF + spacing * (i as f64 + 0.5),
                -0.9 * HALF + spacing * (j as f64 + 0.5),
            );
            let axis = if (i + j) % 2 == 0 {
                "(1.0, 0.3, 0.0)"
            } else {
                "(0.3, 1.0, 0.0)"
            };
            write!(list, "(at: ({x:.4}, {y:.4}, 0.5), axis: {axis}),").unwrap();
        }
    }
    let reach = 0.6 * spacing;
    let scene = format!(
        "Scene(name: \"bench\", seed: 1, stages: [Stage(name: \"bodies\", \
         spawn: [Bodies(placement: At([{list}]), tentacles: 4, rest_length: {:.4}, max_length: {reach:.4})], \
         run: Steps(100000000), \
         systems: [SeekTips(range: {:.4}, field_of_view: 120.0), MigrateTips(speed: 0.01, growth: 0.002), \
                   SurfaceConstraint(), StretchLimit(), LockTips(distance: 0.005)])])",
        0.2 * spacing,
        1.5 * spacing
    );
    let mesh = dome(60);
    let p = MeshParams::default();
    let mut builder = Simulation::builder();
    builder.world_mut().insert_resource(ShellMesh {
        report: measure(&mesh, &p),
        mesh,
        quality: p.quality,
    });
    let mut sim = builder
        .build_str(&scene, "<bench>")
        .unwrap_or_else(|e| panic!("{e}"));
    // a few steps in: tips have grown and paired, as in a running stage
    sim.step_n(10).unwrap();
    sim
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("bodies_step");
    for side in [10, 20, 40] {
        let bodies = side * side;
        let mut sim = stage(side);
        g.throughput(Throughput::Elements(bodies as u64));
        g.bench_function(BenchmarkId::from_parameter(bodies), |b| {
            b.iter(|| sim.step().unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
