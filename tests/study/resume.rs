//! Whole studies of a tiny chain (trails -> planes -> quad mesh -> structure): `study.csv` is
//! byte-identical between one run at 1 thread, three shards at 2 threads merged by `collect`,
//! and a run killed midway (one variant folder missing, one half-written, a temporary folder
//! left) and rerun, which recomputes only those and leaves the finished variants' files
//! untouched.

use deep_trails::sim::Progress;
use deep_trails::study::{Shard, collect, prepare, run};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The base scene: three cues in a 1.6 x 1.6 x 0.8 m field, a few hundred steps of trails,
/// a few hundred planes, a coarse triangle mesh and a short structure run.
pub const BASE: &str = include_str!("../../scenes/study_tiny.ron");

/// Three layouts: v001 is rejected by the filter (three cues at Z = 0.4 within 0.02 m); the
/// others run the chain, each mesh analysed on every orientation found (or its ground trim).
const STUDY: &str = r#"Study(
    name: "tiny",
    base: "base.ron",
    cue_radius: 0.05,
    layouts: [
        Listed([
            [(0.8, 1.3, 0.45), (0.35, 0.4, 0.3), (1.25, 0.45, 0.55)],
            [(0.8, 1.3, 0.4), (0.35, 0.4, 0.41), (1.25, 0.45, 0.39)],
        ]),
        Random(count: 1, cues: 3, min: (0.3, 0.3, 0.25), max: (1.3, 1.3, 0.6), seed: 11),
    ],
    orientations: All,
    criteria: Criteria(angle_deg: 20.0, elevation: Some((0.05, 1.0))),
)
"#;

fn setup(dir: &Path) -> PathBuf {
    std::fs::write(dir.join("base.ron"), BASE).unwrap();
    let p = dir.join("study.ron");
    std::fs::write(&p, STUDY).unwrap();
    p
}

fn in_pool<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// Every file under `dir/variants` but `timing.json`: relative path -> (bytes, mtime).
fn variant_files(dir: &Path) -> BTreeMap<String, (Vec<u8>, std::time::SystemTime)> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.join("variants")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().unwrap() != "timing.json" {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                let m = e.metadata().unwrap().modified().unwrap();
                out.insert(rel, (std::fs::read(&p).unwrap(), m));
            }
        }
    }
    out
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let (p, q) = (e.path(), to.join(e.file_name()));
        if p.is_dir() {
            copy_dir(&p, &q);
        } else {
            std::fs::copy(&p, &q).unwrap();
        }
    }
}

