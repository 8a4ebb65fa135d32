//! The share of each voxel a ball covers, for emitters whose total must not depend on where
//! their centre falls inside a voxel.
//!
//! Counting the voxels whose centres lie in a ball of radius one voxel gives 2 to 8 voxels
//! depending on the centre's sub-voxel position (Gauss's lattice-point problem: the count's
//! error is of the order of the sphere's surface), so an emitter feeding each counted voxel
//! emits up to 4x more at one position than at another, its centroid up to 0.35 voxel off
//! the centre. Here each voxel gets the volume of its intersection with the ball: 1 inside,
//! and where the sphere cuts it the midpoint rule in x and y over the ball's exact chord
//! length in z, these estimates scaled to make up the exact volume 4/3 pi r^3 with the whole
//! voxels. The total is then independent of the centre (within the grid), and the centroid
//! over the voxel centres within 0.04 voxel of it at radius 1.

use super::grid::VoxelField;
use glam::Vec3;

/// Sub-columns per voxel edge where the sphere cuts a voxel (the midpoint rule's resolution
/// in x and y: 32^2 columns per cut voxel, each column's chord exact in z).
const SUB: usize = 32;

/// `(voxel, covered volume in voxels^3)` of every voxel of `field` that a ball of `radius`
/// (voxels) centred at `centre` (continuous voxel coordinates) overlaps, in increasing voxel
/// order. Over a ball inside the grid the volumes sum to 4/3 pi radius^3 (to f32 rounding);
/// parts of the ball outside the grid are dropped.
pub fn ball_coverage(field: &VoxelField, centre: Vec3, radius: f32) -> Vec<(usize, f32)> {
    let dims = field.dims();
    let r = radius as f64;
    let c = centre.as_dvec3();
    let lo = (c - r).floor();
    let hi = (c + r).ceil();
    // Every voxel of the ball's bounding box, also off the grid, so that the scaling to the
    // exact volume does not depend on how much of the ball the grid holds. Voxels wholly
    // inside count 1 exactly; the cut ones' estimates take the rest of the exact volume.
    let mut cells: Vec<([i64; 3], f64, bool)> = Vec::new();
    let (mut whole, mut cut) = (0.0, 0.0);
    for z in lo.z as i64..hi.z as i64 {
        for y in lo.y as i64..hi.y as i64 {
            for x in lo.x as i64..hi.x as i64 {
                match cell_volume([x, y, z], c, r) {
                    Cover::Whole => {
                        whole += 1.0;
                        cells.push(([x, y, z], 1.0, false));
                    }
                    Cover::Cut(v) if v > 0.0 => {
                        cut += v;
                        cells.push(([x, y, z], v, true));
                    }
                    Cover::Cut(_) => {}
                }
            }
        }
    }
    if whole + cut == 0.0 {
        // A ball below the sub-grid's resolution: all of it in the voxel of its centre.
        let v = c.floor();
        cells.push(([v.x as i64, v.y as i64, v.z as i64], 1.0, true));
        cut = 1.0;
    }
    let exact = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let scale = if cut > 0.0 {
        (exact - whole).max(0.0) / cut
    } else {
        0.0
    };
    cells
        .into_iter()
        .filter(|(p, ..)| (0..3).all(|a| p[a] >= 0 && (p[a] as usize) < dims[a]))
        .map(|(p, v, cut)| {
            let i = field.index(p[0] as usize, p[1] as usize, p[2] as usize);
            (i, (if cut { v * scale } else { v }) as f32)
        })
        .collect()
}

/// How much of a voxel a ball covers.
enum Cover {
    /// All of it.
    Whole,
    /// The sphere cuts it (or misses it, 0): the covered volume's estimate (voxels^3).
    Cut(f64),
}

/// The part of the unit voxel at `corner` inside the ball (`c`, `r`): whole, none where the
/// voxel lies wholly outside, else the midpoint rule over [`SUB`]^2 columns of the length of
/// the ball's chord in each.
fn cell_volume(corner: [i64; 3], c: glam::DVec3, r: f64) -> Cover {
    let a = glam::DVec3::new(corner[0] as f64, corner[1] as f64, corner[2] as f64);
    let b = a + 1.0;
    // Nearest and farthest points of the voxel from the centre.
    let near = c.clamp(a, b);
    let far = glam::DVec3::select((c - a).cmpgt(b - c), a, b);
    if near.distance_squared(c) >= r * r {
        return Cover::Cut(0.0);
    }
    if far.distance_squared(c) <= r * r {
        return Cover::Whole;
    }
    // The chord of the ball through each sub-column, clipped to the voxel's z extent.
    let h = 1.0 / SUB as f64;
    let mut sum = 0.0;
    for j in 0..SUB {
        for i in 0..SUB {
            let dx = a.x + (i as f64 + 0.5) * h - c.x;
            let dy = a.y + (j as f64 + 0.5) * h - c.y;
            let q = r * r - dx * dx - dy * dy;
            if q > 0.0 {
                let half = q.sqrt();
                sum += ((c.z + half).min(b.z) - (c.z - half).max(a.z)).max(0.0);
            }
        }
    }
    Cover::Cut(sum * h * h)
}
