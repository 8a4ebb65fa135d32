//! Tests of `planes::obj_curves` (polylines of Wavefront OBJ files ([`crate::io::obj_read`]), so
//! designers can drive the planes with their own curves (exported from Rhino, Blender...)).

use deep_trails::io::obj_read::ObjError;
use glam::Vec3;
use std::path::Path;

use deep_trails::planes::obj_curves::*;

fn parse(s: &str) -> Result<Vec<Vec<Vec3>>, ObjError> {
    parse_obj_polylines(s.as_bytes(), Path::new("c.obj"))
}

#[test]
fn reads_polylines_with_relative_indices_and_comments() {
    let p = parse("# curves\no a\nv 0 0 0\nv 1 0 0 # end\nv 1 1 0\nl 1 2 3\nl -1 -3\n").unwrap();
    assert_eq!(p.len(), 2);
    assert_eq!(p[0][2], Vec3::new(1.0, 1.0, 0.0));
    assert_eq!(p[1], vec![Vec3::new(1.0, 1.0, 0.0), Vec3::ZERO]);
}

#[test]
fn errors_name_file_and_line() {
    let e = parse("v 0 0 0\nv nan 0 0\nl 1 2\n")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("c.obj:2:") && e.contains("`nan`"), "{e}");
    let e = parse("v 0 0 0\nl 1 5\n").unwrap_err().to_string();
    assert!(
        e.starts_with("c.obj:2:") && e.contains("out of range"),
        "{e}"
    );
    let e = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no polylines"), "{e}");
    let e = parse("solid cube\nfacet normal 0 0 1\n")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("c.obj:1: not an OBJ file"), "{e}");
    let e = parse_obj_polylines(b"v 0 0 0\n\xff\xfe", Path::new("c.obj"))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("c.obj:2: not an OBJ file"), "{e}");
}
