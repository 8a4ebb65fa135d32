//! Uniform voxel grid over the points, the spatial index of the paper (Bernardini et al. 1999,
//! sec. 5: "a regular grid of cubic cells ... so that all candidates for a query lie in nearby
//! cells": constant work per query on evenly spaced clouds).
//!
//! Points are counting-sorted by cell (x fastest, stable, so each cell keeps index order) and
//! their positions copied into that order, so a query scans one contiguous slice per (y, z)
//! row of cells. Query results come in that fixed order, independent of threads.

use glam::DVec3;

/// Cells allowed per point before the cell side is enlarged (bounds memory on sparse,
/// elongated clouds).
const MAX_CELLS_PER_POINT: f64 = 8.0;

/// Relative widening of a query radius (and absolute, in cells) that covers the rounding of
/// cell coordinates and chords, so a query never misses a point within its radius.
const ROUNDING_MARGIN: f64 = 1e-9;

/// A uniform grid over a fixed point set.
pub struct Grid {
    origin: DVec3,
    inv_h: f64,
    dims: [usize; 3],
    /// Offset of each cell's first point in `points` (`cells + 1` entries).
    starts: Vec<u32>,
    /// The points in cell order with their original indices.
    points: Vec<Entry>,
}

/// A point of the grid and its original index, together in 32 bytes: a scan reads one
/// sequential stream, and no entry straddles a 64-byte cache line (a 24-byte position does in
/// three of eight places).
#[derive(Clone, Copy)]
#[repr(C, align(32))]
struct Entry {
    p: DVec3,
    id: u32,
}

impl Grid {
    /// Index `points` in cells of side `cell` (model units; enlarged if the grid would have
    /// more than MAX_CELLS_PER_POINT cells per point). Points must be finite.
    pub fn new(points: &[DVec3], cell: f64) -> Self {
        use rayon::prelude::*;
        let (lo, hi) = bounds(points);
        let (lo, hi) = if points.is_empty() {
            (DVec3::ZERO, DVec3::ZERO)
        } else {
            (lo, hi)
        };
        let extent = hi - lo;
        let mut h = cell
            .max(1e-12 * extent.max_element())
            .max(f64::MIN_POSITIVE);
        let count = |h: f64| extent.to_array().map(|e| (e / h).floor() as usize + 1);
        let cap = MAX_CELLS_PER_POINT * points.len().max(1) as f64;
        let mut dims = count(h);
        while dims.iter().map(|&d| d as f64).product::<f64>() > cap {
            h *= 1.25;
            dims = count(h);
        }
        let inv_h = 1.0 / h;
        let cells = dims[0] * dims[1] * dims[2];
        let cell_of = |p: DVec3| {
            let c = ((p - lo) * inv_h).to_array();
            let at = |k: usize| (c[k] as usize).min(dims[k] - 1);
            at(0) + dims[0] * (at(1) + dims[1] * at(2))
        };
        let keys: Vec<u32> = points
            .par_iter()
            .with_min_len(4096)
            .map(|&p| cell_of(p) as u32)
            .collect();
        let mut starts = vec![0u32; cells + 1];
        for &k in &keys {
            starts[k as usize + 1] += 1;
        }
        for c in 0..cells {
            starts[c + 1] += starts[c];
        }
        let mut fill = starts.clone();
        let mut sorted = vec![
            Entry {
                p: DVec3::ZERO,
                id: 0
            };
            points.len()
        ];
        for (i, &k) in keys.iter().enumerate() {
            let at = fill[k as usize] as usize;
            fill[k as usize] += 1;
            sorted[at] = Entry {
                p: points[i],
                id: i as u32,
            };
        }
        Self {
            origin: lo,
            inv_h,
            dims,
            starts,
            points: sorted,
        }
    }

    /// Call `f(index, position)` for every point in the cells that meet the ball of radius
    /// `radius` about `q` (a superset of the points within `radius`), in the grid's fixed order
    /// (z, then y, then x of the cells).
    ///
    /// Distances are taken in cell units, t = (p - origin) / h computed exactly as when the
    /// points were sorted into cells, so a point of cell c has t in [c, c + 1) with no rounding
    /// slack. A (y, z) row of cells farther than the radius is skipped and the others scan only
    /// the chord of the ball at the row's nearest point; the radius is widened by a relative
    /// 1e-9 (plus 1e-9 cell) against the rounding of t and of the chord.
    #[inline]
    pub fn for_each_near(&self, q: DVec3, radius: f64, mut f: impl FnMut(u32, DVec3)) {
        let t = (q - self.origin) * self.inv_h;
        let reach = radius * self.inv_h * (1.0 + ROUNDING_MARGIN) + ROUNDING_MARGIN;
        let reach2 = reach * reach;
        let (Some((x0, x1)), Some((y0, y1)), Some((z0, z1))) = (
            self.span(0, t.x, reach),
            self.span(1, t.y, reach),
            self.span(2, t.z, reach),
        ) else {
            return;
        };
        let (x0, x1) = (x0 as i32, x1 as i32);
        for z in z0..=z1 {
            let left_z = reach2 - gap(z, t.z).powi(2);
            if left_z < 0.0 {
                continue;
            }
            for y in y0..=y1 {
                let left = left_z - gap(y, t.y).powi(2);
                if left < 0.0 {
                    continue;
                }
                // the chord; truncation is the floor where it matters (the cube's span clips
                // negative values)
                let w = left.sqrt();
                let lo = ((t.x - w) as i32).max(x0);
                let hi = ((t.x + w) as i32).min(x1);
                if lo > hi {
                    continue;
                }
                let row = self.dims[0] * (y + self.dims[1] * z);
                let a = self.starts[row + lo as usize] as usize;
                let b = self.starts[row + hi as usize + 1] as usize;
                for e in &self.points[a..b] {
                    f(e.id, e.p);
                }
            }
        }
    }

