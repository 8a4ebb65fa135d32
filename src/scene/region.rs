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
    /// Check sizes are positive and finite.
    pub fn validate(&self) -> Result<(), String> {
        match *self {
            Region::Box { min, max } => {
                if min.iter().chain(&max).any(|v| !v.is_finite()) {
                    return Err("box corners must be finite".into());
                }
                if (0..3).any(|i| min[i] > max[i]) {
                    return Err(format!("box min {min:?} must not exceed max {max:?}"));
                }
                Ok(())
            }
            Region::Sphere { center, radius } => {
                if center.iter().any(|v| !v.is_finite()) || !radius.is_finite() || radius <= 0.0 {
                    return Err(format!(
                        "sphere needs a finite centre and a radius > 0 (got {radius})"
                    ));
                }
                Ok(())
            }
            Region::Field => Ok(()),
        }
    }
}
