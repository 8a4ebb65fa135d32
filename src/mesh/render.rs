//! PNG picture of a mesh coloured by element quality, for reports and scene outputs.
//!
//! Each element is coloured by its *worst threshold ratio*: for every quality measure the value
//! divided by its limit, oriented so that larger is worse (aspect / limit, warpage / limit,
//! skew / limit, taper / limit, Jacobian limit / Jacobian, minimum-angle limit / smallest angle,
//! largest angle / maximum-angle limit), and the largest of these. An element meets every
//! threshold exactly when its ratio is <= 1 (the same test as
//! [`super::quality::ElementQuality::passes`]). The colour scale runs from 0 to
//! [`RATIO_SCALE_MAX`]; larger ratios (and inverted elements) take the top colour.

use super::PolyMesh;
use super::quality::{ElementQuality, QualityThresholds, element_quality};
use crate::render::{Camera, Canvas, Colormap, Shading, View};
use glam::Vec3;

/// Top of the colour scale of the worst threshold ratio.
pub const RATIO_SCALE_MAX: f64 = 2.0;
/// Ratio given to an inverted or degenerate element (Jacobian <= 0, zero angle).
const INVALID_RATIO: f64 = 1e3;

/// Picture settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualityPicture {
    /// Image width (pixels, default 1000).
    pub width: u32,
    /// Image height (pixels, default 800).
    pub height: u32,
    /// Viewing direction (default [`View::Iso`]).
    pub view: View,
}

impl Default for QualityPicture {
    fn default() -> Self {
        Self {
            width: 1000,
            height: 800,
            view: View::Iso,
        }
    }
}

/// Worst threshold ratio of one element (see the module doc); `quad` selects the angle limits.
pub fn worst_ratio(q: &ElementQuality, t: &QualityThresholds, quad: bool) -> f64 {
    let (amin, amax) = if quad {
        (t.quad_min_angle_deg, t.quad_max_angle_deg)
    } else {
        (t.tria_min_angle_deg, t.tria_max_angle_deg)
    };
    let inverse = |limit: f64, value: f64| {
        if value > 0.0 {
            limit / value
        } else {
            INVALID_RATIO
        }
    };
    let ratios = [
        q.aspect / t.aspect,
        q.warpage_deg / t.warpage_deg,
        q.skew_deg / t.skew_deg,
        q.taper / t.taper,
        inverse(t.jacobian, q.jacobian),
        inverse(amin, q.min_angle_deg),
        q.max_angle_deg / amax,
    ];
    // NaN (a degenerate element) counts as invalid
    ratios
        .iter()
        .map(|&r| if r.is_nan() { INVALID_RATIO } else { r })
        .fold(0.0, f64::max)
}

/// Render `mesh` with every face coloured by its worst threshold ratio (viridis, 0 to
/// RATIO_SCALE_MAX, Lambert-shaded), a colour bar naming the measure, and a title with the
/// share of elements within all thresholds. Returns the PNG bytes.
pub fn quality_png(mesh: &PolyMesh, t: &QualityThresholds, pic: &QualityPicture) -> Vec<u8> {
    let (width, height) = (pic.width.max(64), pic.height.max(64));
    let mut canvas = Canvas::new(width, height, [255, 255, 255]).with_shading(Shading::LAMBERT);
    let (lo, hi) = mesh.positions.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(p.as_vec3()), hi.max(p.as_vec3())),
    );
    let (lo, hi) = if mesh.positions.is_empty() {
        (Vec3::ZERO, Vec3::ZERO)
    } else {
        (lo, hi)
    };
    // leave room for the title above and the colour bar below the mesh
    let band = (height / 6) as f32;
    let cam = Camera::fit_with_margin(lo, hi, pic.view, width, height, band);
    let mut within = 0usize;
    let total = mesh.face_count();
    for face in mesh.faces() {
        let p: Vec<glam::DVec3> = face.iter().map(|&v| mesh.positions[v as usize]).collect();
        let q = element_quality(&p);
        let ratio = worst_ratio(&q, t, face.len() == 4);
        if ratio <= 1.0 {
            within += 1;
        }
        let colour = Colormap::Viridis.rgb((ratio / RATIO_SCALE_MAX).clamp(0.0, 1.0) as f32);
        let v: Vec<Vec3> = p.iter().map(|p| p.as_vec3()).collect();
        canvas.polygon(&cam, &v, colour);
    }
    let share = if total > 0 {
        100.0 * within as f64 / total as f64
    } else {
        0.0
    };
    canvas.text_centred(
        i64::from(width / 2),
        12,
        &format!(
            "element quality: {within} of {total} elements ({share:.1} %) within all thresholds"
        ),
        [0, 0, 0],
        2,
    );
    let bar_w = width / 2;
    canvas.colorbar(
        i64::from(width / 4),
        i64::from(height) - 40,
        bar_w,
        14,
        Colormap::Viridis,
        0.0,
        RATIO_SCALE_MAX as f32,
        "worst threshold ratio (value / limit, > 1 fails)",
    );
    canvas.to_png_bytes()
}
