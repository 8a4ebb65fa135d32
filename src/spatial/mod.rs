//! KD-tree indices over 3D points (kiddo 6), with deterministic result order.
//!
//! Every query returns its hits sorted by (distance, index), so sums over neighbour lists are
//! taken in the same order whatever the thread count or the tree's internal layout
//! (DESIGN.md §3). Points are `f32` metres, like [`glam::Vec3`].

use glam::Vec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::num::NonZeroUsize;

/// Why an index could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpatialError {
    /// A point has a NaN or infinite coordinate.
    #[error("point {index} is not finite ({point})")]
    NonFinite {
        /// Index of the point in the input.
        index: usize,
        /// The point.
        point: Vec3,
    },
    /// kiddo refused the input.
    #[error("cannot build the KD-tree: {0}")]
    Build(String),
}

/// One query hit: index into the points the index was built from, and Euclidean distance (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Index of the point.
    pub index: u32,
    /// Distance to the query point, m.
    pub distance: f32,
}

/// A static KD-tree over points (rebuilt, not updated, when points move).
#[derive(Default)]
pub struct PointIndex {
    tree: Option<ImmutableKdTree<f32, 3>>,
    len: usize,
}

impl std::fmt::Debug for PointIndex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PointIndex")
            .field("len", &self.len)
            .finish()
    }
}

fn sort_hits(hits: &mut [Hit]) {
    hits.sort_unstable_by(|a, b| {
        a.distance
            .total_cmp(&b.distance)
            .then(a.index.cmp(&b.index))
    });
}

impl PointIndex {
    /// Build from points (an empty slice gives an index that finds nothing).
    pub fn build(points: &[Vec3]) -> Result<Self, SpatialError> {
        if let Some(index) = points.iter().position(|p| !p.is_finite()) {
            return Err(SpatialError::NonFinite {
                index,
                point: points[index],
            });
        }
        if points.is_empty() {
            return Ok(Self::default());
        }
        let arr: Vec<[f32; 3]> = points.iter().map(|p| p.to_array()).collect();
        let tree = ImmutableKdTree::new_from_slice(&arr)
            .map_err(|e| SpatialError::Build(format!("{e:?}")))?;
        Ok(Self {
            tree: Some(tree),
            len: points.len(),
        })
    }
    /// Number of indexed points.
    pub fn len(&self) -> usize {
        self.len
    }
    /// True when no points are indexed.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// All points within `radius` (inclusive) of `q`, appended to `out` (cleared first),
    /// sorted by (distance, index).
    pub fn within_into(&self, q: Vec3, radius: f32, out: &mut Vec<Hit>) {
        out.clear();
        let Some(tree) = &self.tree else { return };
        let found = tree
            .query(&q.to_array())
            .within::<SquaredEuclidean<f32>>(radius * radius)
            .unsorted()
            .execute();
        out.extend(found.into_iter().map(|h| Hit {
            index: h.item,
            distance: h.distance.sqrt(),
        }));
        sort_hits(out);
    }
    /// All points within `radius` of `q`, sorted by (distance, index).
    pub fn within(&self, q: Vec3, radius: f32) -> Vec<Hit> {
        let mut v = Vec::new();
        self.within_into(q, radius, &mut v);
        v
    }
    /// The `k` nearest points to `q`, sorted by (distance, index).
    pub fn nearest_n(&self, q: Vec3, k: usize) -> Vec<Hit> {
        let (Some(tree), Some(k)) = (&self.tree, NonZeroUsize::new(k)) else {
            return Vec::new();
        };
        let mut v: Vec<Hit> = tree
            .query(&q.to_array())
            .nearest_n::<SquaredEuclidean<f32>>(k)
            .execute()
            .into_iter()
            .map(|h| Hit {
                index: h.item,
                distance: h.distance.sqrt(),
            })
            .collect();
        sort_hits(&mut v);
        v
    }
    /// The nearest point to `q`, if any.
    pub fn nearest_one(&self, q: Vec3) -> Option<Hit> {
        let tree = self.tree.as_ref()?;
        let h = tree
            .query(&q.to_array())
            .nearest_one::<SquaredEuclidean<f32>>()
            .execute();
        Some(Hit {
            index: h.item,
            distance: h.distance.sqrt(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Vec<Vec3> {
        let mut v = Vec::new();
        for i in 0..5 {
            for j in 0..5 {
                v.push(Vec3::new(i as f32, j as f32, 0.0));
            }
        }
        v
    }

    #[test]
    fn radius_query_matches_brute_force_in_order() {
        let pts = grid();
        let idx = PointIndex::build(&pts).unwrap();
        let q = Vec3::new(2.0, 2.0, 0.0);
        let hits = idx.within(q, 1.0);
        // Centre plus its four axis neighbours at exactly 1.0 (inclusive), ties by index.
        let got: Vec<u32> = hits.iter().map(|h| h.index).collect();
        assert_eq!(got, vec![12, 7, 11, 13, 17]);
        let brute = pts.iter().filter(|p| p.distance(q) <= 1.0).count();
        assert_eq!(hits.len(), brute);
    }

    #[test]
    fn knn_and_nearest() {
        let pts = grid();
        let idx = PointIndex::build(&pts).unwrap();
        let n = idx.nearest_n(Vec3::new(0.1, 0.0, 0.0), 3);
        assert_eq!(n[0].index, 0);
        assert!((n[0].distance - 0.1).abs() < 1e-6);
        assert_eq!(n.len(), 3);
        assert_eq!(idx.nearest_one(Vec3::new(3.9, 4.2, 1.0)).unwrap().index, 24);
        assert!(
            PointIndex::build(&[])
                .unwrap()
                .within(Vec3::ZERO, 1.0)
                .is_empty()
        );
        assert!(PointIndex::build(&[Vec3::NAN]).is_err());
    }
}
