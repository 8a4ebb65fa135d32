//! Mutation tests of the PLY and OBJ readers: every defect (a header claiming 10^12
//! vertices, NaN, counts larger than the data, faces on vertices the file lacks, truncated and
//! empty files) exits 2 naming file and line and writes nothing, through `deep-trails mesh`
//! (clouds) and a scene's `LoadMesh` (shell meshes). Then short fuzz runs of both readers.

use crate::support::fuzz;
use std::path::Path;
use std::process::Command;

struct Outcome {
    code: i32,
    stderr: String,
    wrote: bool,
}

/// `deep-trails mesh bad.ply --out m.ply` on `bytes`.
fn mesh_cli(bytes: &[u8]) -> Outcome {
    let dir = tempfile::tempdir().unwrap();
    let cloud = dir.path().join("bad.ply");
    std::fs::write(&cloud, bytes).unwrap();
    let out = dir.path().join("m.ply");
    let o = Command::new(env!("CARGO_BIN_EXE_deep-trails"))
        .args([
            "-q",
            "mesh",
            cloud.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    Outcome {
        code: o.status.code().unwrap_or(-1),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        wrote: Path::new(&out).exists(),
    }
}

/// `deep-trails run` of a scene whose only stage loads `file` (named `bad.<ext>`) as its shell.
fn load_mesh_scene(ext: &str, bytes: &[u8]) -> Outcome {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(format!("bad.{ext}")), bytes).unwrap();
    let scene = dir.path().join("s.ron");
    std::fs::write(
        &scene,
        format!(
            "Scene(name: \"m\", stages: [Stage(name: \"shell\", run: Once, systems: [LoadMesh(path: \"bad.{ext}\")])])"
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_deep-trails"))
        .args([
            "-q",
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
        wrote: Path::new(&out).exists(),
    }
}

fn assert_rejected(o: &Outcome, at: &str, needles: &[&str]) {
    assert_eq!(o.code, 2, "exit code; stderr: {}", o.stderr);
    assert!(!o.wrote, "nothing may be written: {}", o.stderr);
    assert!(!o.stderr.contains("panicked"), "{}", o.stderr);
    assert!(o.stderr.contains(at), "expected `{at}` in: {}", o.stderr);
    for n in needles {
        assert!(o.stderr.contains(n), "expected `{n}` in: {}", o.stderr);
    }
}

fn seed(name: &str) -> Vec<u8> {
    let (target, file) = name.split_once('/').unwrap();
    std::fs::read(fuzz::corpus_dir(target).join(file)).unwrap()
}

fn replaced(bytes: &[u8], from: &str, to: &str) -> Vec<u8> {
    let text = String::from_utf8_lossy(bytes);
    let at = text
        .find(from)
        .unwrap_or_else(|| panic!("`{from}` in the seed"));
    let mut v = bytes[..at].to_vec();
    v.extend_from_slice(to.as_bytes());
    v.extend_from_slice(&bytes[at + from.len()..]);
    v
}

#[test]
fn the_seed_meshes_load() {
    for (ext, name) in [
        ("ply", "ply/quad_ascii.ply"),
        ("ply", "ply/quad_binary.ply"),
        ("obj", "obj/grid.obj"),
    ] {
        let o = load_mesh_scene(ext, &seed(name));
        assert_eq!(o.code, 0, "{name}: {}", o.stderr);
    }
}

#[test]
fn ply_header_claiming_a_trillion_vertices_fails_cleanly() {
    for (name, line, faces) in [
        ("ply/quad_ascii.ply", 4, "element face 3"),
        ("ply/quad_binary.ply", 3, "element face 2"),
    ] {
        let bytes = replaced(
            &seed(name),
            "element vertex 5",
            "element vertex 1000000000000",
        );
        let o = mesh_cli(&bytes);
        let at = format!("bad.ply:{line}:3");
        assert_rejected(&o, &at, &["claims 1000000000000 `vertex` entries"]);
        let o = mesh_cli(&replaced(&seed(name), faces, "element face 1000000000000"));
        assert_rejected(&o, "bad.ply:", &["claims 1000000000000 `face` entries"]);
    }
}

#[test]
fn ply_defects_name_their_line() {
    let ascii = seed("ply/quad_ascii.ply");
    // NaN coordinate on the second vertex line (line 15)
    let o = mesh_cli(&replaced(&ascii, "1 0 0 0 0 1", "1 NaN 0 0 0 1"));
    assert_rejected(&o, "bad.ply:15:2", &["not a finite number"]);
    // more vertices claimed than the body holds: the faces are read as vertices, then it ends
    let o = mesh_cli(&replaced(&ascii, "element vertex 5", "element vertex 9"));
    assert_rejected(&o, "bad.ply:", &["vertex"]);
    // a list longer than its line
    let o = load_mesh_scene("ply", &replaced(&ascii, "3 0 1 4", "200 0 1 4"));
    assert_rejected(&o, "bad.ply:20", &["list length 200"]);
    // a face on a vertex the file lacks
    let o = load_mesh_scene("ply", &replaced(&ascii, "3 1 2 4", "3 1 2 7"));
    assert_rejected(&o, "bad.ply:", &["uses vertex 7"]);
    // truncated binary body
    let bin = seed("ply/quad_binary.ply");
    let o = mesh_cli(&bin[..bin.len() - 7]);
    assert_rejected(&o, "bad.ply:", &["binary body ends inside face"]);
    let o = mesh_cli(b"");
    assert_rejected(&o, "bad.ply:1", &["empty file"]);
}

#[test]
fn obj_defects_name_their_line() {
    let obj = seed("obj/grid.obj");
    let o = load_mesh_scene(
        "obj",
        &replaced(&obj, "v 0.500 0.000 0.2000", "v 0.500 nan 0.2000"),
    );
    assert_rejected(&o, "bad.obj:4", &["vertex coordinate y `nan`"]);
    let o = load_mesh_scene("obj", &replaced(&obj, "f 1 2 6 5", "f 1 2 6 99"));
    assert_rejected(
        &o,
        "bad.obj:",
        &["vertex index 99 is out of range (the file has 12 vertices)"],
    );
    let o = load_mesh_scene("obj", &replaced(&obj, "f 1 2 6 5", "f 1 0 6 5"));
    assert_rejected(&o, "bad.obj:", &["index 0"]);
    let o = load_mesh_scene(
        "obj",
        &replaced(&obj, "f 1 2 6 5", "f 1 99999999999999999999 6 5"),
    );
    assert_rejected(&o, "bad.obj:", &["is not a vertex index"]);
    let text = String::from_utf8_lossy(&obj).into_owned();
    // cut after the x of the second vertex
    let cut = &text[..text.find("v 0.500 0.000").unwrap() + "v 0.500".len()];
    let o = load_mesh_scene("obj", cut.as_bytes());
    assert_rejected(&o, "bad.obj:4", &["vertex coordinate y `(missing)`"]);
    let o = load_mesh_scene("obj", b"");
    assert_rejected(&o, "bad.obj", &["no faces"]);
}

#[test]
fn fuzzed_ply_and_obj_never_panic() {
    let p = fuzz::run(
        "ply",
        &fuzz::corpus("ply"),
        3000,
        14,
        fuzz::ply_target(),
        |_| {},
    );
    let o = fuzz::run(
        "obj",
        &fuzz::corpus("obj"),
        3000,
        14,
        fuzz::obj_target(),
        |_| {},
    );
    assert!(p.rejected > 0 && o.rejected > 0, "{p:?} {o:?}");
}
