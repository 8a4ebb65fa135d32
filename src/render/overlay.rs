//! 2D overlay drawing on a [`Canvas`]: lines, rectangles, markers, text and colour bars.
//!
//! Overlays ignore the depth buffer and are drawn on top of whatever is there. Coordinates are
//! in pixels with `x` right and `y` down; integer values address pixels: `(3.0, 4.0)` is the
//! centre of pixel column 3, row 4. Anything outside the image is clipped.

use super::colormap::Colormap;
use super::font;
use super::raster::{Canvas, DepthMode};
use super::ticks::{format_tick, nice_ticks};

/// Shape of a 2D marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// An `x` made of two diagonal strokes.
    Cross,
    /// A `+` made of a horizontal and a vertical stroke.
    Plus,
    /// A ring (outline circle).
    Circle,
    /// A filled circle.
    Dot,
}

impl Canvas {
    /// Straight line between pixel positions, `width_px` wide with square caps.
    pub fn line_2d(&mut self, x0: f32, y0: f32, x1: f32, y1: f32, colour: [u8; 3], width_px: f32) {
        self.segment_px(
            [x0 + 0.5, y0 + 0.5, 0.0],
            [x1 + 0.5, y1 + 0.5, 0.0],
            width_px,
            colour,
            DepthMode::Overlay,
        );
    }

    /// Polyline through pixel positions (see [`Canvas::line_2d`]). Non-finite points break the line.
    pub fn polyline_2d(&mut self, points: &[[f32; 2]], colour: [u8; 3], width_px: f32) {
        for w in points.windows(2) {
            let (a, b) = (w[0], w[1]);
            if a.iter().chain(&b).all(|v| v.is_finite()) {
                self.line_2d(a[0], a[1], b[0], b[1], colour, width_px);
            }
        }
    }

    /// Filled axis-aligned rectangle covering pixel columns `x .. x+w` and rows `y .. y+h`.
    pub fn fill_rect_2d(&mut self, x: i64, y: i64, w: i64, h: i64, colour: [u8; 3]) {
        let x0 = x.max(0);
        let y0 = y.max(0);
        let x1 = (x + w).min(self.width() as i64);
        let y1 = (y + h).min(self.height() as i64);
        for yy in y0..y1 {
            for xx in x0..x1 {
                self.put_pixel(xx, yy, colour);
            }
        }
    }

    /// One-pixel outline of the rectangle covering columns `x .. x+w` and rows `y .. y+h`.
    pub fn rect_2d(&mut self, x: i64, y: i64, w: i64, h: i64, colour: [u8; 3]) {
        if w <= 0 || h <= 0 {
            return;
        }
        self.fill_rect_2d(x, y, w, 1, colour);
        self.fill_rect_2d(x, y + h - 1, w, 1, colour);
        self.fill_rect_2d(x, y, 1, h, colour);
        self.fill_rect_2d(x + w - 1, y, 1, h, colour);
    }

    /// Marker of radius `size_px` centred at pixel position `(x, y)`; strokes are 1.5 px wide.
    pub fn marker_2d(&mut self, x: f32, y: f32, marker: Marker, size_px: f32, colour: [u8; 3]) {
        if !(x.is_finite() && y.is_finite() && size_px.is_finite()) || size_px <= 0.0 {
            return;
        }
        let r = size_px;
        const STROKE: f32 = 1.5;
        match marker {
            Marker::Cross => {
                let d = r * std::f32::consts::FRAC_1_SQRT_2;
                self.line_2d(x - d, y - d, x + d, y + d, colour, STROKE);
                self.line_2d(x - d, y + d, x + d, y - d, colour, STROKE);
            }
            Marker::Plus => {
                self.line_2d(x - r, y, x + r, y, colour, STROKE);
                self.line_2d(x, y - r, x, y + r, colour, STROKE);
            }
            Marker::Circle | Marker::Dot => {
                // Pixels with centre distance in [inner, r] are set (a Dot has no hole).
                let i2 = if marker == Marker::Dot {
                    0.0
                } else {
                    (r - STROKE).max(0.0).powi(2)
                };
                let o2 = r * r;
                let x0 = (x - r).floor() as i64;
                let y0 = (y - r).floor() as i64;
                for py in y0..=(y + r).ceil() as i64 {
                    for px in x0..=(x + r).ceil() as i64 {
                        let d2 = (px as f32 - x).powi(2) + (py as f32 - y).powi(2);
                        if d2 <= o2 && d2 >= i2 {
                            self.put_pixel(px, py, colour);
                        }
                    }
                }
            }
        }
    }

