//! Tests of `io::ply` (pLY (Stanford polygon format, Turk 1994) reading and writing).

use glam::DVec3;
use std::path::Path;

use deep_trails::io::ply::*;

#[test]
fn binary_and_ascii_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let pts = vec![DVec3::new(1.0, 2.0, 3.0), DVec3::new(-1.5, 0.25, 8.0)];
    let nrm = vec![DVec3::X, DVec3::Z];
    for fmt in [PlyFormat::Binary, PlyFormat::Ascii] {
        let p = dir.path().join(format!("c{fmt:?}.ply"));
        write_point_cloud_ply(&p, &pts, &nrm, fmt).unwrap();
        let d = read_ply(&p).unwrap();
        assert_eq!(d.points, pts);
        assert_eq!(d.normals, nrm);
    }
}

#[test]
fn ascii_error_names_line_and_field() {
    let src = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 abc 2\n";
    let e = parse_ply(Path::new("c.ply"), src).unwrap_err().to_string();
    assert!(e.contains("c.ply:9:2"), "{e}");
}

#[test]
fn big_endian_doubles_read() {
    let mut src = b"ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double z\nend_header\n".to_vec();
    for v in [1.0f64, -2.0, 0.5] {
        src.extend_from_slice(&v.to_be_bytes());
    }
    let d = parse_ply(Path::new("b.ply"), &src).unwrap();
    assert_eq!(d.points, vec![DVec3::new(1.0, -2.0, 0.5)]);
    assert!(d.normals.is_empty());
}

#[test]
fn truncated_binary_is_an_error() {
    let src = b"ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0";
    let e = parse_ply(Path::new("t.ply"), src).unwrap_err().to_string();
    // refused from the header, before reading: 2 vertices of 12 bytes need 24
    assert!(e.contains("claims 2 `vertex` entries"), "{e}");
    assert!(e.contains("4 bytes after the header"), "{e}");
}

/// PCL names the normal components `normal_x normal_y normal_z`; they read as normals, in the
/// file's order of properties (here with curvature between them and the position).
#[test]
fn pcl_normal_names_read_as_normals() {
    let src = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty float curvature\nproperty float normal_x\nproperty float normal_y\nproperty float normal_z\nend_header\n0 0 0 0.1 0 0 1\n1 2 3 0.2 0 1 0\n";
    let d = parse_ply(Path::new("pcl.ply"), src).unwrap();
    assert_eq!(d.points, vec![DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0)]);
    assert_eq!(d.normals, vec![DVec3::Z, DVec3::Y]);
}
