//! The 3D picture of the trails: on a field holding one straight Gaussian tube
//! (attractant exp(-d^2 / (2 s^2)) at distance d from its axis), the surface at level c is one
//! closed piece of radius s sqrt(2 ln(1 / c)), and its picture shows the shaded surface.

use deep_trails::field::{Boundary, VoxelField};
use deep_trails::mesh::metrics::topology;
use deep_trails::trails::picture::{BACKGROUND, TrailsPicture, trails_canvas, trails_surface};
use glam::Vec3;

const VOXEL: f32 = 0.05;
/// Tube width s [m].
const SIGMA: f64 = 0.1;
/// The cut level, as a fraction of the tube's peak.
const LEVEL: f32 = 0.3;

/// A 48 x 24 x 24 field with the tube along X through y = z = 0.6 m (the box centre).
fn tube_field() -> VoxelField {
    let dims = [48, 24, 24];
    let mut f = VoxelField::new(dims, VOXEL, Vec3::ZERO, Boundary::Closed);
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                let y = (j as f64 + 0.5) * VOXEL as f64 - 0.6;
                let z = (k as f64 + 0.5) * VOXEL as f64 - 0.6;
                let v = (-(y * y + z * z) / (2.0 * SIGMA * SIGMA)).exp();
                let idx = f.index(i, j, k);
                f.values_mut()[idx] = v as f32;
            }
        }
    }
    f
}

#[test]
fn straight_trail_is_one_closed_tube_of_the_expected_radius() {
    let field = tube_field();
    let surface = trails_surface(&field, LEVEL);
    let t = topology(&surface);
    assert!(t.watertight(), "{t:?}");
    assert_eq!(t.nonmanifold_vertices, 0, "{t:?}");
    assert_eq!(t.misoriented_edges, 0, "{t:?}");
    assert_eq!(t.components, 1, "{t:?}");
    // the tube reaches both X faces and closes on the padding: a sphere topologically
    assert_eq!(t.euler, 2, "{t:?}");
    let expected = SIGMA * (2.0 * (1.0 / LEVEL as f64).ln()).sqrt();
    // away from the closed ends, every vertex lies on the tube
    let radii: Vec<f64> = surface
        .positions
        .iter()
        .filter(|p| p.x > 0.3 && p.x < 2.1)
        .map(|p| ((p.y - 0.6).powi(2) + (p.z - 0.6).powi(2)).sqrt())
        .collect();
    assert!(radii.len() > 100);
    let mean = radii.iter().sum::<f64>() / radii.len() as f64;
    let worst = radii
        .iter()
        .map(|r| (r - expected).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "tube radius: expected {expected:.4} m, mean {mean:.4} m (ratio {:.4}), worst deviation {:.3} voxels",
        mean / expected,
        worst / VOXEL as f64
    );
    // 3.1 voxels of radius: the mean within 3 %, every vertex within 0.3 voxel
    assert!((mean / expected - 1.0).abs() < 0.03, "mean radius {mean}");
    assert!(worst < 0.3 * VOXEL as f64, "worst deviation {worst}");
}

/// Pixels of the surface: coloured (viridis is never grey), unlike the background, the grey
/// box and the black title.
fn surface_pixels(canvas: &deep_trails::render::Canvas) -> Vec<[u8; 3]> {
    let mut out = Vec::new();
    for y in 0..canvas.height() {
        for x in 0..canvas.width() {
            let p = canvas.pixel(x, y);
            if !(p[0] == p[1] && p[1] == p[2]) {
                assert!(
                    canvas.depth_at(x, y).is_finite(),
                    "coloured pixel off the surface"
                );
                out.push(p);
            }
        }
    }
    out
}

#[test]
fn picture_shows_the_shaded_surface() {
    let field = tube_field();
    let surface = trails_surface(&field, LEVEL);
    let pic = TrailsPicture {
        width: 320,
        height: 240,
        ..TrailsPicture::default()
    };
    let canvas = trails_canvas(&surface, &field, &[], &pic);
    // to look at it: DEEP_TRAILS_PICTURES=/some/dir cargo test --test suite trails_picture
    if let Ok(dir) = std::env::var("DEEP_TRAILS_PICTURES") {
        canvas
            .save_png(&std::path::Path::new(&dir).join("trails_tube.png"))
            .unwrap();
    }
    assert_eq!(canvas.pixel(0, pic.height - 1), BACKGROUND);
    let drawn = surface_pixels(&canvas);
    let shades: std::collections::BTreeSet<[u8; 3]> = drawn.iter().copied().collect();
    let share = drawn.len() as f64 / (pic.width * pic.height) as f64;
    eprintln!(
        "tube covers {:.1} % of the picture in {} colours",
        100.0 * share,
        shades.len()
    );
    assert!(share > 0.05, "surface covers {share}");
    // Lambert shading: a round tube takes many shades of its colours
    assert!(shades.len() > 20, "{} colours", shades.len());
    // a cut above the peak has no surface: nothing coloured
    let empty = trails_canvas(&trails_surface(&field, 2.0), &field, &[], &pic);
    assert!(surface_pixels(&empty).is_empty());
}
