//! `summary.json` helpers: the FNV-1a 64 scene hash against the published test vectors, the
//! split of times and rates into `timing`, and the sorting of an output folder's old files.

use deep_trails::io::hash::{fnv1a_64, fnv1a_64_hex};
use deep_trails::io::stale::{Stale, remove, scan};
use deep_trails::sim::outputs::split_timing;
use serde_json::json;

#[test]
fn fnv1a_64_matches_the_published_test_vectors() {
    // test vectors of the FNV reference code (Noll, "FNV hash" test suite; IETF
    // draft-eastlake-fnv appendix): "", "a", "foobar"
    assert_eq!(fnv1a_64(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a_64(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a_64(b"foobar"), 0x8594_4171_f739_67e8);
    assert_eq!(fnv1a_64_hex(b"a"), "af63dc4c8601ec8c");
}

#[test]
fn times_and_rates_move_to_timing_in_the_same_shape() {
    let mut v = json!({
        "seed": 3,
        "stages": [
            {"name": "trails", "steps": 40, "seconds": 1.5},
            {"name": "quiet", "steps": 1}
        ],
        "trails": {"agents": 10, "agent_steps_per_second": 2.0e6},
        "fe": {"cycles": 7, "wall_seconds": 0.25, "solver": {"element_cycles_per_second": 9.0}}
    });
    let t = split_timing(&mut v).unwrap();
    assert_eq!(
        v,
        json!({
            "seed": 3,
            "stages": [{"name": "trails", "steps": 40}, {"name": "quiet", "steps": 1}],
            "trails": {"agents": 10},
            "fe": {"cycles": 7, "solver": {}}
        })
    );
    assert_eq!(
        t,
        json!({
            "stages": [{"name": "trails", "seconds": 1.5}, null],
            "trails": {"agent_steps_per_second": 2.0e6},
            "fe": {"wall_seconds": 0.25, "solver": {"element_cycles_per_second": 9.0}}
        })
    );
    assert!(split_timing(&mut json!({"a": [1, {"b": 2}]})).is_none());
}

#[test]
fn old_files_claimed_by_the_previous_summary_are_removed_others_listed() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir_all(d.join("fe")).unwrap();
    for f in ["mesh.glb", "fe/fe_00001.vtu", "notes.txt", "summary.json"] {
        std::fs::write(d.join(f), b"x").unwrap();
    }
    std::fs::write(
        d.join("summary.json"),
        json!({"files": ["mesh.glb", "fe/fe_00001.vtu", "summary.json"]}).to_string(),
    )
    .unwrap();
    let s = scan(d, &["mesh.glb", "summary.json"]);
    assert_eq!(
        s,
        Stale {
            removed: vec!["fe/fe_00001.vtu".into()],
            stale: vec!["notes.txt".into()],
        }
    );
    remove(d, &s).unwrap();
    assert!(!d.join("fe/fe_00001.vtu").exists());
    assert!(d.join("notes.txt").exists() && d.join("mesh.glb").exists());
    // a missing folder has no old files
    assert_eq!(scan(&d.join("absent"), &[]), Stale::default());
}
