//! `scenes/ornament.ron` through the binary at `--threads 1` and `--threads 2` (run side by
//! side): identical files and summaries outside `timing`, and the ornament's structural result:
//! the largest displacement at least 5x smaller with carbon ribs weighing at most half the bare
//! shell and holding the larger share of the strain energy.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

fn start(scene: &Path, out: &Path, threads: u32) -> Child {
    Command::new(env!("CARGO_BIN_EXE_deep-trails"))
        .args(["-q", "run"])
        .arg(scene)
        .arg("--out")
        .arg(out)
        .args(["--threads", &threads.to_string()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts")
}

/// Every file under `dir` by its path relative to `dir`.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p: PathBuf = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn untimed(bytes: &[u8]) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(bytes).unwrap();
    v.as_object_mut().unwrap().remove("timing").expect("timing");
    v
}

#[test]
fn ornament_scene_stiffens_the_vault_and_does_not_depend_on_threads() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/ornament.ron");
    let dir = tempfile::tempdir().unwrap();
    let (o1, o2) = (dir.path().join("t1"), dir.path().join("t2"));
    let runs = [start(&scene, &o1, 1), start(&scene, &o2, 2)];
    for r in runs {
        let out = r.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let (a, b) = (files(&o1), files(&o2));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        if name == "summary.json" {
            assert_eq!(untimed(bytes), untimed(&b[name]), "summary.json differs");
        } else {
            assert!(bytes == &b[name], "{name} differs between 1 and 2 threads");
        }
    }
    for f in [
        "ornament/network.obj",
        "ornament/network.png",
        "ornament/deformation.png",
        "ornament/ornamented.k",
    ] {
        assert!(a.contains_key(f), "{f} written");
    }
    let s: serde_json::Value = serde_json::from_slice(&a["summary.json"]).unwrap();
    let bodies = &s["bodies"];
    let orn = &s["ornament"];
    eprintln!("bodies {bodies}\nornament {orn}\ntiming {}", s["timing"]);
    let num = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    assert!(num(bodies, "bodies") >= 10.0);
    assert_eq!(num(bodies, "tentacles"), num(bodies, "bodies") * 2.0);
    assert!(num(bodies, "locked_tips") >= 0.5 * num(bodies, "tentacles"));
    // The network's length is that of its polylines in the .obj file.
    let obj = String::from_utf8(a["ornament/network.obj"].clone()).unwrap();
    let pts: Vec<[f64; 3]> = obj
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let c: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [c[0], c[1], c[2]]
        })
        .collect();
    let mut length = 0.0;
    for l in obj.lines().filter_map(|l| l.strip_prefix("l ")) {
        let ids: Vec<usize> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
        for w in ids.windows(2) {
            let (p, q) = (pts[w[0] - 1], pts[w[1] - 1]);
            length += (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt();
        }
    }
    assert!((length / num(bodies, "network_length") - 1.0).abs() < 1e-4);
    // The structural result.
    let reduction = num(orn, "displacement_reduction");
    assert!(
        (num(orn, "max_displacement_bare") / num(orn, "max_displacement_ornamented") - reduction)
            .abs()
            < 1e-9 * reduction
    );
    assert!(reduction >= 5.0, "displacement reduced {reduction}x");
    assert!(num(orn, "ornament_mass_fraction") <= 0.5);
    assert!(num(orn, "ornament_mass_fraction") > 0.0);
    assert!(num(orn, "stress_share_ornament") > 0.5);
    assert!(num(orn, "max_von_mises_bare") > 0.0 && num(orn, "max_von_mises_ornamented") > 0.0);
}