    /// Text with its top-left corner at pixel `(x, y)`, built-in 5x7 font at integer `scale`
    /// (each font pixel becomes `scale` x `scale` image pixels). `\n` starts a new line. The text
    /// occupies exactly the box given by [`font::text_size`].
    pub fn text(&mut self, x: i64, y: i64, text: &str, colour: [u8; 3], scale: u32) {
        font::for_each_pixel(text, x, y, scale, |px, py| self.put_pixel(px, py, colour));
    }

    /// Text centred horizontally on `cx`, top at `y`.
    pub fn text_centred(&mut self, cx: i64, y: i64, text: &str, colour: [u8; 3], scale: u32) {
        let (w, _) = font::text_size(text, scale);
        self.text(cx - w as i64 / 2, y, text, colour, scale);
    }

    /// Text rotated 90 degrees anticlockwise (reads bottom to top), its box's top-left corner at
    /// `(x, y)`; for vertical axis labels. One line only.
    pub fn text_vertical(&mut self, x: i64, y: i64, text: &str, colour: [u8; 3], scale: u32) {
        let (w, _) = font::text_size(text, scale);
        // Horizontal text pixel (u, v) goes to (x + v, y + w - 1 - u).
        font::for_each_pixel(text, 0, 0, scale, |u, v| {
            self.put_pixel(x + v, y + w as i64 - 1 - u, colour);
        });
    }

    /// Colour bar for `colormap` over `[min, max]` in the box at `(x, y)` of size `w` x `h`
    /// pixels: vertical (min at the bottom, labels to the right) when `h >= w`, otherwise
    /// horizontal (min at the left, labels below). `label` is written above the bar. Tick values
    /// are nice numbers ([`nice_ticks`]) inside the range; label colour is black or white,
    /// whichever contrasts with the canvas under the label area.
    #[expect(clippy::too_many_arguments, reason = "the agreed colour bar signature")]
    pub fn colorbar(
        &mut self,
        x: i64,
        y: i64,
        w: u32,
        h: u32,
        colormap: Colormap,
        min: f32,
        max: f32,
        label: &str,
    ) {
        if w == 0 || h == 0 {
            return;
        }
        let (w, h) = (w as i64, h as i64);
        let vertical = h >= w;
        let ink = self.contrasting_ink(if vertical { x + w + 3 } else { x }, y - 2);
        let (lo, hi) = if min.is_finite() && max.is_finite() {
            (min, max)
        } else {
            (0.0, 1.0)
        };
        if vertical {
            for r in 0..h {
                let t = 1.0 - (r as f32 + 0.5) / h as f32;
                self.fill_rect_2d(x, y + r, w, 1, colormap.rgb(t));
            }
        } else {
            for c in 0..w {
                let t = (c as f32 + 0.5) / w as f32;
                self.fill_rect_2d(x + c, y, 1, h, colormap.rgb(t));
            }
        }
        self.rect_2d(x - 1, y - 1, w + 2, h + 2, ink);
        // Aim high (8): Heckbert widens a range just above a power of ten to 2x, which would
        // leave only two or three ticks inside the bar.
        let ticks = nice_ticks(lo as f64, hi as f64, 8);
        let span = (hi - lo) as f64;
        let eps = 1e-9 * ticks.step;
        for &v in &ticks.values {
            if v < lo as f64 - eps || v > hi as f64 + eps {
                continue;
            }
            let f = if span > 0.0 {
                (v - lo as f64) / span
            } else {
                0.5
            };
            let text = format_tick(v, ticks.decimals);
            let (tw, th) = font::text_size(&text, 1);
            if vertical {
                let py = y + ((1.0 - f) * (h - 1) as f64).round() as i64;
                self.fill_rect_2d(x + w, py, 3, 1, ink);
                self.text(x + w + 5, py - th as i64 / 2, &text, ink, 1);
            } else {
                let px = x + (f * (w - 1) as f64).round() as i64;
                self.fill_rect_2d(px, y + h, 1, 3, ink);
                self.text(px - tw as i64 / 2, y + h + 5, &text, ink, 1);
            }
        }
        if !label.is_empty() {
            let (_, th) = font::text_size(label, 1);
            self.text(x, y - th as i64 - 4, label, ink, 1);
        }
    }

    /// Black or white, whichever contrasts with the pixel at `(x, y)` (clamped into the image).
    fn contrasting_ink(&self, x: i64, y: i64) -> [u8; 3] {
        let cx = x.clamp(0, self.width() as i64 - 1) as u32;
        let cy = y.clamp(0, self.height() as i64 - 1) as u32;
        let [r, g, b] = self.pixel(cx, cy);
        // Rec. 601 luma weights.
        let luma = 0.299 * r as f32 + 0.587 * g as f32 + 0.114 * b as f32;
        if luma > 128.0 {
            [0, 0, 0]
        } else {
            [255, 255, 255]
        }
    }
}
