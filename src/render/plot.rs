//! Line plots of histories (FE displacements, energies, counts over steps) as PNG.
//!
//! ```
//! use deep_trails::render::LinePlot;
//! let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.01).collect();
//! let plot = LinePlot::new("Tip displacement")
//!     .x_label("time [s]")
//!     .y_label("u_z [mm]")
//!     .series("node 12", t.iter().map(|&t| (t, -3.0 * t)).collect());
//! let canvas = plot.render();
//! assert_eq!((canvas.width(), canvas.height()), (800, 500));
//! ```

use std::path::Path;

use super::font;
use super::raster::Canvas;
use super::ticks::{Ticks, format_tick, nice_ticks};
use crate::io::WriteError;

/// Series colours in order (Tableau 10 palette).
pub const PALETTE: [[u8; 3]; 10] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [23, 190, 207],
];

pub const INK: [u8; 3] = [0, 0, 0];
const GRID: [u8; 3] = [225, 225, 225];
pub const BACKGROUND: [u8; 3] = [255, 255, 255];
pub const MARGIN_LEFT: i64 = 78;
pub const MARGIN_RIGHT: i64 = 24;
pub const MARGIN_TOP: i64 = 44;
pub const MARGIN_BOTTOM: i64 = 54;
/// Radius of scatter markers in pixels.
const MARKER_SIZE: f32 = 4.0;

/// One named curve: `(x, y)` points drawn in order. Non-finite points break the curve and are
/// left out of the axis ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend name.
    pub name: String,
    /// Points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub colour: [u8; 3],
    /// Drawn as this marker at each point instead of a line (a scatter series), if set.
    pub marker: Option<super::Marker>,
}

/// A line chart: several named series, a title, axis labels, nice ticks with labels and a
/// legend. Default size 800 x 500 pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    width: u32,
    height: u32,
    line_width: f32,
}

impl LinePlot {
    /// An empty plot with a title.
    pub fn new(title: &str) -> LinePlot {
        LinePlot {
            title: title.to_string(),
            x_label: String::new(),
            y_label: String::new(),
            series: Vec::new(),
            width: 800,
            height: 500,
            line_width: 2.0,
        }
    }

    /// Label of the horizontal axis (include the unit).
    pub fn x_label(mut self, label: &str) -> LinePlot {
        self.x_label = label.to_string();
        self
    }

    /// Label of the vertical axis (include the unit).
    pub fn y_label(mut self, label: &str) -> LinePlot {
        self.y_label = label.to_string();
        self
    }

    /// Image size in pixels (at least 200 x 150).
    pub fn size(mut self, width: u32, height: u32) -> LinePlot {
        self.width = width.max(200);
        self.height = height.max(150);
        self
    }

    /// Curve width in pixels (default 2).
    pub fn line_width(mut self, width_px: f32) -> LinePlot {
        self.line_width = width_px;
        self
    }

    /// Add a series coloured from [`PALETTE`] in order of addition.
    pub fn series(mut self, name: &str, points: Vec<(f64, f64)>) -> LinePlot {
        self.add_series(name, points);
        self
    }

    /// Add a series (non-builder form of [`LinePlot::series`]).
    pub fn add_series(&mut self, name: &str, points: Vec<(f64, f64)>) {
        let colour = PALETTE[self.series.len() % PALETTE.len()];
        self.series.push(Series {
            name: name.to_string(),
            points,
            colour,
            marker: None,
        });
    }

    /// Add a scatter series: `marker` at each point, no line, coloured like [`LinePlot::series`].
    pub fn markers(
        mut self,
        name: &str,
        points: Vec<(f64, f64)>,
        marker: super::Marker,
    ) -> LinePlot {
        self.add_series(name, points);
        if let Some(s) = self.series.last_mut() {
            s.marker = Some(marker);
        }
        self
    }

    /// The series added so far.
    pub fn all_series(&self) -> &[Series] {
        &self.series
    }

    /// Finite data bounds `((xmin, xmax), (ymin, ymax))`, `None` without finite points.
    fn bounds(&self) -> Option<((f64, f64), (f64, f64))> {
        let mut b: Option<((f64, f64), (f64, f64))> = None;
        for &(x, y) in self.series.iter().flat_map(|s| &s.points) {
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            b = Some(match b {
                None => ((x, x), (y, y)),
                Some(((x0, x1), (y0, y1))) => ((x0.min(x), x1.max(x)), (y0.min(y), y1.max(y))),
            });
        }
        b
    }

    /// Axis ticks: `(x, y)`; the x ticks are thinned until their labels fit side by side.
    pub fn axes(&self) -> (Ticks, Ticks) {
        let ((x0, x1), (y0, y1)) = self.bounds().unwrap_or(((0.0, 1.0), (0.0, 1.0)));
        let plot_w = self.width as i64 - MARGIN_LEFT - MARGIN_RIGHT;
        let mut xt = nice_ticks(x0, x1, 8);
        for target in (2..=8).rev() {
            xt = nice_ticks(x0, x1, target);
            let widest = xt
                .values
                .iter()
                .map(|&v| font::text_size(&format_tick(v, xt.decimals), 1).0 as i64)
                .max()
                .unwrap_or(0);
            if (widest + 12) * xt.values.len() as i64 <= plot_w {
                break;
            }
        }
        let yt = nice_ticks(y0, y1, 6);
        (xt, yt)
    }

