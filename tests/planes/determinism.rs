//! Same outputs for `--threads 1` and `--threads 2`: the binary in subprocesses (every output
//! file except the timing fields of summary.json), and the library's point cloud under rayon
//! pools of 1 and 2 threads. The scene is `scenes/planes_saddle.ron` cut to 300 planes (two
//! chunks of 256, so the two threads split the work) and 150 steps: thread-count dependence
//! shows in the first steps that split the planes, and a shorter run costs a quarter.

use deep_trails::planes::PointCloud;
use deep_trails::sim::Simulation;
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_deep-trails");

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Drop the wall-clock fields (they differ between runs by nature).
fn strip_timing(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            for key in [
                "wall_seconds",
                "seconds",
                "threads",
                "agent_steps_per_second",
            ] {
                m.remove(key);
            }
            m.values_mut().for_each(strip_timing);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(strip_timing),
        _ => {}
    }
}

/// `scenes/planes_saddle.ron` with 300 planes and at most 150 steps, written into `dir`.
fn small_scene(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("scenes/planes_saddle.ron")).unwrap();
    let curves = repo().join("scenes/curves/saddle.obj");
    let mut out = text;
    for (from, to) in [
        (
            "Obj(\"curves/saddle.obj\")".to_string(),
            format!("Obj({:?})", curves.display().to_string()),
        ),
        ("Planes(count: 600".into(), "Planes(count: 300".into()),
        (
            "Until(max_steps: 800)".into(),
            "Until(max_steps: 150)".into(),
        ),
    ] {
        assert!(out.contains(&from), "the saddle scene has no {from}");
        out = out.replace(&from, &to);
    }
    let path = dir.join("saddle_small.ron");
    std::fs::write(&path, out).unwrap();
    path
}

fn run(threads: u32, scene: &Path, out: &Path) -> Vec<(String, Vec<u8>)> {
    let o = Command::new(BIN)
        .current_dir(repo())
        .args(["--threads", &threads.to_string(), "run"])
        .arg(scene)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(out)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            let mut bytes = std::fs::read(e.path()).unwrap();
            if name == "summary.json" {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                strip_timing(&mut v);
                bytes = serde_json::to_vec(&v).unwrap();
            }
            (name, bytes)
        })
        .collect();
    files.sort();
    files
}

#[test]
fn binary_outputs_match_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let scene = small_scene(dir.path());
    let a = run(1, &scene, &dir.path().join("t1"));
    let b = run(2, &scene, &dir.path().join("t2"));
    assert!(!a.is_empty());
    assert_eq!(a.len(), b.len());
    for ((na, ba), (nb, bb)) in a.iter().zip(&b) {
        assert_eq!(na, nb);
        assert!(ba == bb, "{na} differs between --threads 1 and --threads 2");
    }
}

fn cloud_with_threads(threads: usize, scene: &Path) -> (PointCloud, u64) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(move || {
        let mut sim = Simulation::from_scene_path(scene).unwrap();
        sim.run(|_, _, _| {}).unwrap();
        let stats = sim
            .world()
            .resource::<deep_trails::planes::PlanesStats>()
            .clone();
        (sim.world().resource::<PointCloud>().clone(), stats.steps)
    })
}

#[test]
fn point_cloud_is_bit_identical_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let scene = small_scene(dir.path());
    let (a, sa) = cloud_with_threads(1, &scene);
    let (b, sb) = cloud_with_threads(2, &scene);
    assert_eq!(sa, sb, "steps");
    assert_eq!(a.ids, b.ids);
    let bits = |c: &PointCloud| -> Vec<u32> {
        c.points
            .iter()
            .chain(&c.normals)
            .flat_map(|v| v.to_array())
            .map(f32::to_bits)
            .collect()
    };
    assert!(
        bits(&a) == bits(&b),
        "point cloud differs between 1 and 2 threads"
    );
}
