//! The voxel field resource: a dense, double-buffered f32 grid of chemo-attractant.

use super::spec::FieldSpec;
use crate::scene::Region;
use bevy_ecs::prelude::*;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Bytes the engine allocates per voxel: two f32 buffers, a mask byte and the occupancy bit
/// (counted as a byte).
pub const BYTES_PER_VOXEL: u64 = 10;

/// What the faces of the grid do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Boundary {
    /// No flux: nothing crosses the faces (total conserved without evaporation).
    #[default]
    Closed,
    /// Outside is held at zero: attractant leaks out.
    Absorbing,
    /// Opposite faces are joined (a 3-torus).
    Periodic,
}

/// The chemo-attractant field.
///
/// Layout: `index = x + nx * (y + ny * z)` (x fastest). Voxel `(i, j, k)` spans
/// `origin + [i, i+1) * voxel_size` in world metres; agents use continuous voxel coordinates
/// in `[0, n)` per axis.
#[derive(Resource, Debug, Clone)]
pub struct VoxelField {
    dims: [usize; 3],
    voxel_size: f32,
    origin: Vec3,
    boundary: Boundary,
    pub(crate) data: Vec<f32>,
    pub(crate) back: Vec<f32>,
    inside: Option<Vec<bool>>,
}

impl VoxelField {
    /// A zero field.
    pub fn new(dims: [usize; 3], voxel_size: f32, origin: Vec3, boundary: Boundary) -> Self {
        let n = dims[0] * dims[1] * dims[2];
        Self {
            dims,
            voxel_size,
            origin,
            boundary,
            data: vec![0.0; n],
            back: vec![0.0; n],
            inside: None,
        }
    }
    /// Build from a scene's `field:` section (mask rasterised at voxel centres).
    pub fn from_spec(spec: &FieldSpec) -> Self {
        let mut f = Self::new(
            spec.dims,
            spec.voxel_size,
            Vec3::from(spec.origin),
            spec.boundary,
        );
        if !spec.mask.is_empty() {
            let mut inside = vec![false; f.len()];
            for (i, v) in inside.iter_mut().enumerate() {
                let c = f.voxel_centre(i);
                *v = spec.mask.iter().any(|r| r.contains(c));
            }
            f.inside = Some(inside);
        }
        f
    }
    /// Voxels along X, Y, Z.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }
    /// Voxel edge, metres.
    pub fn voxel_size(&self) -> f32 {
        self.voxel_size
    }
    /// Minimum corner, metres.
    pub fn origin(&self) -> Vec3 {
        self.origin
    }
    /// Boundary policy.
    pub fn boundary(&self) -> Boundary {
        self.boundary
    }
    /// Number of voxels.
    pub fn len(&self) -> usize {
        self.data.len()
    }
    /// True for a grid without voxels (never built by the engine).
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// Current values.
    pub fn values(&self) -> &[f32] {
        &self.data
    }
    /// Current values, writable (deposits, emitters).
    pub fn values_mut(&mut self) -> &mut [f32] {
        &mut self.data
    }
    /// Linear index of voxel `(x, y, z)`.
    #[inline]
    pub fn index(&self, x: usize, y: usize, z: usize) -> usize {
        x + self.dims[0] * (y + self.dims[1] * z)
    }
    /// Voxel `(x, y, z)` of a linear index.
    #[inline]
    pub fn coords(&self, i: usize) -> [usize; 3] {
        let nx = self.dims[0];
        let ny = self.dims[1];
        [i % nx, (i / nx) % ny, i / (nx * ny)]
    }
    /// Linear index of the voxel containing continuous voxel coordinates `p`, if inside the grid.
    #[inline]
    pub fn index_of(&self, p: Vec3) -> Option<usize> {
        if p.x < 0.0 || p.y < 0.0 || p.z < 0.0 {
            return None;
        }
        // Through `u32`: the truncation of `as usize` below 2^32 (and saturated above it, off
        // any grid of fewer than 2^32 voxels per axis) in about half the instructions (8 not
        // 15 per axis on x86-64, which converts floats to signed integers only).
        let (x, y, z) = (
            p.x as u32 as usize,
            p.y as u32 as usize,
            p.z as u32 as usize,
        );
        (x < self.dims[0] && y < self.dims[1] && z < self.dims[2]).then(|| self.index(x, y, z))
    }
    /// Whether voxel `i` is inside the domain mask (always true without a mask).
    #[inline]
    pub fn is_inside(&self, i: usize) -> bool {
        self.inside.as_ref().is_none_or(|m| m[i])
    }
    /// The domain mask, if any (true = inside).
    pub fn mask(&self) -> Option<&[bool]> {
        self.inside.as_deref()
    }
    /// World position (metres) of continuous voxel coordinates.
    #[inline]
    pub fn to_world(&self, p: Vec3) -> Vec3 {
        self.origin + p * self.voxel_size
    }
    /// Continuous voxel coordinates of a world position (metres).
    #[inline]
    pub fn to_voxel(&self, w: Vec3) -> Vec3 {
        (w - self.origin) / self.voxel_size
    }
    /// World centre of voxel `i`.
    pub fn voxel_centre(&self, i: usize) -> Vec3 {
        let [x, y, z] = self.coords(i);
        self.to_world(Vec3::new(x as f32, y as f32, z as f32) + 0.5)
    }
    /// World bounds (min, max corner), metres.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let d = Vec3::new(
            self.dims[0] as f32,
            self.dims[1] as f32,
            self.dims[2] as f32,
        );
        (self.origin, self.origin + d * self.voxel_size)
    }
    /// Indices of voxels whose centres lie in `region`, in increasing order.
    pub fn voxels_in(&self, region: &Region) -> Vec<usize> {
        let (lo, hi) = region.bounds(self.bounds());
        let a = self.to_voxel(lo).floor().max(Vec3::ZERO);
        let b = self.to_voxel(hi).ceil();
        let mut out = Vec::new();
        for z in a.z as usize..(b.z as usize).min(self.dims[2]) {
            for y in a.y as usize..(b.y as usize).min(self.dims[1]) {
                for x in a.x as usize..(b.x as usize).min(self.dims[0]) {
                    let i = self.index(x, y, z);
                    if region.contains(self.voxel_centre(i)) {
                        out.push(i);
                    }
                }
            }
        }
        out
    }
    /// Sum of all values, accumulated in f64 over fixed 64 Ki-voxel chunks merged in order
    /// (the same bits for any thread count).
    pub fn total(&self) -> f64 {
        use rayon::prelude::*;
        let parts: Vec<f64> = self
            .data
            .par_chunks(1 << 16)
            .map(|c| c.iter().map(|&v| v as f64).sum())
            .collect();
        parts.iter().sum()
    }
    /// Zero the voxels outside the domain mask (they absorb).
    pub(crate) fn apply_mask(&mut self) {
        if let Some(m) = &self.inside {
            for (v, &inside) in self.data.iter_mut().zip(m) {
                if !inside {
                    *v = 0.0;
                }
            }
        }
    }
}
