//! `scenes/ornament.ron` through the binary at test size: its `LoadMesh` pointed at the same
//! vault at half the resolution (`meshes/vault_coarse.obj`, 16 x 12 quads) and its isomesh at a
//! 30 mm thickness (a 4 mm one over the whole vault is some 1e7 triangles; the sparse grid
//! itself is tested on thin shells in `mesh::isomesh`), at `--threads 1` and `--threads 2`
//! (run side by side): identical files and summaries outside `timing`; the ornament's
//! structural result: the largest displacement at least 5x smaller with carbon ribs weighing at
//! most half the bare shell, their strips holding the larger share of the strain energy; the isomesh one
//! closed manifold piece. The same scene pointed at another shell (the four-footed canopy,
//! `meshes/canopy_coarse.obj`), otherwise unchanged, reduces its largest displacement clearly.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// `scenes/ornament.ron` with its shell replaced by `mesh` (a file of `scenes/meshes/`) and its
/// isomesh thickness and spacing by `iso`, written into `dir`.
fn scene_on(dir: &Path, mesh: &str, iso: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let text = std::fs::read_to_string(root.join("ornament.ron")).unwrap();
    let shell = root.join("meshes").join(mesh);
    let from = "LoadMesh(path: \"meshes/vault.obj\")";
    let at = text.find("Isomesh(").expect("the scene's isomesh");
    let end = at + text[at..].find(')').unwrap() + 1;
    assert!(text.contains(from), "the scene's shell");
    let text = format!("{}Isomesh({iso}){}", &text[..at], &text[end..]).replace(
        from,
        &format!("LoadMesh(path: {:?})", shell.to_str().unwrap()),
    );
    let path = dir.join(format!("ornament_{mesh}.ron"));
    std::fs::write(&path, text).unwrap();
    path
}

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
fn ornament_scene_stiffens_the_vault_and_the_canopy_and_does_not_depend_on_threads() {
    let dir = tempfile::tempdir().unwrap();
    let iso = "thickness: 0.03, spacing: 0.01";
    let vault = scene_on(dir.path(), "vault_coarse.obj", iso);
    let canopy = scene_on(dir.path(), "canopy_coarse.obj", iso);
    let (o1, o2, oc) = (
        dir.path().join("t1"),
        dir.path().join("t2"),
        dir.path().join("canopy"),
    );
    let runs = [
        start(&vault, &o1, 1),
        start(&vault, &o2, 2),
        start(&canopy, &oc, 1),
    ];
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
        "isomesh.stl",
        "isomesh.glb",
    ] {
        assert!(a.contains_key(f), "{f} written");
    }
    let s: serde_json::Value = serde_json::from_slice(&a["summary.json"]).unwrap();
    let bodies = &s["bodies"];
    let orn = &s["ornament"];
    eprintln!("bodies {bodies}\nornament {orn}\ntiming {}", s["timing"]);
    let num = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    assert!(num(bodies, "bodies") >= 10.0);
    assert_eq!(num(bodies, "tentacles"), num(bodies, "bodies") * 4.0);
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
    // The strips (bar and the shell it stiffens) carry the larger share of the strain energy;
    // the bars' own part of it is their part of each strip's rigidities. At this half
    // resolution a strip is 0.26 m wide, twice the full vault's, so a 15 mm bar holds only
    // about 0.76 of its strip's axial rigidity (0.88 at full size, where the bars' share is
    // above one half): here at least 0.4, and at most the strips' share.
    let (bars, strips) = (
        num(orn, "stress_share_ornament"),
        num(orn, "strip_energy_share"),
    );
    assert!(strips > 0.5, "strips hold {strips} of the strain energy");
    assert!(
        bars > 0.4 && bars <= strips,
        "bars hold {bars}, strips {strips}"
    );
    assert!(num(orn, "max_von_mises_bare") > 0.0 && num(orn, "max_von_mises_ornamented") > 0.0);
    // The isomesh: shell and bars fused into one closed manifold piece.
    let iso = &s["isomesh"];
    eprintln!("isomesh {iso}");
    assert_eq!(iso["one_closed_piece"], true, "{iso}");
    assert_eq!(num(iso, "rib_segments"), num(bodies, "network_edges"));
    // The canopy on its four corners, same scene: a clear reduction too.
    let c: serde_json::Value =
        serde_json::from_slice(&std::fs::read(oc.join("summary.json")).unwrap()).unwrap();
    let orn = &c["ornament"];
    eprintln!("canopy: bodies {}\nornament {orn}", c["bodies"]);
    // Ribs of up to half the shell's mass raise its self weight up to 1.5x; ribs that added no
    // stiffness would raise the displacement as much. A reduction of at least 1.5x needs the
    // ribs to stiffen the shell at least 1.5 x (1 + mass fraction) times: they carry load, not
    // just weight, on a shell whose stress gathers at four point supports.
    let reduction = num(orn, "displacement_reduction");
    assert!(reduction >= 1.5, "canopy displacement reduced {reduction}x");
    assert!(num(orn, "ornament_mass_fraction") <= 0.5);
}
