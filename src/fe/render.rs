//! PNG pictures of an FE run: the deformed shape coloured by von Mises stress
//! with a colour bar and the displacement scale factor written on the picture, and a plot of the
//! history nodes' displacement over time.
//!
//! Both take a finished [`FeResults`] so the `fe` command and the scene stage call the same
//! functions: [`deformed_png`] / [`history_png`] return PNG bytes, [`write_deformed`] /
//! [`write_history`] write them through [`crate::io::write_atomic`]. Quantities are in the units
//! of the model (SI for the decks here: m, Pa, s).

use super::output::FeResults;
use crate::io::{WriteError, write_atomic};
use crate::render::{Camera, Canvas, Colormap, LinePlot, Shading, View};
use glam::Vec3;
use std::path::Path;

/// Why a picture could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The results hold no output frame.
    #[error("the FE results hold no output frame to draw")]
    NoFrames,
    /// The model has no `*DATABASE_HISTORY_NODE` nodes.
    #[error("the FE results hold no history nodes to plot")]
    NoHistory,
    /// A displacement or stress to draw is not finite.
    #[error("refusing to draw a non-finite {0}")]
    NonFinite(&'static str),
    /// Writing the file failed.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Options of [`deformed_png`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeformedOptions {
    /// Image width in pixels (default 900).
    pub width: u32,
    /// Image height in pixels (default 650).
    pub height: u32,
    /// Viewing direction (default [`View::Iso`]).
    pub view: View,
    /// Displacement scale factor; `None` (default) picks the one that draws the largest
    /// displacement at [`AUTO_SCALE_FRACTION`] of the model's size (1 when it is already larger).
    pub scale: Option<f64>,
    /// Draw element edges when the model has at most this many elements (default 2500).
    pub max_edged_elements: usize,
    /// Top of the von Mises colour scale in Pa; `None` (default) takes the largest stress drawn,
    /// a value puts several pictures on one scale (stresses above it take the top colour).
    pub stress_max: Option<f64>,
}

impl Default for DeformedOptions {
    fn default() -> Self {
        Self {
            width: 900,
            height: 650,
            view: View::Iso,
            scale: None,
            max_edged_elements: 2500,
            stress_max: None,
        }
    }
}

/// With an automatic scale the largest displacement is drawn at this fraction of the diagonal of
/// the model's bounding box.
pub const AUTO_SCALE_FRACTION: f64 = 0.1;

const BACKGROUND: [u8; 3] = [255, 255, 255];
const INK: [u8; 3] = [20, 20, 20];
const EDGE: [u8; 3] = [40, 40, 40];
/// Width of the colour-bar band on the right in pixels.
const BAR_BAND: u32 = 130;
/// Height of the title band at the top in pixels.
const TITLE_BAND: u32 = 44;

/// Displacement scale factor: the given one, or the automatic one of [`DeformedOptions::scale`].
pub fn displacement_scale(r: &FeResults, scale: Option<f64>) -> Result<f64, RenderError> {
    if let Some(s) = scale {
        return Ok(s);
    }
    let frame = r.frames.last().ok_or(RenderError::NoFrames)?;
    let (lo, hi) = bounds(r.positions.iter().copied());
    let size = (0..3).map(|c| (hi[c] - lo[c]).powi(2)).sum::<f64>().sqrt();
    let umax = frame
        .displacement
        .iter()
        .map(|d| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt())
        .fold(0.0, f64::max);
    if !umax.is_finite() {
        return Err(RenderError::NonFinite("displacement"));
    }
    Ok(if umax > 0.0 && size > 0.0 {
        (AUTO_SCALE_FRACTION * size / umax).max(1.0)
    } else {
        1.0
    })
}

fn bounds(points: impl Iterator<Item = [f64; 3]>) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for c in 0..3 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    (lo, hi)
}

/// The deformed shape of the last frame (initial positions + scale x displacement), each
/// element filled with the larger of its top and bottom von Mises stresses on a viridis scale
/// from 0 to the largest, with a colour bar labelled in Pa and the scale factor and time in the
/// title. Orthographic projection fitted to the deformed shape (see [`crate::render::Camera`]).
pub fn deformed_png(r: &FeResults, opts: &DeformedOptions) -> Result<Vec<u8>, RenderError> {
    Ok(deformed_canvas(r, opts)?.to_png_bytes())
}