    /// Render to a canvas.
    pub fn render(&self) -> Canvas {
        let (w, h) = (self.width as i64, self.height as i64);
        let mut c = Canvas::new(self.width, self.height, BACKGROUND);
        let (left, top) = (MARGIN_LEFT, MARGIN_TOP);
        let (right, bottom) = (w - MARGIN_RIGHT, h - MARGIN_BOTTOM);
        let (pw, ph) = ((right - left - 1) as f64, (bottom - top - 1) as f64);
        let (xt, yt) = self.axes();
        // Data -> pixel position (pixel-centre coordinates, see overlay docs).
        let sx = |x: f64| left as f64 + (x - xt.lo) / (xt.hi - xt.lo) * pw;
        let sy = |y: f64| (bottom - 1) as f64 - (y - yt.lo) / (yt.hi - yt.lo) * ph;

        // Grid and tick labels.
        for &v in &xt.values {
            let px = sx(v).round() as i64;
            c.fill_rect_2d(px, top, 1, bottom - top, GRID);
            c.fill_rect_2d(px, bottom, 1, 4, INK);
            c.text_centred(px, bottom + 7, &format_tick(v, xt.decimals), INK, 1);
        }
        for &v in &yt.values {
            let py = sy(v).round() as i64;
            c.fill_rect_2d(left, py, right - left, 1, GRID);
            c.fill_rect_2d(left - 4, py, 4, 1, INK);
            let label = format_tick(v, yt.decimals);
            let (tw, th) = font::text_size(&label, 1);
            c.text(left - 7 - tw as i64, py - th as i64 / 2, &label, INK, 1);
        }
        c.rect_2d(left - 1, top - 1, right - left + 2, bottom - top + 2, INK);

        // Curves.
        for s in &self.series {
            let pts: Vec<[f32; 2]> = s
                .points
                .iter()
                .map(|&(x, y)| {
                    if x.is_finite() && y.is_finite() {
                        [sx(x) as f32, sy(y) as f32]
                    } else {
                        [f32::NAN, f32::NAN]
                    }
                })
                .collect();
            if let Some(m) = s.marker {
                for p in pts.iter().filter(|p| p[0].is_finite()) {
                    c.marker_2d(p[0], p[1], m, MARKER_SIZE, s.colour);
                }
                continue;
            }
            if pts.len() == 1 && pts[0][0].is_finite() {
                c.marker_2d(pts[0][0], pts[0][1], super::Marker::Dot, 2.5, s.colour);
            }
            c.polyline_2d(&pts, s.colour, self.line_width);
        }

        // Title and axis labels.
        if !self.title.is_empty() {
            c.text_centred(w / 2, 12, &self.title, INK, 2);
        }
        if !self.x_label.is_empty() {
            c.text_centred((left + right) / 2, h - 20, &self.x_label, INK, 1);
        }
        if !self.y_label.is_empty() {
            let (lw, _) = font::text_size(&self.y_label, 1);
            c.text_vertical(
                10,
                (top + bottom) / 2 - lw as i64 / 2,
                &self.y_label,
                INK,
                1,
            );
        }
        self.legend(&mut c, right);
        c
    }

    /// Legend box in the top-right corner of the plot area.
    fn legend(&self, c: &mut Canvas, right: i64) {
        if self.series.is_empty() {
            return;
        }
        let (row_h, sample_w) = (14i64, 22i64);
        let text_w = self
            .series
            .iter()
            .map(|s| font::text_size(&s.name, 1).0 as i64)
            .max()
            .unwrap_or(0);
        let bw = 8 + sample_w + 6 + text_w + 8;
        let bh = 6 + row_h * self.series.len() as i64;
        let (bx, by) = (right - bw - 8, MARGIN_TOP + 8);
        c.fill_rect_2d(bx, by, bw, bh, BACKGROUND);
        c.rect_2d(bx, by, bw, bh, [160, 160, 160]);
        for (k, s) in self.series.iter().enumerate() {
            let cy = by + 4 + row_h * k as i64 + 5;
            if let Some(m) = s.marker {
                let cx = (bx + 8 + sample_w / 2) as f32;
                c.marker_2d(cx, cy as f32, m, MARKER_SIZE, s.colour);
                c.text(bx + 8 + sample_w + 6, cy - 3, &s.name, INK, 1);
                continue;
            }
            c.line_2d(
                (bx + 8) as f32,
                cy as f32,
                (bx + 8 + sample_w) as f32,
                cy as f32,
                s.colour,
                self.line_width,
            );
            c.text(bx + 8 + sample_w + 6, cy - 3, &s.name, INK, 1);
        }
    }

    /// Render and write a PNG atomically.
    pub fn save_png(&self, path: &Path) -> Result<(), WriteError> {
        self.render().save_png(path)
    }
}
