//! Surface reconstruction of a 200 000-point evenly spaced torus.
//!
//! - `mesh/whole_process_torus_200k`: `deep-trails mesh torus.ply --out m.ply` as one library
//!   call (read the binary PLY, normals check, radii, ball pivoting, cleaning, hole filling,
//!   measures, write the binary PLY), on all threads and on one.
//! - `mesh/ball_pivot_torus_200k`: the pivoting alone; `mesh/quad_remesh_*`: quad remeshing of
//!   its mesh.
//!
//! Then the comparison in the same run: Open3D's ball pivoting call
//! (`TriangleMesh.create_from_point_cloud_ball_pivoting`, radius 2x the mean nearest-neighbour
//! distance, timed inside Python around that call only) on the same file, interleaved with
//! our whole process, median of each; printed with the ratio, the target being >= 10x. It
//! needs `python3` with `open3d`; a script of one's own that prints the same JSON
//! (`t_bpa_s`, `triangles`) can be named with `DT_OPEN3D_SCRIPT=path`; without Open3D the
//! comparison is skipped with a note. `DT_CLOUD_DIR=dir` writes the sample clouds and exits.
//! Run: `cargo bench --features bench --bench ball_pivot`.

use criterion::{Criterion, criterion_group};
use deep_trails::cli::mesh::{MeshArgs, run};
use deep_trails::mesh::ball_pivot::ball_pivot;
use deep_trails::mesh::quad::{QuadParams, remesh_quads};
use deep_trails::mesh::radius::auto_radii;
#[path = "../tests/support/samples.rs"]
#[allow(dead_code, reason = "the bench uses a subset of the test helpers")]
mod samples;
use deep_trails::geom::PointIndex;
use deep_trails::io::ply::{PlyFormat, write_point_cloud_ply};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Open3D's ball pivoting on IN.ply with radius 2x the mean nearest-neighbour distance (as
/// Open3D computes it), writing OUT.ply; prints JSON with the seconds of the pivoting call.
const OPEN3D_BPA: &str = r#"
import json, sys, time
import numpy as np
import open3d as o3d
pcd = o3d.io.read_point_cloud(sys.argv[1])
assert pcd.has_normals(), 'cloud needs normals'
d = float(np.mean(np.asarray(pcd.compute_nearest_neighbor_distance())))
t0 = time.perf_counter()
mesh = o3d.geometry.TriangleMesh.create_from_point_cloud_ball_pivoting(
    pcd, o3d.utility.DoubleVector([2.0 * d]))
t1 = time.perf_counter()
o3d.io.write_triangle_mesh(sys.argv[2], mesh, write_ascii=False)
print(json.dumps(dict(version=o3d.__version__, t_bpa_s=t1 - t0, triangles=len(mesh.triangles))))
"#;

fn mesh_args(cloud: &Path, out: &Path) -> MeshArgs {
    MeshArgs {
        cloud: cloud.to_path_buf(),
        out: out.to_path_buf(),
        radii: "auto".into(),
        quads: false,
        report: None,
        normals: "auto".into(),
        ascii: false,
        png: None,
        max_hole_edges: 30,
    }
}

/// Our whole process on `cloud`, writing `out`.
fn whole(cloud: &Path, out: &Path) {
    run(mesh_args(cloud, out)).unwrap_or_else(|e| panic!("{e:?}"));
}

fn bench(c: &mut Criterion, dir: &Path) {
    let cloud = samples::torus(200_000, 1.0, 0.4);
    let file = dir.join("torus_200k.ply");
    write_point_cloud_ply(&file, &cloud.points, &cloud.normals, PlyFormat::Binary).unwrap();
    let out = dir.join("ours.ply");
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut g = c.benchmark_group("mesh");
    g.sample_size(10);
    g.bench_function("whole_process_torus_200k", |b| {
        b.iter(|| whole(&file, &out))
    });
    g.bench_function("whole_process_torus_200k_1_thread", |b| {
        b.iter(|| one_thread.install(|| whole(&file, &out)))
    });
    let index = PointIndex::build(&cloud.points).unwrap();
    let radii = auto_radii(&cloud.points, &index, &[1.8, 2.7]);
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
    compare_with_open3d(&file, dir, &one_thread);
}

/// Seconds of Open3D's pivoting call on `file`, or why it could not run.
fn open3d_seconds(file: &Path, out: &Path) -> Result<(f64, String), String> {
    let mut cmd = std::process::Command::new("python3");
    match std::env::var_os("DT_OPEN3D_SCRIPT") {
        Some(script) => cmd.arg(script).arg(file).arg(out).args(["--mult", "2"]),
        None => cmd.args(["-c", OPEN3D_BPA]).arg(file).arg(out),
    };
    let o = cmd
        .output()
        .map_err(|e| format!("cannot start python3: {e}"))?;
    if !o.status.success() {
        let err = String::from_utf8_lossy(&o.stderr);
        return Err(err.lines().last().unwrap_or("failed").to_string());
    }
    let text = String::from_utf8_lossy(&o.stdout);
    let json: serde_json::Value = text
        .lines()
        .rev()
        .find_map(|l| serde_json::from_str(l).ok())
        .ok_or_else(|| format!("no JSON in the output: {text}"))?;
    let t = json["t_bpa_s"]
        .as_f64()
        .ok_or_else(|| format!("no t_bpa_s in {json}"))?;
    Ok((t, json.to_string()))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Open3D's call and our whole process, interleaved (so both see the same machine load),
/// medians and ratios.
fn compare_with_open3d(file: &Path, dir: &Path, one_thread: &rayon::ThreadPool) {
    let ours = dir.join("ours.ply");
    let theirs = dir.join("open3d.ply");
    let rounds = 3;
    let (mut o3d, mut all, mut one) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds {
        match open3d_seconds(file, &theirs) {
            Ok((t, json)) => {
                println!("open3d: {json}");
                o3d.push(t);
            }
            Err(why) => {
                println!("Open3D comparison skipped: {why}");
                return;
            }
        }
        for _ in 0..3 {
            let t = Instant::now();
            whole(file, &ours);
            all.push(t.elapsed().as_secs_f64());
            let t = Instant::now();
            one_thread.install(|| whole(file, &ours));
            one.push(t.elapsed().as_secs_f64());
        }
    }
    let (o3d, all, one) = (median(o3d), median(all), median(one));
    println!(
        "torus 200k, same file, same run: Open3D ball pivoting call {o3d:.3} s; our whole process {all:.3} s on {} threads ({:.1}x), {one:.3} s on 1 thread ({:.1}x); target >= 10x",
        rayon::current_num_threads(),
        o3d / all,
        o3d / one
    );
}

/// The sample clouds of the comparison runs, as binary PLY with normals, into `dir`.
fn write_sample_clouds(dir: &Path) {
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

fn benches(c: &mut Criterion) {
    let dir: PathBuf = tempfile::tempdir().unwrap().keep();
    bench(c, &dir);
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(group, benches);

fn main() {
    if let Some(dir) = std::env::var_os("DT_CLOUD_DIR") {
        write_sample_clouds(Path::new(&dir));
        return;
    }
    group();
    Criterion::default().configure_from_args().final_summary();
}
