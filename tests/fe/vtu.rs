//! `.vtu` frames: VTK XML UnstructuredGrid with base64 appended binary data (VTK File
//! Formats, XML "appended" arrays: a UInt64 byte count, then the values, little endian).
//! A frame is parsed back: array sizes, the points equal the model's reference coordinates
//! (not the deformed ones), and `displacement` equals the frame's, so ParaView's "Warp By
//! Vector" draws the deformed shape once.

use crate::support::fe_models::*;
use base64::Engine;
use deep_trails::fe::solver::run_model;

/// `(attributes of each DataArray, its decoded bytes)` of one `.vtu` text.
fn arrays(vtu: &str) -> Vec<(String, Vec<u8>)> {
    let start = vtu
        .find("<AppendedData encoding=\"base64\">")
        .expect("appended block");
    let data = &vtu[start..];
    let data = &data[data.find('_').unwrap() + 1..data.find("\n</AppendedData>").unwrap()];
    let b64 = base64::engine::general_purpose::STANDARD;
    let mut out = Vec::new();
    for el in vtu[..start].split("<DataArray ").skip(1) {
        let el = &el[..el.find("/>").expect("self-closing DataArray")];
        assert!(el.contains("format=\"appended\""), "{el}");
        let at = el.find("offset=\"").unwrap() + 8;
        let off: usize = el[at..at + el[at..].find('"').unwrap()].parse().unwrap();
        // the first 12 characters hold the 8-byte count (and one byte more)
        let head = b64.decode(&data[off..off + 12]).unwrap();
        let len = u64::from_le_bytes(head[..8].try_into().unwrap()) as usize;
        let chars = 4 * (8 + len).div_ceil(3);
        let block = b64.decode(&data[off..off + chars]).unwrap();
        assert_eq!(block.len(), 8 + len);
        out.push((el.to_string(), block[8..].to_vec()));
    }
    out
}

fn f64s(b: &[u8]) -> Vec<f64> {
    b.chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

#[test]
fn a_vtu_frame_reads_back_reference_points_and_the_displacement() {
    let (nx, ny) = (6, 2);
    let mut m = cantilever(nx, ny, 0.0);
    m.control.end_time = 2e-3;
    m.control.output_dt = 1e-3;
    let r = run_model(&m).unwrap();
    let files = r.files("fe").unwrap();
    let (name, bytes) = files.iter().rfind(|(n, _)| n.ends_with(".vtu")).unwrap();
    let vtu = std::str::from_utf8(bytes).expect("base64 keeps the file text");
    let nodes = (nx + 1) * (ny + 1);
    let cells = nx * ny;
    assert!(
        vtu.contains(&format!(
            "NumberOfPoints=\"{nodes}\" NumberOfCells=\"{cells}\""
        )),
        "{name}"
    );
    let a = arrays(vtu);
    let get = |key: &str| {
        &a.iter()
            .find(|(el, _)| el.contains(key))
            .unwrap_or_else(|| panic!("{key}"))
            .1
    };
    // Points: the first array, reference coordinates of the model's nodes, in result order
    let points = f64s(&a[0].1);
    assert!(a[0].0.contains("NumberOfComponents=\"3\"") && a[0].0.contains("Float64"));
    assert_eq!(points.len(), 3 * nodes);
    let x_of = |id: u32| m.nodes.iter().find(|n| n.id == id).unwrap().x;
    for (k, &id) in r.node_ids.iter().enumerate() {
        assert_eq!(&points[3 * k..3 * k + 3], &x_of(id), "node {id}");
    }
    // Cells: quads (VTK_QUAD = 9), four indices each, offsets 4, 8, ...
    let conn = get("Name=\"connectivity\"");
    assert_eq!(conn.len(), 8 * 4 * cells);
    let offsets = get("Name=\"offsets\"");
    let last = i64::from_le_bytes(offsets[offsets.len() - 8..].try_into().unwrap());
    assert_eq!(last, 4 * cells as i64);
    assert_eq!(get("Name=\"types\""), &vec![9u8; cells]);
    // displacement: the frame's, exactly (binary f64); the free tip has sagged (z < 0)
    let frame = r.frames.last().unwrap();
    let disp = f64s(get("Name=\"displacement\""));
    assert_eq!(disp.len(), 3 * nodes);
    for (k, d) in frame.displacement.iter().enumerate() {
        assert_eq!(&disp[3 * k..3 * k + 3], d);
    }
    // gravity has moved the free tip (after 2 ms of free fall at most 0.5 g t^2 = 20 um);
    // the clamped root has not moved
    let at = |x: f64| r.node_ids.iter().position(|&id| x_of(id)[0] == x).unwrap();
    let tip = at(0.5);
    let uz = disp[3 * tip + 2].abs();
    assert!(uz > 1e-8 && uz < 2.5e-5, "tip |uz| = {uz}");
    let root = at(0.0);
    assert_eq!(&disp[3 * root..3 * root + 3], &[0.0; 3]);
    for key in ["von_mises_top", "von_mises_bottom", "plastic_strain"] {
        assert_eq!(get(&format!("Name=\"{key}\"")).len(), 8 * cells, "{key}");
    }
    assert_eq!(get("Name=\"eroded\"").len(), cells);
}
