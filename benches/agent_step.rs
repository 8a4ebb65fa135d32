//! One physarum agent step (17-sensor sensing and turning, moving, depositing) at 256^3 with
//! 1 M agents, against a plain sensing-only loop over the same grid (same 17 offsets, agents
//! sorted by voxel) as the memory-bound reference; the ratio of the two agents/s is the figure of merit.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use deep_trails::prelude::*;
use deep_trails::trails::sensor::{SensorCone, best, frame};
use deep_trails::trails::{Agent, Heading, Position};
use glam::Vec3;
use rayon::prelude::*;

const SCENE: &str = r#"Scene(
    name: "bench",
    seed: 3,
    field: Field(dims: (256, 256, 256), voxel_size: 0.01, boundary: Closed),
    stages: [Stage(
        name: "trails",
        spawn: [Agents(count: 1000000)],
        run: Steps(1000000),
        systems: [Sense(sensors: 17, angle_deg: 45.0, offset: 9.0, turn_deg: 45.0), Move(), Deposit()],
    )],
)"#;

fn bench(c: &mut Criterion) {
    let mut sim = Simulation::from_scene_str(SCENE).expect("bench scene");
    {
        let w = sim.world_mut();
        let mut f = w.resource_mut::<VoxelField>();
        for (i, v) in f.values_mut().iter_mut().enumerate() {
            *v = ((i as u64).wrapping_mul(2654435761) % 1000) as f32 * 0.001;
        }
    }
    sim.step().unwrap();
    let agents: Vec<(Vec3, Vec3)> = {
        let w = sim.world_mut();
        let mut q = w.query::<(&Position, &Heading, &Agent)>();
        q.iter(w).map(|(p, h, _)| (p.0, h.0)).collect()
    };
    let n = agents.len() as u64;
    let cone = SensorCone::new(2, 8, 45f32.to_radians());
    let offsets: Vec<Vec3> = cone.local.iter().map(|d| *d * 9.0).collect();
    let mut order: Vec<u32> = (0..n as u32).collect();
    let field = sim.world().resource::<VoxelField>().clone();
    order.sort_by_key(|&i| field.index_of(agents[i as usize].0).unwrap_or(usize::MAX));

    let mut g = c.benchmark_group("agents_1M_256^3");
    g.sample_size(10);
    g.throughput(Throughput::Elements(n));
    g.bench_function("reference_sense_only_sorted", |b| {
        b.iter(|| {
            let picks: Vec<u8> = order
                .par_chunks(4096)
                .flat_map_iter(|chunk| {
                    chunk.iter().map(|&i| {
                        let (p, w) = agents[i as usize];
                        let (u, v) = frame(w);
                        let mut s = [0f32; 17];
                        for (k, o) in offsets.iter().enumerate() {
                            let q = p + o.x * u + o.y * v + o.z * w;
                            s[k] = field.index_of(q).map_or(-1.0, |j| field.values()[j]);
                        }
                        best(&s) as u8
                    })
                })
                .collect();
            std::hint::black_box(picks);
        })
    });
    g.bench_function("full_step_sense_move_deposit", |b| {
        b.iter(|| sim.step().unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
