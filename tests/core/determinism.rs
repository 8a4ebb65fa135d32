//! The same scene and seed give byte-identical output files with `--threads 1` and
//! `--threads 2` (the binary in subprocesses). Only the timing fields of summary.json
//! (`wall_seconds`, stage `seconds`, `agent_steps_per_second`, `threads`) may differ.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

const SCENE: &str = r#"Scene(
    name: "determinism",
    seed: 11,
    field: Field(dims: (48, 40, 24), voxel_size: 0.05, boundary: Closed),
    stages: [Stage(
        name: "trails",
        spawn: [
            Cues(cues: [Sphere(center: (0.5, 0.5, 0.6), radius: 0.1), Point(at: (1.9, 1.5, 0.6))]),
            Agents(count: 10000),
        ],
        run: Steps(40),
        systems: [EmitCues(), Sense(offset: 5.0), Move(random_turn: 0.05), Deposit(), Diffuse(),
                  Shrink(from_step: 10, to_step: 30, to_count: 6000), RecordTrails(every: 2, agents: 500)],
    )],
)"#;

fn run(dir: &Path, scene: &Path, threads: u32) -> BTreeMap<String, Vec<u8>> {
    let out = dir.join(format!("out{threads}"));
    let o = Command::new(env!("CARGO_BIN_EXE_deep-trails"))
        .args([
            "run",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--threads",
            &threads.to_string(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut files = BTreeMap::new();
    for e in std::fs::read_dir(&out).unwrap() {
        let p = e.unwrap().path();
        files.insert(
            p.file_name().unwrap().to_string_lossy().into_owned(),
            std::fs::read(&p).unwrap(),
        );
    }
    files
}

/// summary.json without the fields that measure time or name the thread count.
fn untimed(bytes: &[u8]) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                for k in [
                    "wall_seconds",
                    "seconds",
                    "agent_steps_per_second",
                    "threads",
                    "element_cycles_per_second",
                ] {
                    m.remove(k);
                }
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut v: serde_json::Value = serde_json::from_slice(bytes).unwrap();
    strip(&mut v);
    v
}

#[test]
fn one_and_two_threads_write_identical_files() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("det.ron");
    std::fs::write(&scene, SCENE).unwrap();
    let a = run(dir.path(), &scene, 1);
    let b = run(dir.path(), &scene, 2);
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert!(
        a.len() >= 3,
        "field, trails and summary at least: {:?}",
        a.keys()
    );
    for (name, bytes) in &a {
        if name == "summary.json" {
            assert_eq!(untimed(bytes), untimed(&b[name]), "summary.json differs");
        } else {
            assert!(bytes == &b[name], "{name} differs between 1 and 2 threads");
        }
    }
    // And a different seed changes the result (the test can fail).
    let other = SCENE.replace("seed: 11", "seed: 12");
    std::fs::write(&scene, other).unwrap();
    let c = run(dir.path(), &scene, 2);
    assert!(c["field.vti"] != a["field.vti"], "seed must matter");
}
