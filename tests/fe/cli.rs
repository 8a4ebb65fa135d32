//! `deep-trails fe` end to end: outputs, thread-count determinism, bad decks exit 2 with file and
//! line and write nothing.

use crate::support::cli::{Workdir, expect_ok};
use crate::support::fe_models as fe_common;

use std::path::Path;

fn scene_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/fe/cantilever.k"))
        .unwrap()
}

#[test]
fn runs_a_deck_and_writes_every_output() {
    let dir = tempfile::tempdir().unwrap();
    let deck = dir.path().join("c.k");
    std::fs::write(
        &deck,
        scene_text().replace("       1.0         0\n", "      0.02         0\n"),
    )
    .unwrap();
    let out = dir.path().join("out");
    expect_ok(
        dir.path(),
        &["fe", deck.to_str().unwrap(), "--out", out.to_str().unwrap()],
    );
    let nodout = std::fs::read_to_string(out.join("nodout.csv")).unwrap();
    assert!(nodout.starts_with("time,node,ux,uy,uz\n"));
    assert!(nodout.lines().count() > 3);
    let glstat = std::fs::read_to_string(out.join("glstat.csv")).unwrap();
    assert!(glstat.starts_with("time,kinetic,internal,hourglass,external_work,time_step"));
    assert!(out.join("fe.pvd").exists() && out.join("fe_00000.vtu").exists());
    for png in ["deformed.png", "history.png"] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG"), "{png}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let fe = &s["fe"];
    for k in [
        "nodes",
        "elements",
        "time_steps",
        "dt",
        "end_time",
        "max_displacement",
        "max_von_mises",
        "added_mass_fraction",
        "eroded",
        "energy_balance_error",
        "final_displacement",
    ] {
        assert!(!fe[k].is_null(), "missing {k}");
    }
    assert_eq!(fe["nodes"], 63);
    // the machine-dependent rate sits in `timing`, not among the results
    assert!(fe.get("element_cycles_per_second").is_none());
    assert!(
        s["timing"]["fe"]["element_cycles_per_second"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    assert_eq!(s["schema_version"], 1);
    let files: Vec<&str> = s["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    for f in &files {
        assert!(out.join(f).is_file(), "{f} listed but not written");
    }
    assert!(files.contains(&"fe_00000.vtu") && files.last() == Some(&"summary.json"));
    assert!(fe["final_displacement"]["21"].is_array());
    // Early in the ramp the tip is still close to free fall under the ramped load:
    // nothing has blown up and it moves down.
    assert!(fe["final_displacement"]["21"][2].as_f64().unwrap() < 0.0);
}

#[test]
fn outputs_are_identical_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    // 24 x 24 plate: several element and node chunks, so the parallel paths run.
    let n = 24;
    let (nodes, shells) = fe_common::grid(n, n, |i, j| {
        let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
        [x, y, 0.1 * (x - 0.5) * (y - 0.5)]
    });
    let mut m = fe_common::base(nodes, shells, 1950.0, 1.3e10, 0.284, 0.004);
    fe_common::fix(&mut m, (0..=n).map(|i| fe_common::grid_id(n, i, 0)), 0b111);
    m.curves.push(deep_trails::fe::loads::LoadCurve::new(
        1,
        vec![(0.0, 0.0), (0.01, 1.0)],
    ));
    m.body_loads
        .push(deep_trails::fe::loads::BodyLoad::gravity(2, 9.81, 1));
    m.history_nodes = vec![fe_common::grid_id(n, n, n)];
    m.control.end_time = 0.004;
    m.control.output_dt = 0.001;
    let deck = dir.path().join("plate.k");
    std::fs::write(&deck, deep_trails::fe::deck::write_deck(&m)).unwrap();
    let mut outs = Vec::new();
    for t in ["1", "2"] {
        let out = dir.path().join(format!("t{t}"));
        let args = [
            "--threads",
            t,
            "fe",
            deck.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        expect_ok(dir.path(), &args);
        outs.push(out);
    }
    let mut names: Vec<_> = std::fs::read_dir(&outs[0])
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert!(names.len() > 4);
    for name in names {
        let a = std::fs::read(outs[0].join(&name)).unwrap();
        let b = std::fs::read(outs[1].join(&name)).unwrap();
        if name == "summary.json" {
            // Wall-clock speed and the thread count (in `timing`) differ; everything else
            // must match.
            let strip = |v: &[u8]| {
                let mut j: serde_json::Value = serde_json::from_slice(v).unwrap();
                j.as_object_mut().unwrap().remove("timing");
                j
            };
            assert_eq!(strip(&a), strip(&b));
        } else {
            assert!(a == b, "{name:?} differs between 1 and 2 threads");
        }
    }
}

#[test]
fn malformed_decks_exit_2_with_file_and_line_and_write_nothing() {
    let base = scene_text();
    let line_of = |needle: &str| base.lines().position(|l| l.contains(needle)).unwrap() + 1;
    let cases = [
        // (replace, with, expected line)
        (
            "       1.0         0\n",
            "       abc         0\n",
            line_of("       1.0         0"),
        ),
        (
            "         1    1950.0   1.30E10",
            "         1    1950.0   1.30X10",
            line_of("1950.0   1.30E10"),
        ),
        (
            "      21      0.50000000",
            "      21      0.5000000q",
            line_of("      21      0.50000000"),
        ),
        (
            "         1      9.81",
            "         1      9.8.1",
            line_of("         1      9.81"),
        ),
        (
            "         0      84.0",
            "         0     -84.0",
            line_of("         0      84.0"),
        ),
        (
            "         1         2  0.833333         2",
            "         1         2  0.833333         9",
            line_of("  0.833333         2"),
        ),
    ];
    let w = Workdir::new();
    for (k, (from, to, line)) in cases.iter().enumerate() {
        assert!(base.contains(from), "case {k}");
        let deck = format!("bad{k}.k");
        w.write(&deck, base.replacen(from, to, 1));
        w.expect_rejected(
            &["-q", "fe", &deck, "--out", "out"],
            &format!("{deck}:{line}:"),
            &[],
        );
    }
    // A missing node reference is a model error: exit 2, no output.
    w.write(
        "missing.k",
        base.replacen(
            "       1       1       1       2      23      22",
            "       1       1       1       2      23     999",
            1,
        ),
    );
    w.expect_rejected(
        &["-q", "fe", "missing.k", "--out", "out"],
        "missing.k",
        &["999"],
    );
}
