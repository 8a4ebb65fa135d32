//! Radius and k-nearest-neighbour queries on a point cloud (kiddo 6 immutable k-d tree).
//!
//! Distances handed to kiddo are squared (`SquaredEuclidean`), so radius `r` is queried as `r * r`.
//! Every result list is sorted by (distance, index) or by index so that the order never depends
//! on the tree layout or on threads.

use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
use std::num::NonZeroUsize;

/// Points per parallel work chunk; results are merged in chunk order.
const CHUNK: usize = 4096;

/// A k-d tree over a fixed point set.
pub struct PointIndex {
    tree: ImmutableKdTree<f64, 3>,
    len: usize,
}

impl PointIndex {
    /// Build the tree (serial construction: deterministic layout).
    pub fn new(points: &[DVec3]) -> Self {
        let raw: Vec<[f64; 3]> = points.iter().map(|p| p.to_array()).collect();
        let tree = ImmutableKdTree::new_from_slice(&raw).expect("finite points build a k-d tree");
        Self {
            tree,
            len: points.len(),
        }
    }

    /// Number of indexed points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True if empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Indices of all points within distance `radius` of `q` (inclusive), sorted by index.
    pub fn within(&self, q: DVec3, radius: f64) -> Vec<u32> {
        let mut v: Vec<u32> = self
            .tree
            .query(&q.to_array())
            .within::<SquaredEuclidean<f64>>(radius * radius)
            .unsorted()
            .execute()
            .into_iter()
            .map(|r| r.item)
            .collect();
        v.sort_unstable();
        v
    }

    /// The `k` nearest points to `q` as (index, distance), by distance then index.
    pub fn nearest(&self, q: DVec3, k: usize) -> Vec<(u32, f64)> {
        let Some(k) = NonZeroUsize::new(k.min(self.len)) else {
            return Vec::new();
        };
        let mut v: Vec<(u32, f64)> = self
            .tree
            .query(&q.to_array())
            .nearest_n::<SquaredEuclidean<f64>>(k)
            .execute()
            .into_iter()
            .map(|r| (r.item, r.distance.sqrt()))
            .collect();
        v.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        v
    }

    /// For every point, its `k` nearest other points (by distance, then index), in parallel
    /// chunks merged in point order.
    pub fn all_nearest(&self, points: &[DVec3], k: usize) -> Vec<Vec<(u32, f64)>> {
        points
            .par_chunks(CHUNK)
            .enumerate()
            .flat_map_iter(|(c, chunk)| {
                chunk.iter().enumerate().map(move |(i, &p)| {
                    let me = (c * CHUNK + i) as u32;
                    let mut v = self.nearest(p, k + 1);
                    v.retain(|&(j, _)| j != me);
                    v.truncate(k);
                    v
                })
            })
            .collect()
    }
}
