//! Polylines as Wavefront OBJ `l` elements (Rhino, Blender and MeshLab read them as curves).

use glam::Vec3;
use std::fmt::Write as _;

/// OBJ text with one `l` element per polyline (polylines with fewer than two points are skipped);
/// coordinates in metres. `groups` optionally names each polyline (`o name`).
pub fn polylines_obj<'a>(
    header: &str,
    lines: impl IntoIterator<Item = (Option<String>, &'a [Vec3])>,
) -> Vec<u8> {
    let mut s = String::new();
    for l in header.lines() {
        let _ = writeln!(s, "# {l}");
    }
    let mut next = 1usize;
    for (name, pts) in lines {
        if pts.len() < 2 {
            continue;
        }
        if let Some(n) = name {
            let _ = writeln!(s, "o {n}");
        }
        for p in pts {
            let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
        }
        s.push('l');
        for k in 0..pts.len() {
            let _ = write!(s, " {}", next + k);
        }
        s.push('\n');
        next += pts.len();
    }
    s.into_bytes()
}
