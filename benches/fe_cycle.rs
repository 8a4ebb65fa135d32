//! Full explicit cycle (element forces, hourglass, gather, loads, integration) on a 100 x 100
//! quad mesh, 1 and 2 threads; reports time per cycle (divide by 10 000 for ns per
//! element-cycle). Group `gather` compares reading the element nodes through `Query::get` on
//! per-node position components with indexing the dense arrays (the measurement behind keeping
//! the FE state in `fe::state::FeState`, which the node entities index into).

use criterion::{Criterion, criterion_group};
#[path = "../tests/support/fe_models.rs"]
#[allow(dead_code, reason = "the bench uses a subset of the test helpers")]
mod fe_common;
use bevy_ecs::prelude::{Component, Entity, World};
use deep_trails::fe::Solver;
use deep_trails::fe::entities::FeNode;
use deep_trails::fe::loads::{BodyLoad, LoadCurve};
use deep_trails::fe::material::{Material, PlasticKinematic};
use deep_trails::fe::model::Model;
use glam::DVec3;
use std::hint::black_box;

/// The benchmark plate: n x n quads on a unit square with a slight twist (warped elements),
/// 4 mm fibreglass (MAT_003, NIP 2), clamped at x = 0, gravity along -z.
fn plate(n: usize) -> Model {
    let (nodes, shells) = fe_common::grid(n, n, |i, j| {
        let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
        [x, y, 0.05 * (x - 0.5) * (y - 0.5)]
    });
    let mut m = fe_common::base(nodes, shells, 1950.0, 1.3e10, 0.284, 0.004);
    m.materials = vec![Material::PlasticKinematic(PlasticKinematic::fibreglass(1))];
    fe_common::fix(
        &mut m,
        (0..=n).map(|j| fe_common::grid_id(n, 0, j)),
        0b111_111,
    );
    m.curves.push(LoadCurve::new(1, vec![(0.0, 1.0)]));
    m.body_loads.push(BodyLoad::gravity(2, 9.81, 1));
    m
}

fn cycle(c: &mut Criterion) {
    let model = plate(100);
    let mut g = c.benchmark_group("fe_cycle_100x100");
    g.sample_size(20);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut world = World::new();
        let mut solver = Solver::new(&mut world, &model).unwrap();
        pool.install(|| {
            for _ in 0..20 {
                solver.cycle().unwrap();
            }
        });
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| pool.install(|| solver.cycle().unwrap()))
        });
    }
    g.finish();
}

/// A per-entity position, as the FE nodes would carry it without the dense arrays.
#[derive(Component)]
struct Position(DVec3);

fn gather(c: &mut Criterion) {
    let model = plate(100);
    let mut world = World::new();
    let mut solver = Solver::new(&mut world, &model).unwrap();
    let conn = solver.state().conn.clone();
    let x = solver.state().x.clone();
    // The node entities in index order, each given its position as a component.
    let entities: Vec<Entity> = {
        let w = solver.world_mut();
        let mut q = w.query::<(Entity, &FeNode)>();
        let mut v: Vec<_> = q.iter(w).map(|(e, n)| (n.index, e)).collect();
        v.sort();
        for &(i, e) in &v {
            w.entity_mut(e).insert(Position(x[i as usize]));
        }
        v.into_iter().map(|p| p.1).collect()
    };
    let mut g = c.benchmark_group("gather");
    g.bench_function("dense_arrays", |b| {
        b.iter(|| {
            let mut s = DVec3::ZERO;
            for cn in &conn {
                for &i in cn {
                    s += x[i as usize];
                }
            }
            black_box(s)
        })
    });
    let w = solver.world_mut();
    let mut q = w.query::<&Position>();
    g.bench_function("query_get", |b| {
        b.iter(|| {
            let mut s = DVec3::ZERO;
            for cn in &conn {
                for &i in cn {
                    s += q.get(w, entities[i as usize]).unwrap().0;
                }
            }
            black_box(s)
        })
    });
    g.finish();
}

criterion_group!(benches, cycle, gather);

/// `FE_CYCLE_PROFILE=CYCLES [FE_CYCLE_THREADS=N]` runs that many cycles of the 100 x 100 model
/// outside criterion and prints the time per element-cycle, for `valgrind --tool=callgrind` or
/// `perf stat` instruction counts (repeatable on a shared machine, unlike wall time).
fn profile(cycles: usize) {
    let threads = std::env::var("FE_CYCLE_THREADS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let model = plate(100);
    let mut world = World::new();
    let mut solver = Solver::new(&mut world, &model).unwrap();
    let t0 = std::time::Instant::now();
    pool.install(|| {
        for _ in 0..cycles {
            solver.cycle().unwrap();
        }
    });
    let ns = t0.elapsed().as_secs_f64() * 1e9 / (cycles as f64 * 1e4);
    println!("{cycles} cycles, {threads} threads: {ns:.1} ns per element-cycle");
}

fn main() {
    if let Some(n) = std::env::var("FE_CYCLE_PROFILE")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        profile(n);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
