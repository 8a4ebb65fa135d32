//! The trail-network analysis (threshold, thinning, graph, pruning, junction angles) on a
//! 96 x 96 x 32 field, the size of the paper's prototype grid: a synthetic Steiner tree of a
//! 60-voxel triangle rasterised as 3-voxel tubes.

#[path = "../tests/support/networks.rs"]
#[allow(dead_code, reason = "the bench uses a subset of the test helpers")]
mod networks;

use criterion::{Criterion, criterion_group, criterion_main};
use deep_trails::trails::network::{NetworkParams, analyse};
use glam::{DQuat, DVec3};
use networks::{ORIGIN, VOXEL, rasterise, triangle};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let dims = [96, 96, 32];
    let layout = triangle(60.0).placed(DQuat::from_rotation_z(0.1), DVec3::new(48.2, 47.9, 16.1));
    let field = rasterise(&layout, dims, 3.0, 20.0);
    let cues = layout.cues(2.0);
    let params = NetworkParams::default();
    let r = analyse(&field, dims, ORIGIN, VOXEL, &cues, &params).expect("analysis");
    assert!(
        r.cues_connected && r.junctions == 1,
        "the synthetic tree must analyse as one junction"
    );
    c.bench_function("network_analysis_96x96x32", |b| {
        b.iter(|| {
            black_box(analyse(&field, dims, ORIGIN, VOXEL, &cues, &params).expect("analysis"))
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
