//! Tests of `mesh::render` (pNG picture of a mesh coloured by element quality, for reports and
//! scene outputs).

use deep_trails::mesh::PolyMesh;
use deep_trails::mesh::quality::{QualityThresholds, element_quality};
use deep_trails::render::View;

use deep_trails::mesh::render::*;
use glam::DVec3;

#[test]
fn square_has_ratio_from_its_worst_measure() {
    let t = QualityThresholds::default();
    // unit square: aspect 1 -> 1/5, angles 90 -> 45/90 and 90/135, Jacobian 1 -> 0.6
    let sq = [DVec3::ZERO, DVec3::X, DVec3::X + DVec3::Y, DVec3::Y];
    let r = worst_ratio(&element_quality(&sq), &t, true);
    assert!((r - 90.0 / 135.0).abs() < 1e-12, "{r}");
    // a 6:1 rectangle fails on aspect: 6 / 5
    let long = [
        DVec3::ZERO,
        DVec3::X * 6.0,
        DVec3::X * 6.0 + DVec3::Y,
        DVec3::Y,
    ];
    let r = worst_ratio(&element_quality(&long), &t, true);
    assert!((r - 1.2).abs() < 1e-12, "{r}");
}

#[test]
fn picture_is_a_png_of_the_requested_size() {
    let mesh = PolyMesh {
        positions: vec![DVec3::ZERO, DVec3::X, DVec3::X + DVec3::Y, DVec3::Y],
        triangles: vec![],
        quads: vec![[0, 1, 2, 3]],
    };
    let pic = QualityPicture {
        width: 200,
        height: 150,
        view: View::Top,
    };
    let png = quality_png(&mesh, &QualityThresholds::default(), &pic);
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // IHDR width and height (big-endian) at bytes 16..24
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 200);
    assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 150);
}
