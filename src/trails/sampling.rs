//! How a sensor reads the field at its continuous position: the voxel it falls in, or the
//! trilinear interpolation of the eight voxel centres around it.

use super::sense::sample;
use crate::field::VoxelField;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// A sensor's reading of the field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Sampling {
    /// The value of the voxel the sensor lies in (Jones 2010's lattice sensors).
    #[default]
    Nearest,
    /// Trilinear interpolation between the eight voxel centres around the sensor, each
    /// reading -1 off the grid or outside the mask as [`Nearest`](Sampling::Nearest) does:
    /// a reading that varies continuously with the sensor's position and direction.
    Trilinear,
}

/// Field at continuous voxel position `p`, trilinearly interpolated between voxel centres
/// (at integer + 0.5); a corner off a non-periodic grid or masked reads -1, a periodic grid
/// wraps, as in [`sample`] (trilinear
/// interpolation on a regular grid: W. H. Press et al., "Numerical Recipes", 3rd ed., 2007,
/// sec. 3.6).
#[inline]
pub fn sample_trilinear(field: &VoxelField, p: Vec3) -> f32 {
    let q = p - Vec3::splat(0.5);
    let b = q.floor();
    let f = q - b;
    let mut s = 0.0;
    for k in 0..8u32 {
        let o = Vec3::new((k & 1) as f32, ((k >> 1) & 1) as f32, ((k >> 2) & 1) as f32);
        let w = Vec3::select(o.cmpgt(Vec3::ZERO), f, Vec3::ONE - f);
        let w = w.x * w.y * w.z;
        if w == 0.0 {
            continue;
        }
        // The corner's centre: `sample` reads the voxel it lies in.
        let c = b + o + Vec3::splat(0.5);
        s += w * sample(field, c);
    }
    s
}
