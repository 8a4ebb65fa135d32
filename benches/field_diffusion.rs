//! Diffusion + evaporation (26 neighbours) at 256^3 against a plain copy of the same bytes
//! (the memory-bound floor); the kernel's target is at least 0.5x the copy's throughput.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use deep_trails::field::{Boundary, Diffuse, Stencil, VoxelField};
use glam::Vec3;

fn bench(c: &mut Criterion) {
    let n = 256;
    let mut field = VoxelField::new([n, n, n], 0.05, Vec3::ZERO, Boundary::Closed);
    for (i, v) in field.values_mut().iter_mut().enumerate() {
        *v = (i % 97) as f32 * 0.01;
    }
    let voxels = (n * n * n) as u64;
    let src: Vec<f32> = field.values().to_vec();
    let mut dst = vec![0f32; src.len()];
    let mut g = c.benchmark_group("field_256^3");
    g.sample_size(15);
    g.throughput(Throughput::Elements(voxels));
    g.bench_function("copy_same_bytes", |b| {
        b.iter(|| {
            dst.copy_from_slice(&src);
            std::hint::black_box(&dst);
        })
    });
    for stencil in [Stencil::N26, Stencil::N6] {
        // No evaporation: the bench sweeps the same field thousands of times, and at 10 % per
        // sweep it decays into subnormal floats within a few hundred sweeps, which then time the
        // CPU's slow subnormal path (measured: N6 at 10x N26). The fused multiply by
        // 1 - evaporation is still done, so the work per voxel is the step's.
        let k = Diffuse {
            stencil,
            evaporation: 0.0,
            ..Default::default()
        }
        .coefficients();
        g.bench_function(format!("diffuse_{stencil:?}"), |b| {
            b.iter(|| field.diffuse(k))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
