//! `.glb` output: the header, chunk layout and JSON are parsed back and checked against the
//! glTF 2.0 specification (sec. 4.4 GLB layout, 3.6.2 accessor min/max, 4-byte alignment)
//! and against the mesh (counts, bounds, unit normals); the `mesh` command writes it with a
//! quality PNG.

use crate::support::samples;
use deep_trails::io::glb::{CHUNK_BIN, CHUNK_JSON, MAGIC, encode_glb};
use deep_trails::io::ply::{PlyFormat, write_point_cloud_ply};
use deep_trails::mesh::PolyMesh;
use glam::DVec3;

fn word(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}

/// Parsed GLB: the JSON document and the BIN chunk, after checking the container layout.
fn parse(glb: &[u8]) -> (serde_json::Value, Vec<u8>) {
    assert_eq!(word(glb, 0), MAGIC, "magic");
    assert_eq!(word(glb, 4), 2, "version");
    assert_eq!(word(glb, 8) as usize, glb.len(), "total length");
    let jlen = word(glb, 12) as usize;
    assert_eq!(word(glb, 16), CHUNK_JSON);
    assert_eq!(jlen % 4, 0, "JSON chunk padded to 4 bytes");
    let json: serde_json::Value = serde_json::from_slice(&glb[20..20 + jlen]).unwrap();
    let b0 = 20 + jlen;
    let blen = word(glb, b0) as usize;
    assert_eq!(word(glb, b0 + 4), CHUNK_BIN);
    assert_eq!(blen % 4, 0, "BIN chunk padded to 4 bytes");
    assert_eq!(b0 + 8 + blen, glb.len(), "no bytes after the BIN chunk");
    (json, glb[b0 + 8..b0 + 8 + blen].to_vec())
}

