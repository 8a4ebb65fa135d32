//! `validate` is the run's own check: every defect `run` rejects before stepping (parse errors,
//! parameter ranges, spawner regions outside the field, too few free voxels, budgets) exits 2
//! from both commands with the same `file:line:col` message, a caret under the value, and
//! no output folder. Raw parser messages are rewritten to name the field and what it expects.
//! Then a short fuzz run of the scene parser.

use crate::support::cli::Workdir;
use crate::support::fuzz;

const GOOD: &str = r#"Scene(
    name: "ok",
    field: Field(dims: (16, 16, 8), voxel_size: 0.1),
    stages: [
        Stage(
            name: "trails",
            spawn: [Agents(count: 50)],
            run: Steps(3),
            systems: [Sense(sensors: 9, offset: 3.0), Move(border: Clamp), Deposit(), Diffuse()],
        ),
    ],
)
"#;

/// `command` (`validate` or `run`) on `text` written as `bad.ron` in `w` (output folder `out`).
fn args(command: &str) -> Vec<&str> {
    match command {
        "run" => vec!["-q", "run", "bad.ron", "--out", "out"],
        _ => vec!["-q", command, "bad.ron"],
    }
}

/// `from` replaced by `to` (once) in the good scene.
fn mutant(from: &str, to: &str) -> String {
    assert_eq!(GOOD.matches(from).count(), 1, "{from}");
    GOOD.replacen(from, to, 1)
}

/// Both commands exit 2 with one message at `bad.ron:line:col`, the caret in that column.
fn assert_rejected(text: &str, line: usize, col: usize, needles: &[&str]) {
    let w = Workdir::new();
    w.write("bad.ron", text);
    let at = format!("bad.ron:{line}:{col}: ");
    let v = w.expect_rejected(&args("validate"), &at, needles);
    let r = w.expect_rejected(&args("run"), &at, needles);
    assert_eq!(v.stderr, r.stderr, "validate and run report the same");
    let e = &v.stderr;
    // the caret sits under column `col` of the quoted source line
    let lines: Vec<&str> = e.lines().collect();
    let src = lines
        .iter()
        .position(|l| l.trim_start().starts_with(&format!("{line} | ")))
        .unwrap_or_else(|| panic!("no source line in:\n{e}"));
    let bar = lines[src].find(" | ").unwrap() + 3;
    let caret = lines[src + 1].find('^').expect("a caret line");
    assert_eq!(caret - bar + 1, col, "caret column in:\n{e}");
}

/// 1-based (line, column) of the first `needle` in `text`.
fn place(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).unwrap();
    let line = text[..at].matches('\n').count() + 1;
    let col = at - text[..at].rfind('\n').map_or(0, |p| p + 1) + 1;
    (line, col)
}

#[test]
fn the_good_scene_validates_and_runs() {
    let w = Workdir::new();
    w.write("bad.ron", GOOD);
    assert_eq!(w.run(&args("validate")).code, 0);
    let r = w.run(&args("run"));
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(w.path("out").exists());
}

#[test]
fn fractional_count_names_the_field_and_the_whole_number_it_expects() {
    let t = mutant("sensors: 9", "sensors: 17.5");
    let (l, c) = place(&t, "17.5");
    assert_rejected(
        &t,
        l,
        c,
        &["`sensors` expects a whole number, found `17.5`"],
    );
}

#[test]
fn negative_count_is_a_range_error_at_the_value() {
    let t = mutant("count: 50", "count: -700");
    let (l, c) = place(&t, "-700");
    assert_rejected(
        &t,
        l,
        c,
        &["`count` must be a whole number >= 0, found `-700`"],
    );
}

#[test]
fn misspelt_variant_suggests_the_closest() {
    let t = mutant("border: Clamp", "border: Clmap");
    let (l, c) = place(&t, "Clmap");
    assert_rejected(
        &t,
        l,
        c,
        &[
            "unknown variant `Clmap`",
            "did you mean `Clamp`?",
            "Reflect",
        ],
    );
}

#[test]
fn parameter_range_error_points_at_the_value() {
    let t = mutant("Diffuse()", "Diffuse(evaporation: 1.5)");
    let (l, c) = place(&t, "1.5");
    assert_rejected(&t, l, c, &["evaporation must be in [0, 1)"]);
}

#[test]
fn agents_outside_the_field_are_rejected_by_validate_too() {
    let t = mutant(
        "Agents(count: 50)",
        "Agents(count: 50, region: Box(min: (5.0, 5.0, 5.0), max: (6.0, 6.0, 6.0)))",
    );
    let (l, c) = place(&t, "Box(min");
    assert_rejected(
        &t,
        l,
        c,
        &["region must be a region holding free voxels of the field"],
    );
}

#[test]
fn more_agents_than_free_voxels_are_rejected_by_validate_too() {
    // 16 x 16 x 8 = 2048 voxels
    let t = mutant("count: 50", "count: 5000");
    let (l, c) = place(&t, "5000");
    assert_rejected(&t, l, c, &["count must be at most 2048", "(got 5000)"]);
}

#[test]
fn truncated_and_empty_scenes_name_the_place() {
    // cut after the spawn list: the parser stops after its last token, line 7
    let w = Workdir::new();
    w.write("bad.ron", &GOOD[..GOOD.find("run: Steps").unwrap()]);
    let v = w.expect_rejected(&args("validate"), "bad.ron:7:", &["the file ends early"]);
    assert!(
        !v.stderr.contains("(in `"),
        "no field for an early end: {}",
        v.stderr
    );
    w.write("bad.ron", "");
    w.expect_rejected(&args("validate"), "bad.ron:1:1: ", &[]);
}

#[test]
fn fuzzed_scenes_never_panic() {
    fuzz::short_run("scene", fuzz::scene_target());
}
