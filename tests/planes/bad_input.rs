//! Bad trajectory files are input errors found at load time: exit code 2, a message naming
//! the file (and line), and no output written.

use crate::support::cli::Workdir;
use std::path::Path;

fn scene_for(obj: &Path) -> String {
    format!(
        r#"Scene(name: "bad", stages: [Stage(name: "planes",
            spawn: [Trajectories(source: Obj("{}")), Planes(count: 10)],
            run: Steps(5), systems: [CurveCohesion(), PlaneIntegrate()])])"#,
        obj.display()
    )
}

/// `deep-trails run` on a scene whose trajectories come from `curves.obj` (holding `contents`,
/// or missing): rejected, naming the OBJ file followed by `place`, and each of `needles`.
fn rejected(contents: Option<&[u8]>, place: &str, needles: &[&str]) {
    let w = Workdir::new();
    if let Some(c) = contents {
        w.write("curves.obj", c);
    }
    w.write("scene.ron", scene_for(&w.path("curves.obj")));
    let at = format!("{}{place}", w.arg("curves.obj"));
    w.expect_rejected(&["run", "scene.ron", "--out", "out"], &at, needles);
}

#[test]
fn missing_file() {
    rejected(None, "", &["cannot read"]);
}

#[test]
fn not_obj() {
    rejected(
        Some(b"ply\nformat binary_little_endian 1.0\nend_header\n"),
        ":1: not an OBJ file",
        &[],
    );
    rejected(
        Some(b"v 0 0 0\n\x00\x9f\x92\x96"),
        ":2: not an OBJ file",
        &[],
    );
}

#[test]
fn no_polylines() {
    rejected(
        Some(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
        "",
        &["no polylines"],
    );
}

#[test]
fn nan_coordinates() {
    rejected(
        Some(b"v 0 0 0\nv 1 0 0\nv 1 NaN 0\nl 1 2 3\n"),
        ":3:",
        &["`NaN`"],
    );
}

#[test]
fn index_out_of_range() {
    rejected(
        Some(b"v 0 0 0\nv 1 0 0\n\nl 1 2 7\n"),
        ":4:",
        &["out of range"],
    );
}
