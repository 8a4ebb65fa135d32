//! Orthographic camera fitted to a bounding box.
//!
//! Screen convention used by the whole render module: pixel `(i, j)` covers the square
//! `[i, i+1) x [j, j+1)` with `x` to the right and `y` **down**; its centre is `(i + 0.5, j + 0.5)`.
//! Depth is the signed distance along the viewing direction from the fitted box centre, in world
//! units; smaller depth is nearer the viewer.

use glam::Vec3;

/// Default margin around the fitted box, as a fraction of the smaller image side.
pub const DEFAULT_MARGIN_FRACTION: f32 = 0.05;

/// A viewing direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    /// Isometric-style view from the front-right-top octant: looking along `(-1, 1, -1)`, Z up.
    Iso,
    /// Plan view looking down `-Z`; +X right, +Y up on screen.
    Top,
    /// Elevation looking along `+Y`; +X right, +Z up on screen.
    Front,
    /// Elevation looking along `-X`; +Y right, +Z up on screen.
    Side,
    /// Any direction `dir` (need not be normalised) with an approximate screen-up vector `up`.
    /// A zero `dir` falls back to [`View::Iso`]; an `up` parallel to `dir` is replaced by a
    /// perpendicular chosen deterministically.
    Custom {
        /// Viewing direction (from the eye into the scene).
        dir: Vec3,
        /// Approximate up direction on screen.
        up: Vec3,
    },
}

impl View {
    /// Viewing direction and approximate up vector (not necessarily orthogonal).
    fn dir_up(self) -> (Vec3, Vec3) {
        match self {
            View::Iso => (Vec3::new(-1.0, 1.0, -1.0), Vec3::Z),
            View::Top => (Vec3::NEG_Z, Vec3::Y),
            View::Front => (Vec3::Y, Vec3::Z),
            View::Side => (Vec3::NEG_X, Vec3::Z),
            View::Custom { dir, up } => {
                if dir.length_squared() > 0.0 && dir.is_finite() {
                    (dir, up)
                } else {
                    View::Iso.dir_up()
                }
            }
        }
    }
}

/// An orthographic camera: world point -> (pixel x, pixel y, depth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Screen-right unit vector in world space.
    pub right: Vec3,
    /// Screen-up unit vector in world space.
    pub up: Vec3,
    /// Viewing direction (unit, from eye into the scene).
    pub forward: Vec3,
    /// World point mapped to the image centre at depth 0.
    pub centre: Vec3,
    /// Pixels per world unit.
    pub scale: f32,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Depth extent of the fitted box (world units); used to size depth biases.
    pub depth_extent: f32,
}

impl Camera {
    /// Fit the box `[min, max]` into a `width` x `height` image for `view`, with the default margin
    /// ([`DEFAULT_MARGIN_FRACTION`] of the smaller side) on every side.
    pub fn fit(min: Vec3, max: Vec3, view: View, width: u32, height: u32) -> Camera {
        let margin = DEFAULT_MARGIN_FRACTION * width.min(height) as f32;
        Camera::fit_with_margin(min, max, view, width, height, margin)
    }

    /// Fit the box `[min, max]` for `view`, leaving `margin_px` pixels free on every side.
    ///
    /// The box's eight corners are projected onto the screen axes and the scale is the largest
    /// that keeps them all inside the image (orthographic projection, Foley et al., *Computer
    /// Graphics: Principles and Practice*, 2nd ed., §6.4). A degenerate box (a point) gets a scale of
    /// 1 pixel per unit.
    pub fn fit_with_margin(
        min: Vec3,
        max: Vec3,
        view: View,
        width: u32,
        height: u32,
        margin_px: f32,
    ) -> Camera {
        let (forward, right, up) = frame(view);
        let centre = 0.5 * (min + max);
        let (mut ex, mut ey, mut ez) = (0.0f32, 0.0f32, 0.0f32);
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            );
            let d = corner - centre;
            ex = ex.max(d.dot(right).abs());
            ey = ey.max(d.dot(up).abs());
            ez = ez.max(d.dot(forward).abs());
        }
        let avail_x = (width as f32 - 2.0 * margin_px).max(1.0) * 0.5;
        let avail_y = (height as f32 - 2.0 * margin_px).max(1.0) * 0.5;
        let sx = if ex > 0.0 {
            avail_x / ex
        } else {
            f32::INFINITY
        };
        let sy = if ey > 0.0 {
            avail_y / ey
        } else {
            f32::INFINITY
        };
        let mut scale = sx.min(sy);
        if !scale.is_finite() || scale <= 0.0 {
            scale = 1.0;
        }
        Camera {
            right,
            up,
            forward,
            centre,
            scale,
            width,
            height,
            depth_extent: 2.0 * ez,
        }
    }

    /// Project a world point to `(x_px, y_px, depth)`: continuous pixel coordinates (see the module
    /// docs for the convention) and depth in world units (smaller is nearer).
    ///
    /// Orthographic projection onto the camera frame (Foley et al. §6.4).
    pub fn project(&self, p: Vec3) -> (f32, f32, f32) {
        let d = p - self.centre;
        let x = 0.5 * self.width as f32 + self.scale * d.dot(self.right);
        let y = 0.5 * self.height as f32 - self.scale * d.dot(self.up);
        (x, y, d.dot(self.forward))
    }

    /// Unit direction towards the light used for Lambert shading: from the viewer, slightly from
    /// the upper left, so faces facing the camera are bright and tilted faces darker.
    pub fn light_dir(&self) -> Vec3 {
        (-self.forward + 0.45 * self.up - 0.3 * self.right).normalize()
    }
}

/// Orthonormal camera frame `(forward, right, up)` for a view (right = forward x up, right-handed).
fn frame(view: View) -> (Vec3, Vec3, Vec3) {
    let (dir, up_hint) = view.dir_up();
    let forward = dir.normalize();
    let mut right = forward.cross(up_hint);
    if right.length_squared() < 1e-12 || !right.is_finite() {
        // `up` parallel to `dir` (or zero): take a deterministic perpendicular.
        right = forward.any_orthonormal_vector();
    }
    let right = right.normalize();
    let up = right.cross(forward).normalize();
    (forward, right, up)
}
