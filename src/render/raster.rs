//! Software z-buffer rasteriser: an RGB [`Canvas`] with a depth buffer, 3D primitives drawn through
//! an orthographic [`Camera`], and PNG output.
//!
//! How a triangle is drawn (deterministic: integer coverage, fixed evaluation order):
//! 1. its vertices are projected and snapped to a 1/256-pixel fixed-point grid;
//! 2. every pixel centre in its screen bounding box is tested against the three integer edge
//!    functions (Pineda 1988) with the top-left fill rule, so triangles sharing an edge cover each
//!    pixel exactly once and a pixel centre on a right or bottom edge is left out;
//! 3. depth is interpolated with barycentric weights and the pixel is written only if strictly
//!    nearer than what is already there (ties: first drawn wins).
//!
//! Non-finite vertices (NaN, infinity) make a primitive be skipped, so NaN never reaches a picture.
//! 2D overlay drawing (text, markers, colour bars) lives in [`super::overlay`].

use glam::Vec3;
use std::path::Path;

use super::camera::Camera;
use crate::io::{WriteError, write_atomic_with};

/// Sub-pixel precision of the fixed-point vertex grid (8 bits).
const SUBPIXEL_BITS: u32 = 8;
const SUBPIXEL: i64 = 1 << SUBPIXEL_BITS;
/// Vertices further than this many pixels from the origin are outside the exact integer range
/// of the edge functions; primitives touching them are skipped (logged at debug level).
const MAX_COORD_PX: f32 = (1u32 << 20) as f32;

/// How triangle colours are shaded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shading {
    /// The given colour, unchanged.
    Flat,
    /// Two-sided Lambert shading from the triangle normal with light from the viewer
    /// ([`Camera::light_dir`]): `colour * (ambient + (1 - ambient) * |n . l|)`.
    Lambert {
        /// Fraction of the colour kept on faces seen edge-on to the light, in [0, 1].
        ambient: f32,
    },
}

impl Shading {
    /// Lambert shading with the default ambient term 0.25.
    pub const LAMBERT: Shading = Shading::Lambert { ambient: 0.25 };
}

/// What a fill does with the depth buffer.
#[derive(Debug, Clone, Copy)]
pub enum DepthMode {
    /// Test and write depth; the fragment depth is reduced by `bias` (world units) first.
    Test { bias: f32 },
    /// 2D overlay: ignore and keep the depth buffer.
    Overlay,
}

/// An RGB image with a depth buffer. Pixel `(x, y)` is row `y` (top = 0), column `x`.
#[derive(Debug, Clone)]
pub struct Canvas {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
    depth: Vec<f32>,
    shading: Shading,
}

impl Canvas {
    /// A `width` x `height` canvas filled with `background`, empty depth buffer and
    /// [`Shading::Flat`].
    ///
    /// # Panics
    /// If `width` or `height` is zero (a PNG needs at least one pixel).
    pub fn new(width: u32, height: u32, background: [u8; 3]) -> Canvas {
        assert!(
            width > 0 && height > 0,
            "canvas size {width} x {height} has no pixels"
        );
        let n = width as usize * height as usize;
        let mut rgb = Vec::with_capacity(3 * n);
        for _ in 0..n {
            rgb.extend_from_slice(&background);
        }
        Canvas {
            width,
            height,
            rgb,
            depth: vec![f32::INFINITY; n],
            shading: Shading::Flat,
        }
    }

    /// Choose how later triangles, quads, polygons and squares are shaded (lines, discs and
    /// overlays are always flat).
    pub fn set_shading(&mut self, shading: Shading) {
        self.shading = shading;
    }

