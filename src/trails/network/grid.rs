//! Geometry of the dense voxel field the analysis reads: dimensions, origin and voxel size.
//!
//! Internally the analysis works in *voxel coordinates*: voxel `(i, j, k)` has its centre at
//! `(i + 0.5, j + 0.5, k + 0.5)`, and a world point is `origin + v * voxel_size`.

use glam::DVec3;

/// The 26 neighbour offsets of a voxel, in a fixed order (z slowest, x fastest).
pub const OFFSETS26: [[i64; 3]; 26] = offsets26();

const fn offsets26() -> [[i64; 3]; 26] {
    let mut out = [[0i64; 3]; 26];
    let mut n = 0;
    let mut k = 0;
    while k < 27 {
        if k != 13 {
            out[n] = [
                (k % 3) as i64 - 1,
                ((k / 3) % 3) as i64 - 1,
                (k / 9) as i64 - 1,
            ];
            n += 1;
        }
        k += 1;
    }
    out
}

/// A dense voxel grid, x fastest: `index = x + nx * (y + ny * z)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Voxel counts `[nx, ny, nz]`.
    pub dims: [usize; 3],
    /// World position of the grid's corner (metres).
    pub origin: DVec3,
    /// Edge length of one voxel (metres).
    pub voxel_size: f64,
}

impl Grid {
    /// Number of voxels.
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Whether the grid has no voxel.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Linear index of voxel `(x, y, z)`.
    pub fn index(&self, x: usize, y: usize, z: usize) -> usize {
        x + self.dims[0] * (y + self.dims[1] * z)
    }

    /// Voxel `(x, y, z)` of a linear index.
    pub fn coords(&self, index: usize) -> [usize; 3] {
        let [nx, ny, _] = self.dims;
        [index % nx, (index / nx) % ny, index / (nx * ny)]
    }

    /// Linear index of the neighbour at `offset`, or `None` outside the grid.
    pub fn neighbour(&self, c: [usize; 3], offset: [i64; 3]) -> Option<usize> {
        let mut n = [0usize; 3];
        for a in 0..3 {
            let v = c[a] as i64 + offset[a];
            if v < 0 || v >= self.dims[a] as i64 {
                return None;
            }
            n[a] = v as usize;
        }
        Some(self.index(n[0], n[1], n[2]))
    }

    /// Centre of voxel `c` in voxel coordinates.
    pub fn centre(c: [usize; 3]) -> DVec3 {
        DVec3::new(c[0] as f64 + 0.5, c[1] as f64 + 0.5, c[2] as f64 + 0.5)
    }

    /// World point (metres) to voxel coordinates.
    pub fn to_voxel(self, p: DVec3) -> DVec3 {
        (p - self.origin) / self.voxel_size
    }

    /// Voxel coordinates to a world point (metres).
    pub fn to_world(self, v: DVec3) -> DVec3 {
        self.origin + v * self.voxel_size
    }

    /// Linear indices of the voxels whose centre lies within `radius` (voxel units) of `centre`
    /// (voxel coordinates), in index order.
    pub fn voxels_within(&self, centre: DVec3, radius: f64) -> Vec<usize> {
        let mut out = Vec::new();
        let lo = |a: usize| ((centre[a] - radius - 0.5).floor().max(0.0)) as usize;
        let hi = |a: usize| {
            let h = (centre[a] + radius - 0.5).ceil();
            if h < 0.0 {
                0
            } else {
                (h as usize + 1).min(self.dims[a])
            }
        };
        let r2 = radius * radius;
        for z in lo(2)..hi(2) {
            for y in lo(1)..hi(1) {
                for x in lo(0)..hi(0) {
                    if Self::centre([x, y, z]).distance_squared(centre) <= r2 {
                        out.push(self.index(x, y, z));
                    }
                }
            }
        }
        out
    }
}
