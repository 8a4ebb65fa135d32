//! Pictures of 2D scalar arrays (voxel-field slices and projections) and maximum-intensity
//! projections of 3D voxel fields.
//!
//! Image orientation of [`max_intensity_projection`] (`nx, ny, nz = dims`, voxel index
//! `x + nx * (y + ny * z)`), chosen so each projection reads like the matching [`super::View`]
//! with the second screen axis pointing up:
//!
//! | axis | looks along | image width x height | column | row (top = 0) |
//! |---|---|---|---|---|
//! | 0 | X | `ny` x `nz` | `y` | `nz - 1 - z` |
//! | 1 | Y | `nx` x `nz` | `x` | `nz - 1 - z` |
//! | 2 | Z | `nx` x `ny` | `x` | `ny - 1 - y` |
//!
//! Output arrays are row-major: pixel `(column, row)` is at `column + width * row`.

use std::path::Path;

use super::colormap::Colormap;
use super::font;
use super::overlay::Marker;
use super::raster::Canvas;
use crate::io::WriteError;

/// Errors building a heat map or projection.
#[derive(Debug, thiserror::Error)]
pub enum HeatmapError {
    /// The data length does not match the stated shape.
    #[error("heat map data has {len} values but the shape {shape} needs {expected}")]
    Shape {
        /// Number of values given.
        len: usize,
        /// The shape as written, e.g. "64 x 32" or "[4, 5, 6]".
        shape: String,
        /// Number of values the shape needs.
        expected: usize,
    },
    /// A dimension is zero.
    #[error("heat map shape {shape} has a zero dimension")]
    Empty {
        /// The shape as written.
        shape: String,
    },
    /// The projection axis is not 0, 1 or 2.
    #[error("projection axis must be 0 (X), 1 (Y) or 2 (Z), got {0}")]
    Axis(usize),
    /// Writing the PNG failed.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Maximum-intensity projection of a voxel field along `axis` (0 = X, 1 = Y, 2 = Z).
///
/// Returns `(image, width, height)` oriented as in the module table. NaN voxels are ignored; a
/// ray of only NaN gives NaN. The maximum is order-independent, so the result is exact and
/// deterministic. (Wallis et al., "Three-dimensional display in nuclear medicine", IEEE TMI 1989.)
pub fn max_intensity_projection(
    data: &[f32],
    dims: [usize; 3],
    axis: usize,
) -> Result<(Vec<f32>, usize, usize), HeatmapError> {
    let [nx, ny, nz] = dims;
    let shape = || format!("{dims:?}");
    if nx == 0 || ny == 0 || nz == 0 {
        return Err(HeatmapError::Empty { shape: shape() });
    }
    let expected = nx * ny * nz;
    if data.len() != expected {
        return Err(HeatmapError::Shape {
            len: data.len(),
            shape: shape(),
            expected,
        });
    }
    let (w, h) = match axis {
        0 => (ny, nz),
        1 => (nx, nz),
        2 => (nx, ny),
        a => return Err(HeatmapError::Axis(a)),
    };
    let mut out = vec![f32::NAN; w * h];
    // Walk the volume in memory order; `f32::max` returns the non-NaN operand.
    for z in 0..nz {
        for y in 0..ny {
            let src = &data[nx * (y + ny * z)..][..nx];
            match axis {
                0 => {
                    let o = &mut out[y + w * (nz - 1 - z)];
                    for &v in src {
                        *o = o.max(v);
                    }
                }
                1 => {
                    let row = &mut out[w * (nz - 1 - z)..][..nx];
                    for (o, &v) in row.iter_mut().zip(src) {
                        *o = o.max(v);
                    }
                }
                _ => {
                    let row = &mut out[w * (ny - 1 - y)..][..nx];
                    for (o, &v) in row.iter_mut().zip(src) {
                        *o = o.max(v);
                    }
                }
            }
        }
    }
    Ok((out, w, h))
}

/// How values map to colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// `t = (v - min) / (max - min)`.
    #[default]
    Linear,
    /// `t = (log10 v - log10 min) / (log10 max - log10 min)`; values `<= 0` take the bottom
    /// colour and the auto range uses positive values only.
    Log,
}

/// Colour used for NaN pixels.
pub const NAN_COLOUR: [u8; 3] = [128, 128, 128];

/// A heat-map picture of a row-major 2D array: title on top, the image (nearest-neighbour
/// upscaled by an integer factor), markers, and a colour bar on the right.
#[derive(Debug, Clone)]
pub struct Heatmap {
    data: Vec<f32>,
    width: usize,
    height: usize,
    colormap: Colormap,
    scale: Scale,
    range: Option<(f32, f32)>,
    markers: Vec<(f32, f32)>,
    title: String,
    label: String,
    pixel_size: Option<u32>,
}

impl Heatmap {
    /// A heat map of `data` (`width * height` values, row `0` at the top), Viridis, linear scale,
    /// automatic range, no title.
    pub fn new(data: &[f32], width: usize, height: usize) -> Result<Heatmap, HeatmapError> {
        let shape = || format!("{width} x {height}");
        if width == 0 || height == 0 {
            return Err(HeatmapError::Empty { shape: shape() });
        }
        if data.len() != width * height {
            return Err(HeatmapError::Shape {
                len: data.len(),
                shape: shape(),
                expected: width * height,
            });
        }
        Ok(Heatmap {
            data: data.to_vec(),
            width,
            height,
            colormap: Colormap::Viridis,
            scale: Scale::Linear,
            range: None,
            markers: Vec::new(),
            title: String::new(),
            label: String::new(),
            pixel_size: None,
        })
    }