    /// Builder form of [`Canvas::set_shading`].
    pub fn with_shading(mut self, shading: Shading) -> Canvas {
        self.shading = shading;
        self
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Colour of pixel `(x, y)`; panics outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside"
        );
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Depth stored at pixel `(x, y)` (`+inf` where nothing 3D was drawn); panics outside.
    pub fn depth_at(&self, x: u32, y: u32) -> f32 {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside"
        );
        self.depth[y as usize * self.width as usize + x as usize]
    }

    /// Row-major RGB bytes, 3 per pixel.
    pub fn as_rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// Set one pixel (no depth test); silently ignores coordinates outside the image.
    pub fn put_pixel(&mut self, x: i64, y: i64, colour: [u8; 3]) {
        if x >= 0 && y >= 0 && x < self.width as i64 && y < self.height as i64 {
            let i = 3 * (y as usize * self.width as usize + x as usize);
            self.rgb[i..i + 3].copy_from_slice(&colour);
        }
    }

    /// Draw a 3D triangle, z-buffered, shaded per [`Canvas::set_shading`] from its own normal.
    pub fn triangle(&mut self, cam: &Camera, v: [Vec3; 3], colour: [u8; 3]) {
        let n = (v[1] - v[0]).cross(v[2] - v[0]);
        let c = self.shade(cam, n, colour);
        self.fill_projected(cam, v, c, DepthMode::Test { bias: 0.0 });
    }

    /// Draw a 3D quad `v0 v1 v2 v3` (in order around its boundary) as triangles (0,1,2), (0,2,3),
    /// shaded with one normal (Newell's method) so a planar quad has one colour.
    pub fn quad(&mut self, cam: &Camera, v: [Vec3; 4], colour: [u8; 3]) {
        self.polygon(cam, &v, colour);
    }

    /// Draw a convex 3D polygon as a triangle fan from its first vertex, shaded with its Newell
    /// normal. Fewer than 3 vertices draw nothing.
    pub fn polygon(&mut self, cam: &Camera, v: &[Vec3], colour: [u8; 3]) {
        if v.len() < 3 {
            return;
        }
        let c = self.shade(cam, newell_normal(v), colour);
        for i in 1..v.len() - 1 {
            self.fill_projected(
                cam,
                [v[0], v[i], v[i + 1]],
                c,
                DepthMode::Test { bias: 0.0 },
            );
        }
    }

    /// Draw a 3D line segment `width_px` pixels wide (square caps), depth-tested with a small bias
    /// towards the viewer so lines lying on a surface stay visible. Flat colour.
    pub fn line(&mut self, cam: &Camera, a: Vec3, b: Vec3, colour: [u8; 3], width_px: f32) {
        if !(a.is_finite() && b.is_finite()) {
            return;
        }
        let (xa, ya, za) = cam.project(a);
        let (xb, yb, zb) = cam.project(b);
        let bias = line_depth_bias(cam);
        self.segment_px(
            [xa, ya, za],
            [xb, yb, zb],
            width_px,
            colour,
            DepthMode::Test { bias },
        );
    }

    /// Draw a 3D polyline through `points` (see [`Canvas::line`]).
    pub fn polyline(&mut self, cam: &Camera, points: &[Vec3], colour: [u8; 3], width_px: f32) {
        for w in points.windows(2) {
            self.line(cam, w[0], w[1], colour, width_px);
        }
    }

    /// Draw a screen-aligned filled disc of radius `radius_px` pixels at a 3D point, at the point's
    /// depth (with the line bias). A pixel is covered when its centre is within the radius.
    pub fn disc(&mut self, cam: &Camera, centre: Vec3, radius_px: f32, colour: [u8; 3]) {
        if !centre.is_finite() || !radius_px.is_finite() || radius_px <= 0.0 {
            return;
        }
        let (cx, cy, cz) = cam.project(centre);
        let z = cz - line_depth_bias(cam);
        let r2 = radius_px * radius_px;
        let x0 = ((cx - radius_px).floor() as i64).max(0);
        let x1 = ((cx + radius_px).ceil() as i64).min(self.width as i64 - 1);
        let y0 = ((cy - radius_px).floor() as i64).max(0);
        let y1 = ((cy + radius_px).ceil() as i64).min(self.height as i64 - 1);
        for y in y0..=y1 {
            let dy = y as f32 + 0.5 - cy;
            for x in x0..=x1 {
                let dx = x as f32 + 0.5 - cx;
                if dx * dx + dy * dy <= r2 {
                    let i = y as usize * self.width as usize + x as usize;
                    if z < self.depth[i] {
                        self.depth[i] = z;
                        self.rgb[3 * i..3 * i + 3].copy_from_slice(&colour);
                    }
                }
            }
        }
    }

    /// Draw a square of half side `half_size` (world units) centred at `centre` and lying in the
    /// plane with normal `normal` (for oriented agent planes). Its in-plane axes are a fixed
    /// orthonormal pair of the normal (glam `any_orthonormal_pair`, Duff et al. 2017), so the same
    /// input always gives the same square. Use [`Canvas::oriented_square_frame`] to give the axes.
    pub fn oriented_square(
        &mut self,
        cam: &Camera,
        centre: Vec3,
        normal: Vec3,
        half_size: f32,
        colour: [u8; 3],
    ) {
        let n = normal.normalize_or_zero();
        if n == Vec3::ZERO {
            return;
        }
        let (u, v) = n.any_orthonormal_pair();
        self.oriented_square_frame(cam, centre, u, v, half_size, colour);
    }

    /// Draw the square `centre + s*u*half_size + t*v*half_size`, `s, t` in [-1, 1], with in-plane
    /// unit axes `u` and `v` (e.g. an agent plane's frame X and Y).
    pub fn oriented_square_frame(
        &mut self,
        cam: &Camera,
        centre: Vec3,
        u: Vec3,
        v: Vec3,
        half_size: f32,
        colour: [u8; 3],
    ) {
        let (u, v) = (u * half_size, v * half_size);
        self.quad(
            cam,
            [
                centre - u - v,
                centre + u - v,
                centre + u + v,
                centre - u + v,
            ],
            colour,
        );
    }

    /// Encode as an 8-bit RGB PNG into memory.
    pub fn to_png_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        encode_png(&mut out, self.width, self.height, &self.rgb)
            .expect("PNG encoding into memory cannot fail for a consistent buffer");
        out
    }

    /// Write as an 8-bit RGB PNG, atomically (temporary file, then rename).
    pub fn save_png(&self, path: &Path) -> Result<(), WriteError> {
        write_atomic_with(path, |w| encode_png(w, self.width, self.height, &self.rgb))
    }

    /// Read an 8-bit RGB PNG (as [`Canvas::save_png`] writes it) back into a canvas with an empty
    /// depth buffer, e.g. to compare a picture with a rendering; other colour types are an error.
    pub fn read_png(path: &Path) -> std::io::Result<Canvas> {
        let file = std::io::BufReader::new(std::fs::File::open(path)?);
        let mut reader = png::Decoder::new(file)
            .read_info()
            .map_err(std::io::Error::other)?;
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| std::io::Error::other("PNG too large for memory"))?;
        let mut rgb = vec![0; size];
        let info = reader.next_frame(&mut rgb).map_err(std::io::Error::other)?;
        if info.color_type != png::ColorType::Rgb || info.bit_depth != png::BitDepth::Eight {
            return Err(std::io::Error::other(format!(
                "{}: expected 8-bit RGB, found {:?} {:?}",
                path.display(),
                info.bit_depth,
                info.color_type
            )));
        }
        rgb.truncate(info.buffer_size());
        let mut canvas = Canvas::new(info.width, info.height, [0; 3]);
        canvas.rgb = rgb;
        Ok(canvas)
    }

    /// Lambert-shaded colour for a face with (unnormalised) normal `n`.
    ///
    /// Lambert's cosine law, two-sided (Foley et al., *Computer Graphics*, 2nd ed., §16.1).
    pub fn shade(&self, cam: &Camera, n: Vec3, colour: [u8; 3]) -> [u8; 3] {
        match self.shading {
            Shading::Flat => colour,
            Shading::Lambert { ambient } => {
                let n = n.normalize_or_zero();
                let a = ambient.clamp(0.0, 1.0);
                let k = a + (1.0 - a) * n.dot(cam.light_dir()).abs();
                colour.map(|c| (c as f32 * k).round().clamp(0.0, 255.0) as u8)
            }
        }
    }

    /// Project and fill a triangle.
    fn fill_projected(&mut self, cam: &Camera, v: [Vec3; 3], colour: [u8; 3], mode: DepthMode) {
        let p = v.map(|q| {
            let (x, y, z) = cam.project(q);
            [x, y, z]
        });
        self.fill_triangle_px(p, colour, mode);
    }

    /// Thick segment between two screen points `[x, y, depth]` as a quad with square caps.
    pub(crate) fn segment_px(
        &mut self,
        a: [f32; 3],
        b: [f32; 3],
        width_px: f32,
        colour: [u8; 3],
        mode: DepthMode,
    ) {
        let hw = 0.5 * width_px.max(0.0);
        if hw == 0.0 {
            return;
        }
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = (dx * dx + dy * dy).sqrt();
        // Unit direction along the segment (x axis for a zero-length segment: a square dot).
        let (tx, ty) = if len > 1e-6 {
            (dx / len, dy / len)
        } else {
            (1.0, 0.0)
        };
        let (nx, ny) = (-ty * hw, tx * hw);
        let (ex, ey) = (tx * hw, ty * hw);
        let c = [
            [a[0] - ex + nx, a[1] - ey + ny, a[2]],
            [a[0] - ex - nx, a[1] - ey - ny, a[2]],
            [b[0] + ex - nx, b[1] + ey - ny, b[2]],
            [b[0] + ex + nx, b[1] + ey + ny, b[2]],
        ];
        self.fill_triangle_px([c[0], c[1], c[2]], colour, mode);
        self.fill_triangle_px([c[0], c[2], c[3]], colour, mode);
    }

    /// Fill a triangle given in continuous pixel coordinates `[x, y, depth]`.
    ///
    /// Integer edge functions with the top-left rule (Pineda, "A parallel algorithm for polygon
    /// rasterization", SIGGRAPH 1988; fill convention as in Direct3D 10 rasterisation rules).
    pub(crate) fn fill_triangle_px(&mut self, p: [[f32; 3]; 3], colour: [u8; 3], mode: DepthMode) {
        if p.iter().flatten().any(|c| !c.is_finite())
            || p.iter()
                .any(|q| q[0].abs() > MAX_COORD_PX || q[1].abs() > MAX_COORD_PX)
        {
            tracing::debug!("skipping triangle with non-finite or out-of-range vertex");
            return;
        }
        let fx = |v: f32| (v * SUBPIXEL as f32).round() as i64;
        let mut q = p.map(|v| (fx(v[0]), fx(v[1]), v[2]));
        let edge = |a: (i64, i64, f32), b: (i64, i64, f32), px: i64, py: i64| {
            (b.0 - a.0) * (py - a.1) - (b.1 - a.1) * (px - a.0)
        };
        let mut area = edge(q[0], q[1], q[2].0, q[2].1);
        if area == 0 {
            return;
        }
        if area < 0 {
            q.swap(1, 2);
            area = -area;
        }
        let (w, h) = (self.width as i64, self.height as i64);
        let half = SUBPIXEL / 2;
        let min_x = q[0].0.min(q[1].0).min(q[2].0);
        let max_x = q[0].0.max(q[1].0).max(q[2].0);
        let min_y = q[0].1.min(q[1].1).min(q[2].1);
        let max_y = q[0].1.max(q[1].1).max(q[2].1);
        // Pixel i has its centre at i*SUBPIXEL + half.
        let ix0 = (min_x - half).div_euclid(SUBPIXEL).max(0);
        let ix1 = (max_x - half).div_euclid(SUBPIXEL).min(w - 1);
        let iy0 = (min_y - half).div_euclid(SUBPIXEL).max(0);
        let iy1 = (max_y - half).div_euclid(SUBPIXEL).min(h - 1);
        if ix0 > ix1 || iy0 > iy1 {
            return;
        }
        // Edge k is opposite vertex k: e0 = (v1 -> v2), e1 = (v2 -> v0), e2 = (v0 -> v1).
        let edges = [(q[1], q[2]), (q[2], q[0]), (q[0], q[1])];
        // Top-left rule for this orientation (y down, area > 0): top edge has dy == 0 and
        // dx > 0, left edge has dy < 0. Others lose their boundary pixels (bias -1).
        let bias = edges.map(|(a, b)| {
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            if (dy == 0 && dx > 0) || dy < 0 { 0 } else { -1 }
        });
        let step_x = edges.map(|(a, b)| -(b.1 - a.1) * SUBPIXEL);
        let step_y = edges.map(|(a, b)| (b.0 - a.0) * SUBPIXEL);
        let (px0, py0) = (ix0 * SUBPIXEL + half, iy0 * SUBPIXEL + half);
        let mut row: [i64; 3] =
            std::array::from_fn(|k| edge(edges[k].0, edges[k].1, px0, py0) + bias[k]);
        let inv_area = 1.0 / area as f32;
        let z0 = q[0].2;
        let dz1 = (q[1].2 - z0) * inv_area;
        let dz2 = (q[2].2 - z0) * inv_area;
        let width = self.width as usize;
        for iy in iy0..=iy1 {
            let mut e = row;
            let base = iy as usize * width;
            for ix in ix0..=ix1 {
                if (e[0] | e[1] | e[2]) >= 0 {
                    let i = base + ix as usize;
                    // Remove the fill-rule bias again before interpolating.
                    let w1 = (e[1] - bias[1]) as f32;
                    let w2 = (e[2] - bias[2]) as f32;
                    let z = z0 + w1 * dz1 + w2 * dz2;
                    let write = match mode {
                        DepthMode::Test { bias } => {
                            let z = z - bias;
                            if z < self.depth[i] {
                                self.depth[i] = z;
                                true
                            } else {
                                false
                            }
                        }
                        DepthMode::Overlay => true,
                    };
                    if write {
                        self.rgb[3 * i..3 * i + 3].copy_from_slice(&colour);
                    }
                }
                for (ek, sk) in e.iter_mut().zip(step_x) {
                    *ek += sk;
                }
            }
            for (rk, sk) in row.iter_mut().zip(step_y) {
                *rk += sk;
            }
        }
    }
}

/// Depth bias (world units) that lifts lines and discs off the surfaces they lie on: 0.2 % of the
/// fitted depth extent, at least 1e-6.
fn line_depth_bias(cam: &Camera) -> f32 {
    (2e-3 * cam.depth_extent).max(1e-6)
}

/// Polygon normal by Newell's method (Sutherland, Sproull & Schumacker 1974), robust for
/// slightly non-planar polygons.
fn newell_normal(v: &[Vec3]) -> Vec3 {
    let mut n = Vec3::ZERO;
    for (i, a) in v.iter().enumerate() {
        let b = v[(i + 1) % v.len()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    n
}

/// Encode RGB bytes as PNG into a writer (default compression, no filters chosen adaptively by
/// time, so output is deterministic).
fn encode_png(
    w: &mut dyn std::io::Write,
    width: u32,
    height: u32,
    rgb: &[u8],
) -> std::io::Result<()> {
    let mut encoder = png::Encoder::new(w, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .write_header()
        .and_then(|mut writer| writer.write_image_data(rgb))
        .map_err(std::io::Error::other)
}