    /// Cell range `[lo, hi]` along axis `k` covering `[t - w, t + w]` (cell units), `None` if
    /// it misses the grid. The float-to-integer casts saturate (negative to 0), which is the
    /// floor for the non-negative values that matter.
    #[inline]
    fn span(&self, k: usize, t: f64, w: f64) -> Option<(usize, usize)> {
        let hi = t + w;
        if hi < 0.0 {
            return None;
        }
        let lo = (t - w) as usize;
        let hi = (hi as usize).min(self.dims[k] - 1);
        (lo <= hi).then_some((lo, hi))
    }

    /// Call `f(index)` for every point within `radius` of `q` (inclusive), in the grid's
    /// fixed order.
    pub fn for_each_within(&self, q: DVec3, radius: f64, mut f: impl FnMut(u32)) {
        let r2 = radius * radius;
        self.for_each_near(q, radius, |id, p| {
            if p.distance_squared(q) <= r2 {
                f(id);
            }
        });
    }

    /// Indices of all points within `radius` of `q` into `out` (cleared first), sorted by index.
    pub fn within_into(&self, q: DVec3, radius: f64, out: &mut Vec<u32>) {
        out.clear();
        self.for_each_within(q, radius, |i| out.push(i));
        out.sort_unstable();
    }

    /// The `k` points nearest to `q` other than point `skip` (pass `u32::MAX` to skip none),
    /// as (index, Euclidean distance in model units) into `out` (cleared first), sorted by
    /// (distance, index): fewer only if the grid holds fewer. Exact: the points within a
    /// radius are gathered, the radius (from `start`, or one cell side if `start` is not
    /// positive) doubling until at least `k` are found, and every point left out is farther
    /// than all of them; of equally distant points at the k-th place the lower indices are
    /// kept. `start` changes the work, never the result.
    pub fn nearest_into(
        &self,
        q: DVec3,
        k: usize,
        skip: u32,
        start: f64,
        out: &mut Vec<(u32, f64)>,
    ) {
        out.clear();
        let n = self.points.len();
        let others = n - usize::from((skip as usize) < n);
        let want = k.min(others);
        if want == 0 {
            return;
        }
        let side = 1.0 / self.inv_h;
        let mut r = if start > 0.0 { start } else { side };
        loop {
            out.clear();
            let r2 = r * r;
            self.for_each_near(q, r, |id, p| {
                let d2 = p.distance_squared(q);
                if d2 <= r2 && id != skip {
                    out.push((id, d2));
                }
            });
            if out.len() >= want {
                break;
            }
            r = (2.0 * r).max(side);
        }
        let closer = |a: &(u32, f64), b: &(u32, f64)| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0));
        if out.len() > want {
            out.select_nth_unstable_by(want - 1, closer);
            out.truncate(want);
        }
        for h in out.iter_mut() {
            h.1 = h.1.sqrt();
        }
        out.sort_unstable_by(closer);
    }

    /// A cell side (model units) for nearest-neighbour queries on `points` with no spacing
    /// known yet: the side of a cube holding one point if they filled their bounding box,
    /// or, for a flat box, of a square holding one point of its largest face. On a surface
    /// sample a cell then holds a few points and a query for a dozen neighbours scans a few
    /// cells.
    pub fn neighbour_cell(points: &[DVec3]) -> f64 {
        let (lo, hi) = bounds(points);
        let n = points.len().max(1) as f64;
        let mut e = (hi - lo).max(DVec3::ZERO).to_array();
        e.sort_unstable_by(f64::total_cmp);
        let volume = (e[0] * e[1] * e[2] / n).cbrt();
        let face = (e[1] * e[2] / n).sqrt();
        volume.max(face)
    }
}

/// Lower and upper corners of the bounding box of `points` (infinite when empty); in
/// parallel (minima and maxima are exact in any order).
fn bounds(points: &[DVec3]) -> (DVec3, DVec3) {
    use rayon::prelude::*;
    let empty = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    points
        .par_iter()
        .with_min_len(4096)
        .fold(|| empty, |(lo, hi), p| (lo.min(*p), hi.max(*p)))
        .reduce(|| empty, |a, b| (a.0.min(b.0), a.1.max(b.1)))
}

/// Distance (cell units) from coordinate `a` to the cell slab [c, c + 1) (cells number fewer
/// than 2^32: the grid's offsets are `u32`).
#[inline]
fn gap(c: usize, a: f64) -> f64 {
    let c = c as u32 as f64;
    let below = c - a;
    let g = if below > 0.0 { below } else { a - c - 1.0 };
    if g > 0.0 { g } else { 0.0 }
}