#[test]
fn one_run_shards_and_a_resumed_run_give_the_same_table_at_1_and_2_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let study = setup(tmp.path());
    let prepared = prepare(&study).unwrap();
    assert_eq!(prepared.plan.variants.len(), 3);
    assert_eq!(
        prepared.context.tolerance, 0.025,
        "half of the 0.05 m voxel"
    );
    let silent = Progress::default();

    // one run, one thread
    let a = tmp.path().join("a");
    let report = in_pool(1, || run(&prepared, &a, Shard::default(), 1, &silent)).unwrap();
    assert_eq!(report.ran.len(), 3);
    assert!(report.collected && report.skipped.is_empty());
    let csv_a = std::fs::read(a.join("study.csv")).unwrap();
    let text = String::from_utf8(csv_a.clone()).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    // one row per rejected variant, one per variant and orientation otherwise, in order
    assert!(rows.len() >= 3, "{text}");
    let order: Vec<(&str, &str)> = rows.iter().map(|r| (r[0], r[1])).collect();
    let mut sorted = order.clone();
    sorted.sort_by_key(|(v, o)| (v.to_string(), o.parse::<usize>().unwrap_or(0)));
    assert_eq!(order, sorted, "{text}");
    assert!(
        text.contains("v001,,false,\"cues 0, 1 and 2 share Z"),
        "{text}"
    );
    let valid: Vec<&Vec<&str>> = rows.iter().filter(|r| r[2] == "true").collect();
    assert!(
        valid.len() >= 2,
        "at least two layouts of the tiny chain give a valid mesh:\n{text}"
    );
    let mut ranks: Vec<usize> = valid
        .iter()
        .map(|r| r[r.len() - 1].parse().unwrap())
        .collect();
    ranks.sort_unstable();
    assert_eq!(ranks, (1..=valid.len()).collect::<Vec<_>>());
    assert!(
        valid.iter().any(|r| r[r.len() - 2] == "true"),
        "someone is on the Pareto front"
    );
    for r in &valid {
        let num = |k: usize| r[k].parse::<f64>().unwrap();
        // area m^2, von Mises Pa, displacement m, horizontality %, mass kg: physical ranges
        assert!(num(5) > 0.1 && num(6) > 0.0 && num(7) > 0.0 && (0.0..=100.0).contains(&num(8)));
        // mass = area x 4 mm x 1950 kg/m^3 (one piece, nothing dropped), 1e-9 relative
        assert!(
            (num(9) - num(5) * 0.004 * 1950.0).abs() < 1e-9 * num(9),
            "{r:?}"
        );
    }
    for f in [
        "summary.json",
        "contact_sheet.png",
        "plots/area_vs_horizontality.png",
        "best.ron",
    ] {
        assert!(a.join(f).is_file(), "{f}");
    }
    // each analysed orientation has its LS-DYNA deck and its scene
    for r in &valid {
        for f in ["structure.k", "scene.ron"] {
            assert!(a.join(format!("variants/{}/o{}/{f}", r[0], r[1])).is_file());
        }
    }
    let best = std::fs::read_to_string(a.join("best.ron")).unwrap();
    let top = valid.iter().find(|r| r[r.len() - 1] == "1").unwrap();
    assert_eq!(
        best,
        std::fs::read_to_string(a.join(format!("variants/{}/o{}/scene.ron", top[0], top[1])))
            .unwrap()
    );

    // three shards at two threads, then collect
    let b = tmp.path().join("b");
    for i in 0..3 {
        let r = in_pool(2, || {
            run(&prepared, &b, Shard { index: i, count: 3 }, 2, &silent)
        })
        .unwrap();
        assert_eq!(r.collected, i == 2);
    }
    std::fs::remove_file(b.join("study.csv")).unwrap();
    collect(&b, 2).unwrap();
    assert_eq!(
        std::fs::read(b.join("study.csv")).unwrap(),
        csv_a,
        "3 shards + collect"
    );
    assert_eq!(
        variant_files(&a)
            .into_iter()
            .map(|(k, v)| (k, v.0))
            .collect::<Vec<_>>(),
        variant_files(&b)
            .into_iter()
            .map(|(k, v)| (k, v.0))
            .collect::<Vec<_>>(),
        "variant files"
    );

    // killed midway: v002 missing, v001 half-written, a temporary folder of v002 left behind
    let c = tmp.path().join("c");
    copy_dir(&a, &c);
    std::fs::remove_file(c.join("study.csv")).unwrap();
    std::fs::remove_dir_all(c.join("variants/v002")).unwrap();
    std::fs::remove_file(c.join("variants/v001/result.json")).unwrap();
    std::fs::create_dir_all(c.join("variants/.v002.tmp999999/o0")).unwrap();
    std::fs::write(
        c.join("variants/.v002.tmp999999/o0/structure.k"),
        "*KEYWORD\n",
    )
    .unwrap();
    let before = variant_files(&c);
    std::thread::sleep(std::time::Duration::from_millis(20));
    let r = in_pool(2, || run(&prepared, &c, Shard::default(), 2, &silent)).unwrap();
    assert_eq!(r.ran, ["v001", "v002"]);
    assert_eq!(r.skipped, ["v000"]);
    assert_eq!(
        std::fs::read(c.join("study.csv")).unwrap(),
        csv_a,
        "resumed run"
    );
    assert!(!c.join("variants/.v002.tmp999999").exists());
    let after = variant_files(&c);
    for (k, v) in &before {
        if k.starts_with("variants/v000") {
            assert_eq!(after.get(k), Some(v), "{k} was touched");
        }
    }
}
