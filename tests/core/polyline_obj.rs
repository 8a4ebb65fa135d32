//! Tests of `io::polyline_obj` (polylines as Wavefront OBJ `l` elements (Rhino, Blender and MeshLab
//! read them as curves)).

use glam::Vec3;

use deep_trails::io::polyline_obj::*;

#[test]
fn indices_are_one_based_and_continue() {
    let a = [Vec3::ZERO, Vec3::X];
    let b = [Vec3::Y, Vec3::Z, Vec3::ONE];
    let c = [Vec3::ONE];
    let text = String::from_utf8(polylines_obj(
        "t",
        [(None, &a[..]), (None, &c[..]), (Some("b".into()), &b[..])],
    ))
    .unwrap();
    let ls: Vec<&str> = text.lines().filter(|l| l.starts_with('l')).collect();
    assert_eq!(ls, ["l 1 2", "l 3 4 5"]);
    assert_eq!(text.lines().filter(|l| l.starts_with("v ")).count(), 5);
}
