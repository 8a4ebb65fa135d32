//! Bad scenes exit with code 2, name file:line:column and what was expected, suggest the right
//! name for misspelt systems and fields, and write no output.

use std::path::Path;
use std::process::Command;

const GOOD: &str = r#"Scene(
    name: "ok",
    field: Field(dims: (16, 16, 8), voxel_size: 0.1),
    stages: [
        Stage(
            name: "trails",
            spawn: [Agents(count: 50)],
            run: Steps(5),
            systems: [Sense(offset: 3.0), Move(), Deposit(), Diffuse()],
        ),
    ],
)
"#;

struct Outcome {
    code: i32,
    stderr: String,
    out_exists: bool,
}

fn run_scene(text: &str) -> Outcome {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("bad.ron");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_deep-trails"))
        .args([
            "run",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    Outcome {
        code: o.status.code().unwrap_or(-1),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        out_exists: Path::new(&out).exists(),
    }
}

/// Replace `from` by `to` in the good scene (exactly once).
fn broken(from: &str, to: &str) -> String {
    assert_eq!(GOOD.matches(from).count(), 1, "{from}");
    GOOD.replace(from, to)
}

fn assert_bad(text: &str, line: usize, needles: &[&str]) {
    let o = run_scene(text);
    assert_eq!(o.code, 2, "exit code; stderr: {}", o.stderr);
    assert!(!o.out_exists, "no output folder may be written");
    let at = format!("bad.ron:{line}:");
    assert!(o.stderr.contains(&at), "expected `{at}` in: {}", o.stderr);
    for n in needles {
        assert!(o.stderr.contains(n), "expected `{n}` in: {}", o.stderr);
    }
}

#[test]
fn the_good_scene_runs() {
    let o = run_scene(GOOD);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.out_exists);
}

#[test]
fn syntax_error() {
    assert_bad(
        &broken("name: \"trails\"", "name \"trails\""),
        6,
        &["expected `:` between a field name and its value"],
    );
}

#[test]
fn unknown_system_with_suggestion() {
    assert_bad(
        &broken("Deposit()", "Depozit()"),
        9,
        &["unknown system `Depozit`", "did you mean `Deposit`"],
    );
}

#[test]
fn misspelt_field_with_suggestion() {
    assert_bad(
        &broken("Sense(offset: 3.0)", "Sense(ofset: 3.0)"),
        9,
        &["unknown field `ofset`", "did you mean `offset`"],
    );
    assert_bad(
        &broken("voxel_size: 0.1", "voxel_sise: 0.1"),
        3,
        &["unknown field `voxel_sise`", "did you mean `voxel_size`"],
    );
}

#[test]
fn wrong_type() {
    assert_bad(
        &broken("Sense(offset: 3.0)", "Sense(offset: \"far\")"),
        9,
        &["`offset` expects a number such as 1.0, found `\"far\"`"],
    );
}

#[test]
fn negative_voxel_size() {
    assert_bad(
        &broken("voxel_size: 0.1", "voxel_size: -0.1"),
        3,
        &["voxel_size must be a positive length"],
    );
}

#[test]
fn out_of_range_parameter() {
    assert_bad(
        &broken("Diffuse()", "Diffuse(evaporation: 1.5)"),
        9,
        &["evaporation must be in [0, 1)"],
    );
}

#[test]
fn grid_over_the_memory_budget_states_the_bytes() {
    let text = broken("dims: (16, 16, 8)", "dims: (4000, 4000, 4000)");
    // 64e9 voxels x 10 bytes = 640e9 B = 596.046 GiB, against the default 4 GiB.
    assert_bad(
        &text,
        3,
        &["596.0 GiB", "budget of 4.0 GiB", "memory budget"],
    );
}

#[test]
fn missing_file_is_an_input_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_deep-trails"))
        .args(["validate", "/nonexistent/scene.ron"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/scene.ron"));
}
