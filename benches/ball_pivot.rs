//! Ball pivoting of a 200 000-point evenly spaced torus (target <= 0.7 s, one tenth of
//! Open3D 0.20's 7.25 s on the same cloud), and quad remeshing of the resulting mesh (printed as seconds
//! per 100 000 triangles). For the ratio against Open3D on the same file in one run, write the
//! clouds with `DT_CLOUD_DIR=dir cargo bench --features bench --bench ball_pivot` (writes them and exits), mesh
//! `dir/torus_200k.ply` with Open3D's `create_from_point_cloud_ball_pivoting` (radii 2x the
//! mean nearest-neighbour distance) and time it next to
//! `deep-trails mesh dir/torus_200k.ply --out ours.ply`.

use criterion::{Criterion, criterion_group};
use deep_trails::mesh::ball_pivot::ball_pivot;
use deep_trails::mesh::quad::{QuadParams, remesh_quads};
use deep_trails::mesh::radius::auto_radii;
#[path = "../tests/support/samples.rs"]
#[allow(dead_code, reason = "the bench uses a subset of the test helpers")]
mod samples;
use deep_trails::geom::PointIndex;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let cloud = samples::torus(200_000, 1.0, 0.4);
    let index = PointIndex::build(&cloud.points).unwrap();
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
    let t = std::time::Instant::now();
    let reps = 3;
    for _ in 0..reps {
        black_box(remesh_quads(black_box(&tri), &QuadParams::default()));
    }
    let per = t.elapsed().as_secs_f64() / reps as f64;
    println!(
        "quad remeshing: {:.3} s per 100 000 triangles ({ntri} triangles in {per:.3} s, wall)",
        per * 1e5 / ntri as f64
    );
}

/// The sample clouds of the comparison runs, as binary PLY with normals, into `dir`.
fn write_sample_clouds(dir: &std::path::Path) {
    use deep_trails::io::ply::{PlyFormat, write_point_cloud_ply};
    for (name, c) in [
        ("torus_200k", samples::torus(200_000, 1.0, 0.4)),
        ("torus_20k", samples::torus(20_000, 1.0, 0.4)),
        ("sphere_20k", samples::sphere(20_000, 1.0)),
        ("hemisphere_10k", samples::hemisphere(10_000, 1.0)),
    ] {
        let path = dir.join(format!("{name}.ply"));
        write_point_cloud_ply(&path, &c.points, &c.normals, PlyFormat::Binary)
            .unwrap_or_else(|e| panic!("{e}"));
        println!("wrote {}", path.display());
    }
}

criterion_group!(benches, bench);

fn main() {
    if let Some(dir) = std::env::var_os("DT_CLOUD_DIR") {
        write_sample_clouds(std::path::Path::new(&dir));
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
