//! One agent-plane step with 50 000 planes, against the bare kiddo queries
//! that step issues (same radii, same points), measured in the same run. Throughput is in
//! plane-steps per second; the step should reach at least half the queries' rate.
//!
//! `cargo bench --features bench --bench planes_step`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use deep_trails::geom::Hit;
use deep_trails::planes::{CHUNK, PlaneState, Trajectories};
use deep_trails::sim::Simulation;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::hint::black_box;

const PLANES: usize = 50_000;
const SURFACE_RADIUS: f32 = 0.15;
const SEPARATION_RADIUS: f32 = 0.06;

/// 41 wavy curves z = 0.3 sin(x), 0.25 m apart, over a 10 m × 10 m sheet.
fn curves_obj() -> String {
    let mut s = String::new();
    let mut next = 1;
    for k in 0..41 {
        let y = k as f32 * 0.25;
        for i in 0..=200 {
            let x = i as f32 * 0.05;
            writeln!(s, "v {x} {y} {}", 0.3 * x.sin()).unwrap();
        }
        s.push('l');
        for i in 0..=200 {
            write!(s, " {}", next + i).unwrap();
        }
        s.push('\n');
        next += 201;
    }
    s
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("sheet.obj");
    std::fs::write(&obj, curves_obj()).unwrap();
    let scene = format!(
        r#"Scene(name: "bench", stages: [Stage(name: "planes",
            spawn: [Trajectories(source: Obj("{}"), spacing: 0.05), Planes(count: {PLANES}, margin: 0.05)],
            run: Steps(100000000),
            systems: [CurveCohesion(weight: 0.02, radius: 0.5), FrameAlignment(radius: 0.5),
                      SurfaceCohesion(radius: {SURFACE_RADIUS}), Separation(weight: 0.01, radius: {SEPARATION_RADIUS}),
                      PlaneIntegrate(max_speed: 0.02)])])"#,
        obj.display()
    );
    let mut sim = Simulation::from_scene_str(&scene).unwrap();
    // Let the planes gather toward the sheet so neighbour counts are those of a running stage.
    sim.step_n(30).unwrap();

    let mut g = c.benchmark_group("planes");
    g.throughput(Throughput::Elements(PLANES as u64));
    g.sample_size(20);
    g.bench_function("step_50k", |b| b.iter(|| sim.step().unwrap()));

    let world = sim.world();
    let state = world.resource::<PlaneState>();
    let tr = world.resource::<Trajectories>();
    let max_seg = tr.max_segment();
    g.bench_function("bare_kiddo_queries_50k", |b| {
        b.iter(|| {
            let total: usize = state
                .origins
                .par_chunks(CHUNK)
                .map(|chunk| {
                    let mut hits: Vec<Hit> = Vec::new();
                    let mut n = 0;
                    for &o in chunk {
                        // Closest trajectory segment: nearest sample, then samples within d0 + L/2.
                        let d0 = tr.index().nearest_one(o).map_or(0.0, |h| h.distance);
                        tr.index().within_into(o, d0 + 0.5 * max_seg, &mut hits);
                        n += hits.len();
                        // Surface cohesion and separation neighbourhoods.
                        state.index.within_into(o, SURFACE_RADIUS, &mut hits);
                        n += hits.len();
                        state.index.within_into(o, SEPARATION_RADIUS, &mut hits);
                        n += hits.len();
                    }
                    n
                })
                .sum();
            black_box(total)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
