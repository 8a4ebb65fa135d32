//! Pinned supports that leave the shell a rigid-body rotation are named
//! (`fe::stage::pinned_mechanism`).

use crate::support::cli::{Workdir, expect_ok};
use crate::support::meshes::plate;
use deep_trails::fe::stage::pinned_mechanism;
use deep_trails::io::obj::write_mesh_obj;

const PTS: [[f64; 3]; 5] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [2.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [3.0, 0.0, 0.0],
];

#[test]
fn one_or_two_pins_are_a_mechanism() {
    assert!(pinned_mechanism(&PTS, &[0]).unwrap().contains("1 pinned"));
    assert!(
        pinned_mechanism(&PTS, &[0, 3])
            .unwrap()
            .contains("2 pinned")
    );
}

#[test]
fn pins_on_one_line_are_a_mechanism_and_a_triangle_is_not() {
    // Four nodes on the x axis, listed in no particular order.
    let line = pinned_mechanism(&PTS, &[2, 0, 4, 1]).unwrap();
    assert!(line.contains("one line"), "{line}");
    // Three of them plus one off the axis hold every rigid-body motion.
    assert_eq!(pinned_mechanism(&PTS, &[0, 1, 3]), None);
    assert_eq!(pinned_mechanism(&PTS, &[2, 0, 4, 3]), None);
    // Coincident nodes span no line at all.
    assert!(pinned_mechanism(&[[1.0; 3]; 3], &[0, 1, 2]).is_some());
}

/// The warning through the CLI: a plate pinned along its whole boundary runs without it (the
/// stage's own parameter check once warned for every scene), one pinned corner draws it.
#[test]
fn the_run_warns_only_for_a_mechanism() {
    let w = Workdir::new();
    // 3 x 3 quads, 1.5 m square, at z = 0
    write_mesh_obj(&w.path("plate.obj"), &plate(3, 3, 1.5, 1.5)).expect("the plate written");
    let scene = |supports: &str| {
        format!(
            "Scene(name: \"plate\", seed: 1, stages: [Stage(name: \"structure\", run: Once, \
             systems: [LoadMesh(path: \"plate.obj\"), Structure(thickness: 0.004, supports: \
             {supports}, ramp_time: 0.01, end_time: 0.02, output_interval: 0.01)])])"
        )
    };
    let warning = "as a rigid body";
    w.write("held.ron", scene("LowestBoundary(tolerance: 0.001)"));
    let held = expect_ok(w.dir(), &["run", "held.ron", "--out", "held"]);
    assert!(!held.stderr.contains(warning), "{}", held.stderr);
    w.write("corner.ron", scene("Nodes([0])"));
    let corner = expect_ok(w.dir(), &["run", "corner.ron", "--out", "corner"]);
    assert!(corner.stderr.contains("1 pinned"), "{}", corner.stderr);
    assert!(corner.stderr.contains(warning), "{}", corner.stderr);
}
