//! The PLY reader's fixed-size fast path (binary vertex entries decoded straight from the
//! bytes) against the values written, with extra and mixed-type properties, both byte orders,
//! a face element after the vertices, and non-finite values refused by name.

use deep_trails::io::ply::parse_ply;
use glam::DVec3;
use std::path::Path;

/// A binary PLY of `points` with properties `x` (double), an extra `uchar`, `y` `z` (float),
/// `nx ny nz` (double) and a trailing `int`, then one triangle.
fn mixed(points: &[(DVec3, DVec3)], big: bool) -> Vec<u8> {
    let order = if big { "big" } else { "little" };
    let mut b = format!(
        "ply\nformat binary_{order}_endian 1.0\nelement vertex {}\nproperty double x\nproperty uchar flag\nproperty float y\nproperty float z\nproperty double nx\nproperty double ny\nproperty double nz\nproperty int id\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
        points.len()
    )
    .into_bytes();
    macro_rules! put {
        ($v:expr) => {
            if big {
                b.extend_from_slice(&$v.to_be_bytes())
            } else {
                b.extend_from_slice(&$v.to_le_bytes())
            }
        };
    }
    for (i, (p, n)) in points.iter().enumerate() {
        put!(p.x);
        b.push(7);
        put!(p.y as f32);
        put!(p.z as f32);
        put!(n.x);
        put!(n.y);
        put!(n.z);
        put!(i as i32);
    }
    b.push(3);
    for v in [0i32, 1, 2] {
        put!(v);
    }
    b
}

#[test]
fn binary_vertices_with_mixed_properties_read_exactly_in_both_byte_orders() {
    let points: Vec<(DVec3, DVec3)> = (0..50)
        .map(|i| {
            let t = i as f64 * 0.37;
            // y and z are floats in the file: choose values a float holds exactly
            let p = DVec3::new(t.sin(), (i as f32 * 0.25) as f64, -(i as f64) * 0.5);
            (p, DVec3::new(t.cos(), -t.sin(), 0.125))
        })
        .collect();
    for big in [false, true] {
        let d = parse_ply(Path::new("m.ply"), &mixed(&points, big)).unwrap();
        assert_eq!(d.points, points.iter().map(|p| p.0).collect::<Vec<_>>());
        assert_eq!(d.normals, points.iter().map(|p| p.1).collect::<Vec<_>>());
        assert_eq!(d.faces, vec![vec![0, 1, 2]]);
    }
}

#[test]
fn binary_non_finite_values_are_refused_by_vertex_and_property() {
    let mut points = vec![(DVec3::ONE, DVec3::Z); 4];
    points[2].1.y = f64::NAN;
    let e = parse_ply(Path::new("n.ply"), &mixed(&points, false))
        .unwrap_err()
        .to_string();
    assert!(e.contains("n.ply:14"), "{e}");
    assert!(e.contains("vertex 2 has a non-finite `ny`"), "{e}");
    points[2].1.y = 0.0;
    points[3].0.x = f64::INFINITY;
    let e = parse_ply(Path::new("n.ply"), &mixed(&points, false))
        .unwrap_err()
        .to_string();
    assert!(e.contains("vertex 3 has a non-finite `x`"), "{e}");
}
