//! Bad trajectory files are input errors found at load time: exit code 2, a message naming
//! the file (and line), and no output written.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_deep-trails");

fn scene_for(obj: &Path) -> String {
    format!(
        r#"Scene(name: "bad", stages: [Stage(name: "planes",
            spawn: [Trajectories(source: Obj("{}")), Planes(count: 10)],
            run: Steps(5), systems: [CurveCohesion(), PlaneIntegrate()])])"#,
        obj.display()
    )
}

/// Run `deep-trails run` on a scene using `obj` (written with `contents` unless `None`);
/// returns (exit code, stderr, whether the output folder got any file).
fn run_with(contents: Option<&[u8]>) -> (i32, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("curves.obj");
    if let Some(c) = contents {
        std::fs::write(&obj, c).unwrap();
    }
    let scene = dir.path().join("scene.ron");
    std::fs::write(&scene, scene_for(&obj)).unwrap();
    let out = dir.path().join("out");
    let o = Command::new(BIN)
        .args([
            "run",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        !out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(),
        "output written"
    );
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        obj.display().to_string(),
    )
}

#[test]
fn missing_file() {
    let (code, err, obj) = run_with(None);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&obj) && err.contains("cannot read"), "{err}");
}

#[test]
fn not_obj() {
    let (code, err, obj) = run_with(Some(b"ply\nformat binary_little_endian 1.0\nend_header\n"));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&format!("{obj}:1: not an OBJ file")), "{err}");
    let (code, err, obj) = run_with(Some(b"v 0 0 0\n\x00\x9f\x92\x96"));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&format!("{obj}:2: not an OBJ file")), "{err}");
}

#[test]
fn no_polylines() {
    let (code, err, obj) = run_with(Some(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&obj) && err.contains("no polylines"), "{err}");
}

#[test]
fn nan_coordinates() {
    let (code, err, obj) = run_with(Some(b"v 0 0 0\nv 1 0 0\nv 1 NaN 0\nl 1 2 3\n"));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("{obj}:3:")) && err.contains("`NaN`"),
        "{err}"
    );
}

#[test]
fn index_out_of_range() {
    let (code, err, obj) = run_with(Some(b"v 0 0 0\nv 1 0 0\n\nl 1 2 7\n"));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("{obj}:4:")) && err.contains("out of range"),
        "{err}"
    );
}
