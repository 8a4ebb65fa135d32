//! The same scene and seed give byte-identical output files with `--threads 1` and
//! `--threads 2` (the binary in subprocesses). Only summary.json's `timing` object (every
//! time and rate, and `threads`) may differ. A later run into the same folder deletes the
//! files the earlier run's summary claimed and it no longer writes, and lists (keeps) files
//! nobody claimed.

use std::collections::BTreeMap;
use std::path::Path;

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
    let t = threads.to_string();
    let args = [
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--threads",
        &t,
    ];
    crate::support::cli::expect_ok(dir, &args);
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

/// summary.json without `timing`, after checking that no time or rate is left outside it.
fn untimed(bytes: &[u8]) -> serde_json::Value {
    fn no_timing_keys(v: &serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    assert!(
                        k != "seconds" && !k.ends_with("_seconds") && !k.ends_with("_per_second"),
                        "timing key `{k}` outside `timing`"
                    );
                    no_timing_keys(x);
                }
            }
            serde_json::Value::Array(a) => a.iter().for_each(no_timing_keys),
            _ => {}
        }
    }
    let mut v: serde_json::Value = serde_json::from_slice(bytes).unwrap();
    let timing = v.as_object_mut().unwrap().remove("timing").expect("timing");
    assert!(timing["wall_seconds"].as_f64().unwrap() > 0.0);
    assert!(timing["trails"]["agent_steps_per_second"].as_f64().unwrap() > 0.0);
    no_timing_keys(&v);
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
    let s: serde_json::Value = serde_json::from_slice(&a["summary.json"]).unwrap();
    assert_eq!(s["timing"]["threads"], 1);
    assert_eq!(s["seed"], 11);
    assert_eq!(s["scene"]["path"], scene.to_str().unwrap());
    // FNV-1a 64 of the scene text (its published test vectors are checked in `summary`)
    assert_eq!(
        s["scene"]["fnv1a64"],
        deep_trails::io::hash::fnv1a_64_hex(SCENE.as_bytes())
    );
    let listed: Vec<&str> = s["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    let mut sorted = listed.clone();
    sorted.sort();
    assert_eq!(sorted, a.keys().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(s["removed_files"], serde_json::json!([]));
    assert_eq!(s["stale_files"], serde_json::json!([]));

    // A second run into out2: a file the earlier summary claims and the new run does not
    // write is deleted; a file nobody claims stays and is listed as stale.
    let out2 = dir.path().join("out2");
    let mut old: serde_json::Value = serde_json::from_slice(&b["summary.json"]).unwrap();
    old["files"].as_array_mut().unwrap().push("old.png".into());
    std::fs::write(out2.join("summary.json"), old.to_string()).unwrap();
    std::fs::write(out2.join("old.png"), b"x").unwrap();
    std::fs::write(out2.join("notes.txt"), b"mine").unwrap();
    // And a different seed changes the result (the test can fail).
    let other = SCENE.replace("seed: 11", "seed: 12");
    std::fs::write(&scene, other).unwrap();
    let c = run(dir.path(), &scene, 2);
    assert!(c["field.vti"] != a["field.vti"], "seed must matter");
    assert!(!out2.join("old.png").exists(), "claimed stale file removed");
    assert_eq!(c["notes.txt"], b"mine");
    let s: serde_json::Value = serde_json::from_slice(&c["summary.json"]).unwrap();
    assert_eq!(s["removed_files"], serde_json::json!(["old.png"]));
    assert_eq!(s["stale_files"], serde_json::json!(["notes.txt"]));
}