    /// Colour map (default Viridis).
    pub fn colormap(mut self, colormap: Colormap) -> Heatmap {
        self.colormap = colormap;
        self
    }

    /// Linear or logarithmic colour scale (default linear).
    pub fn scale(mut self, scale: Scale) -> Heatmap {
        self.scale = scale;
        self
    }

    /// Fix the colour range (values outside are clamped); default: min and max of the finite
    /// (for log: positive) values.
    pub fn range(mut self, min: f32, max: f32) -> Heatmap {
        self.range = Some((min, max));
        self
    }

    /// Mark points given in data pixel coordinates (`column`, `row`, continuous; `(0.5, 0.5)` is
    /// the centre of the first pixel), e.g. cue positions. Drawn as white-outlined crosses.
    pub fn markers(mut self, points: &[(f32, f32)]) -> Heatmap {
        self.markers = points.to_vec();
        self
    }

    /// Title above the image.
    pub fn title(mut self, title: &str) -> Heatmap {
        self.title = title.to_string();
        self
    }

    /// Label above the colour bar (e.g. the quantity and unit).
    pub fn label(mut self, label: &str) -> Heatmap {
        self.label = label.to_string();
        self
    }

    /// Screen pixels per data pixel (default: the largest integer keeping the image within
    /// 512 px, at least 1).
    pub fn pixel_size(mut self, n: u32) -> Heatmap {
        self.pixel_size = Some(n.max(1));
        self
    }

    /// The colour range used: the given one, or the automatic one. `(0, 1)` when no value
    /// qualifies.
    pub fn value_range(&self) -> (f32, f32) {
        if let Some(r) = self.range {
            return r;
        }
        let mut lo = f32::INFINITY;
        let mut hi = f32::NEG_INFINITY;
        for &v in &self.data {
            if v.is_finite() && (self.scale == Scale::Linear || v > 0.0) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if lo > hi { (0.0, 1.0) } else { (lo, hi) }
    }

    /// Colour-map coordinate in [0, 1] of a value (NaN for NaN input).
    pub fn normalise(&self, v: f32, lo: f32, hi: f32) -> f32 {
        if v.is_nan() {
            return f32::NAN;
        }
        let t = match self.scale {
            Scale::Linear => {
                if hi > lo {
                    (v - lo) / (hi - lo)
                } else {
                    0.5
                }
            }
            Scale::Log => {
                if v <= 0.0 || lo <= 0.0 {
                    0.0
                } else if hi > lo {
                    (v.log10() - lo.log10()) / (hi.log10() - lo.log10())
                } else {
                    0.5
                }
            }
        };
        t.clamp(0.0, 1.0)
    }

    /// Render to a canvas.
    pub fn render(&self) -> Canvas {
        let s = self
            .pixel_size
            .unwrap_or_else(|| (512 / self.width.max(self.height)).max(1) as u32)
            as i64;
        let (iw, ih) = (self.width as i64 * s, self.height as i64 * s);
        let pad = 12i64;
        let top = if self.title.is_empty() { pad } else { pad + 24 };
        let bar_w = 16i64;
        let right = bar_w + 70;
        let w = (pad + iw + pad + right).max(160);
        let h = top + ih.max(120) + pad + 8;
        let bg = [255, 255, 255];
        let mut c = Canvas::new(w as u32, h as u32, bg);
        if !self.title.is_empty() {
            c.text_centred(w / 2, pad, &self.title, [0, 0, 0], 2);
        }
        let (lo, hi) = self.value_range();
        let (x0, y0) = (pad, top);
        for row in 0..self.height {
            for col in 0..self.width {
                let t = self.normalise(self.data[col + self.width * row], lo, hi);
                let colour = if t.is_nan() {
                    NAN_COLOUR
                } else {
                    self.colormap.rgb(t)
                };
                c.fill_rect_2d(x0 + col as i64 * s, y0 + row as i64 * s, s, s, colour);
            }
        }
        c.rect_2d(x0 - 1, y0 - 1, iw + 2, ih + 2, [0, 0, 0]);
        let marker_r = (2.0 * s as f32).clamp(4.0, 10.0);
        for &(mx, my) in &self.markers {
            let (px, py) = (
                x0 as f32 + mx * s as f32 - 0.5,
                y0 as f32 + my * s as f32 - 0.5,
            );
            c.marker_2d(px, py, Marker::Circle, marker_r + 1.5, [255, 255, 255]);
            c.marker_2d(px, py, Marker::Cross, marker_r, [230, 30, 30]);
        }
        let (bar_lo, bar_hi, label) = match self.scale {
            Scale::Linear => (lo, hi, self.label.clone()),
            Scale::Log => {
                let l = if lo > 0.0 { lo.log10() } else { 0.0 };
                let u = if hi > 0.0 { hi.log10() } else { 1.0 };
                let label = if self.label.is_empty() {
                    "log10".to_string()
                } else {
                    format!("log10 {}", self.label)
                };
                (l, u, label)
            }
        };
        let (_, lh) = font::text_size("X", 1);
        let bar_h = (ih - lh as i64 - 6).max(40);
        c.colorbar(
            x0 + iw + pad + 4,
            y0 + lh as i64 + 6,
            bar_w as u32,
            bar_h as u32,
            self.colormap,
            bar_lo,
            bar_hi,
            &label,
        );
        c
    }

    /// Render and write a PNG atomically.
    pub fn save_png(&self, path: &Path) -> Result<(), HeatmapError> {
        Ok(self.render().save_png(path)?)
    }
}