fn floats(bin: &[u8], view: &serde_json::Value) -> Vec<f32> {
    let off = view["byteOffset"].as_u64().unwrap() as usize;
    let len = view["byteLength"].as_u64().unwrap() as usize;
    bin[off..off + len]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

#[test]
fn glb_of_a_mixed_mesh_has_consistent_counts_bounds_and_alignment() {
    // a unit cube's six faces as quads, one split into two triangles: 12 triangles in all
    let positions: Vec<DVec3> = (0..8)
        .map(|i| {
            DVec3::new(
                (i & 1) as f64,
                ((i >> 1) & 1) as f64,
                ((i >> 2) & 1) as f64 * 2.0,
            )
        })
        .collect();
    let mesh = PolyMesh {
        positions,
        triangles: vec![[0, 2, 3], [0, 3, 1]],
        quads: vec![
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ],
    };
    let (json, bin) = parse(&encode_glb(&mesh).unwrap());
    assert_eq!(json["asset"]["version"], "2.0");
    let prim = &json["meshes"][0]["primitives"][0];
    assert_eq!(prim["mode"], 4, "triangles");
    let acc = &json["accessors"];
    let pos = &acc[prim["attributes"]["POSITION"].as_u64().unwrap() as usize];
    let nrm = &acc[prim["attributes"]["NORMAL"].as_u64().unwrap() as usize];
    let idx = &acc[prim["indices"].as_u64().unwrap() as usize];
    assert_eq!(pos["count"], 8);
    assert_eq!(nrm["count"], 8);
    // 2 triangles + 5 quads x 2 = 12 triangles
    assert_eq!(idx["count"], 36);
    assert_eq!(idx["componentType"], 5125);
    // bounds of the cube [0,1] x [0,1] x [0,2], stored +Y-up as (x, z, -y)
    assert_eq!(pos["min"], serde_json::json!([0.0, 0.0, -1.0]));
    assert_eq!(pos["max"], serde_json::json!([1.0, 2.0, 0.0]));
    let views = json["bufferViews"].as_array().unwrap();
    let mut end = 0;
    for v in views {
        let off = v["byteOffset"].as_u64().unwrap();
        assert_eq!(off % 4, 0, "buffer view offset aligned to 4 bytes");
        end = end.max(off + v["byteLength"].as_u64().unwrap());
    }
    assert!(end as usize <= bin.len());
    assert_eq!(
        json["buffers"][0]["byteLength"].as_u64().unwrap() as usize,
        bin.len()
    );
    // positions read back equal the mesh rotated to +Y up; normals are unit length and
    // point outwards
    let p = floats(&bin, &views[pos["bufferView"].as_u64().unwrap() as usize]);
    for (k, v) in mesh.positions.iter().enumerate() {
        let up = [v.x, v.z, -v.y];
        for c in 0..3 {
            assert_eq!(p[3 * k + c], up[c] as f32);
        }
    }
    let n = floats(&bin, &views[nrm["bufferView"].as_u64().unwrap() as usize]);
    let centre = DVec3::new(0.5, 1.0, -0.5);
    for (k, v) in mesh
        .positions
        .iter()
        .map(|v| DVec3::new(v.x, v.z, -v.y))
        .enumerate()
    {
        let nv = DVec3::new(n[3 * k] as f64, n[3 * k + 1] as f64, n[3 * k + 2] as f64);
        assert!(
            (nv.length() - 1.0).abs() < 1e-6,
            "normal {k} length {}",
            nv.length()
        );
        assert!(nv.dot(v - centre) > 0.0, "normal {k} points inwards");
    }
    // every index addresses a vertex
    let iv = &views[idx["bufferView"].as_u64().unwrap() as usize];
    let off = iv["byteOffset"].as_u64().unwrap() as usize;
    for k in 0..36 {
        assert!(word(&bin, off + 4 * k) < 8);
    }
}

#[test]
fn glb_refuses_nan() {
    let mesh = PolyMesh {
        positions: vec![DVec3::ZERO, DVec3::X, DVec3::new(f64::NAN, 0.0, 0.0)],
        triangles: vec![[0, 1, 2]],
        quads: vec![],
    };
    assert!(encode_glb(&mesh).is_err());
}

#[test]
fn mesh_command_writes_glb_and_quality_png() {
    let dir = tempfile::tempdir().unwrap();
    let c = samples::sphere(2000, 1.0);
    let cloud = dir.path().join("s.ply");
    write_point_cloud_ply(&cloud, &c.points, &c.normals, PlyFormat::Binary).unwrap();
    let out = dir.path().join("m.glb");
    let png = dir.path().join("q.png");
    let rep = dir.path().join("r.json");
    let arg = |p: &std::path::Path| p.to_str().unwrap().to_string();
    let (cloud, out, png, rep) = (arg(&cloud), arg(&out), arg(&png), arg(&rep));
    let args = [
        "mesh", &cloud, "--quads", "--out", &out, "--png", &png, "--report", &rep,
    ];
    crate::support::cli::expect_ok(dir.path(), &args);
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&rep).unwrap()).unwrap();
    let (json, _) = parse(&std::fs::read(&out).unwrap());
    let prim = &json["meshes"][0]["primitives"][0];
    let acc = &json["accessors"];
    // quads are written as two triangles each
    let quads = r["quads"].as_u64().unwrap();
    let tris = r["triangles"].as_u64().unwrap();
    assert_eq!(
        acc[prim["indices"].as_u64().unwrap() as usize]["count"]
            .as_u64()
            .unwrap(),
        3 * (tris + 2 * quads)
    );
    assert_eq!(
        acc[0]["count"].as_u64().unwrap(),
        r["vertices"].as_u64().unwrap()
    );
    // the unit sphere's bounds, within the chord sag of the mesh (1 %)
    for k in 0..3 {
        let lo = acc[0]["min"][k].as_f64().unwrap();
        let hi = acc[0]["max"][k].as_f64().unwrap();
        assert!(
            (lo + 1.0).abs() < 0.01 && (hi - 1.0).abs() < 0.01,
            "axis {k}: {lo} {hi}"
        );
    }
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn glb_is_y_up_a_flat_square_at_z_1_comes_back_at_y_1_facing_up() {
    // the unit square at height z = 1, counter-clockwise seen from +Z: it faces up (+Z in the
    // engine), so in glTF (+Y up, glTF 2.0 sec. 3.4) it must lie at y = 1 and face +Y
    let mesh = PolyMesh {
        positions: vec![
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
        ],
        triangles: vec![],
        quads: vec![[0, 1, 2, 3]],
    };
    let (json, bin) = parse(&encode_glb(&mesh).unwrap());
    let prim = &json["meshes"][0]["primitives"][0];
    let acc = &json["accessors"];
    let views = json["bufferViews"].as_array().unwrap();
    let view_of = |a: &str| {
        let i = prim["attributes"][a].as_u64().unwrap() as usize;
        &views[acc[i]["bufferView"].as_u64().unwrap() as usize]
    };
    let p = floats(&bin, view_of("POSITION"));
    let n = floats(&bin, view_of("NORMAL"));
    assert_eq!(p.len(), 12);
    for k in 0..4 {
        assert_eq!(p[3 * k + 1], 1.0, "vertex {k}: y = engine z");
        // engine y in [0, 1] is stored as -y in [-1, 0]
        assert_eq!(p[3 * k + 2], -(mesh.positions[k].y as f32));
        assert_eq!(p[3 * k], mesh.positions[k].x as f32);
        let nv = [n[3 * k], n[3 * k + 1], n[3 * k + 2]];
        assert!(
            nv[0].abs() < 1e-6 && (nv[1] - 1.0).abs() < 1e-6 && nv[2].abs() < 1e-6,
            "normal {k} = {nv:?}, expected +Y"
        );
    }
    // winding: every stored triangle, counter-clockwise by the glTF convention (sec. 3.7.2.1),
    // faces +Y too
    let iv = &views[acc[prim["indices"].as_u64().unwrap() as usize]["bufferView"]
        .as_u64()
        .unwrap() as usize];
    let off = iv["byteOffset"].as_u64().unwrap() as usize;
    let at = |v: u32| {
        let v = v as usize;
        DVec3::new(p[3 * v] as f64, p[3 * v + 1] as f64, p[3 * v + 2] as f64)
    };
    for t in 0..2 {
        let [a, b, c] = [0, 1, 2].map(|j| at(word(&bin, off + 4 * (3 * t + j))));
        let face = (b - a).cross(c - a);
        assert!(
            (face.normalize() - DVec3::Y).length() < 1e-9,
            "triangle {t} faces {face}"
        );
    }
}
