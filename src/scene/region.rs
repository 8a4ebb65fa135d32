//! Regions of space used by spawners, cues and masks (world coordinates, metres).

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// A region of space in world coordinates (metres).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum Region {
    /// Axis-aligned box between two corners, metres.
    Box {
        /// Minimum corner, m.
        min: [f32; 3],
        /// Maximum corner, m.
        max: [f32; 3],
    },
    /// Ball, metres.
    Sphere {
        /// Centre, m.
        center: [f32; 3],
        /// Radius, m.
        radius: f32,
    },
    /// The whole voxel field.
    #[default]
    Field,
}

impl Region {
    /// Whether `p` (metres) lies inside; `Field` contains everything.
    pub fn contains(&self, p: Vec3) -> bool {
        match *self {
            Region::Box { min, max } => {
                p.cmpge(Vec3::from(min)).all() && p.cmple(Vec3::from(max)).all()
            }
            Region::Sphere { center, radius } => {
                p.distance_squared(Vec3::from(center)) <= radius * radius
            }
            Region::Field => true,
        }
    }
    /// Bounding box (min, max), clipped to `field` bounds for `Field`.
    pub fn bounds(&self, field: (Vec3, Vec3)) -> (Vec3, Vec3) {
        match *self {
            Region::Box { min, max } => (Vec3::from(min), Vec3::from(max)),
            Region::Sphere { center, radius } => {
                (Vec3::from(center) - radius, Vec3::from(center) + radius)
            }
            Region::Field => field,
        }
    }
    /// Check sizes are positive and finite. A message starts with the path of the offending
    /// value inside the region (`min.y`, `center.x`, `radius`), so the scene parser can put the
    /// caret under that very component; callers put their field's name in front
    /// (`region.center.x`).
    pub fn validate(&self) -> Result<(), String> {
        match *self {
            Region::Box { min, max } => {
                finite3("min", min)?;
                finite3("max", max)?;
                if let Some(i) = (0..3).find(|&i| min[i] > max[i]) {
                    let c = AXES[i];
                    return Err(format!(
                        "max.{c} must not be below min.{c} (got min {min:?}, max {max:?})"
                    ));
                }
                Ok(())
            }
            Region::Sphere { center, radius } => {
                finite3("center", center)?;
                if !(radius.is_finite() && radius > 0.0) {
                    return Err(format!(
                        "radius must be a finite length > 0 m (got {radius})"
                    ));
                }
                Ok(())
            }
            Region::Field => Ok(()),
        }
    }
}

/// Component names of a point, for messages.
pub(crate) const AXES: [char; 3] = ['x', 'y', 'z'];

/// `name.x` (or `.y`, `.z`) must be finite: the first component that is not, as an error
/// naming it (`center.y must be a finite number (got NaN)`).
pub(crate) fn finite3(name: &str, p: [f32; 3]) -> Result<(), String> {
    match p.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(format!(
            "{name}.{} must be a finite number (got {})",
            AXES[i], p[i]
        )),
        None => Ok(()),
    }
}