/// [`deformed_png`] as a canvas (for callers that add overlays).
pub fn deformed_canvas(r: &FeResults, opts: &DeformedOptions) -> Result<Canvas, RenderError> {
    let frame = r.frames.last().ok_or(RenderError::NoFrames)?;
    let scale = displacement_scale(r, opts.scale)?;
    if !scale.is_finite() {
        return Err(RenderError::NonFinite("displacement scale"));
    }
    let pos: Vec<[f64; 3]> = r
        .positions
        .iter()
        .zip(&frame.displacement)
        .map(|(p, d)| std::array::from_fn(|c| p[c] + scale * d[c]))
        .collect();
    if pos.iter().flatten().any(|v| !v.is_finite()) {
        return Err(RenderError::NonFinite("displacement"));
    }
    // Checked before the max, which would drop a NaN.
    if frame
        .vm_top
        .iter()
        .chain(&frame.vm_bottom)
        .any(|v| !v.is_finite())
    {
        return Err(RenderError::NonFinite("von Mises stress"));
    }
    let vm: Vec<f64> = frame
        .vm_top
        .iter()
        .zip(&frame.vm_bottom)
        .map(|(t, b)| t.max(*b))
        .collect();
    let vmax = opts
        .stress_max
        .unwrap_or_else(|| vm.iter().copied().fold(0.0, f64::max));
    let (w, h) = (
        opts.width.max(BAR_BAND + 100),
        opts.height.max(TITLE_BAND + 100),
    );
    let (lo, hi) = bounds(pos.iter().copied());
    let v3 = |p: [f64; 3]| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32);
    // Fit into the area left of the colour bar and below the title, then move the camera
    // centre so that area's centre lands there on the full canvas.
    let mut cam = Camera::fit(v3(lo), v3(hi), opts.view, w - BAR_BAND, h - TITLE_BAND);
    let shift_px = (0.5 * BAR_BAND as f32, -0.5 * TITLE_BAND as f32);
    cam.centre += (shift_px.0 * cam.right + shift_px.1 * cam.up) / cam.scale;
    cam.width = w;
    cam.height = h;
    let mut canvas = Canvas::new(w, h, BACKGROUND).with_shading(Shading::Flat);
    let colour = |v: f64| {
        let t = if vmax > 0.0 { (v / vmax).min(1.0) } else { 0.0 };
        Colormap::Viridis.rgb(t as f32)
    };
    let edges = r.connectivity.len() <= opts.max_edged_elements;
    for (e, c) in r.connectivity.iter().enumerate() {
        let q: [Vec3; 4] = std::array::from_fn(|i| v3(pos[c[i] as usize]));
        let col = colour(vm[e]);
        if c[2] == c[3] {
            canvas.triangle(&cam, [q[0], q[1], q[2]], col);
        } else {
            canvas.quad(&cam, q, col);
        }
        if edges {
            let ring = [q[0], q[1], q[2], q[3], q[0]];
            canvas.polyline(&cam, &ring, EDGE, 1.0);
        }
    }
    canvas.text(
        10,
        8,
        &format!("deformed shape at t = {:.4e} s", frame.time),
        INK,
        2,
    );
    canvas.text(
        10,
        28,
        &format!("displacement scale factor x{}", format_scale(scale)),
        INK,
        1,
    );
    let bar_x = (w - BAR_BAND + 20) as i64;
    let bar_y = TITLE_BAND as i64 + 30;
    let bar_h = (h - TITLE_BAND - 60).max(40);
    canvas.colorbar(
        bar_x,
        bar_y,
        18,
        bar_h,
        Colormap::Viridis,
        0.0,
        vmax as f32,
        "von Mises [Pa]",
    );
    Ok(canvas)
}

/// A short decimal or scientific rendering of the scale factor.
fn format_scale(s: f64) -> String {
    if (0.01..10_000.0).contains(&s) {
        let t = format!("{s:.3}");
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{s:.3e}")
    }
}

/// Options of [`history_png`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistoryOptions {
    /// Image width in pixels (default 900).
    pub width: u32,
    /// Image height in pixels (default 500).
    pub height: u32,
    /// Components whose largest magnitude is below this fraction of the largest displacement of
    /// any history node are left out (default 1e-3), so that a plot of a sagging canopy is not
    /// crowded by round-off in the lateral components.
    pub min_fraction: f64,
}

impl Default for HistoryOptions {
    fn default() -> Self {
        Self {
            width: 900,
            height: 500,
            min_fraction: 1e-3,
        }
    }
}

/// Displacement components of every history node against time (`nodout` rows), one curve per
/// node and component ("node 21 uz"), in m over s.
pub fn history_plot(r: &FeResults, opts: &HistoryOptions) -> Result<LinePlot, RenderError> {
    let mut ids: Vec<u32> = r.nodout.iter().map(|row| row.1).collect();
    ids.sort_unstable();
    ids.dedup();
    if ids.is_empty() {
        return Err(RenderError::NoHistory);
    }
    if r.nodout
        .iter()
        .any(|row| !row.0.is_finite() || row.2.iter().any(|v| !v.is_finite()))
    {
        return Err(RenderError::NonFinite("history displacement"));
    }
    let peak = |id: u32, c: usize| {
        r.nodout
            .iter()
            .filter(|row| row.1 == id)
            .map(|row| row.2[c].abs())
            .fold(0.0, f64::max)
    };
    let overall = ids
        .iter()
        .flat_map(|&id| (0..3).map(move |c| (id, c)))
        .map(|(id, c)| peak(id, c))
        .fold(0.0, f64::max);
    let mut plot = LinePlot::new("history nodes: displacement")
        .x_label("time [s]")
        .y_label("displacement [m]")
        .size(opts.width, opts.height);
    for &id in &ids {
        for (c, name) in ["ux", "uy", "uz"].iter().enumerate() {
            let p = peak(id, c);
            if overall > 0.0 && p < opts.min_fraction * overall {
                continue;
            }
            let points = r
                .nodout
                .iter()
                .filter(|row| row.1 == id)
                .map(|row| (row.0, row.2[c]))
                .collect();
            plot.add_series(&format!("node {id} {name}"), points);
        }
    }
    Ok(plot)
}

/// [`history_plot`] rendered to PNG bytes.
pub fn history_png(r: &FeResults, opts: &HistoryOptions) -> Result<Vec<u8>, RenderError> {
    Ok(history_plot(r, opts)?.render().to_png_bytes())
}

/// Write [`deformed_png`] to `path` atomically.
pub fn write_deformed(
    r: &FeResults,
    path: &Path,
    opts: &DeformedOptions,
) -> Result<(), RenderError> {
    let png = deformed_png(r, opts)?;
    write_atomic(path, &png)?;
    Ok(())
}

/// Write [`history_png`] to `path` atomically.
pub fn write_history(r: &FeResults, path: &Path, opts: &HistoryOptions) -> Result<(), RenderError> {
    let png = history_png(r, opts)?;
    write_atomic(path, &png)?;
    Ok(())
}
