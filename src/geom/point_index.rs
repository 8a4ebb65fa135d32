//! A static k-d tree over 3D points (kiddo 6 immutable tree), for `f32` ([`glam::Vec3`]) or
//! `f64` ([`glam::DVec3`]) points: `PointIndex<Vec3>` or `PointIndex<DVec3>`.
//!
//! Every query returns its hits sorted by (distance, index), so sums over neighbour lists are
//! taken in the same order whatever the thread count or the tree's internal layout. Radii are
//! handed to kiddo squared (`SquaredEuclidean`); distances come back as plain Euclidean ones.
//! The tree is rebuilt, not updated, when points move; construction is serial, so its layout
//! is deterministic.

use glam::{DVec3, Vec3};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
use std::num::NonZeroUsize;

/// Why an index could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeomError {
    /// A point has a NaN or infinite coordinate.
    #[error("point {index} is not finite ({x}, {y}, {z})")]
    NonFinite {
        /// Index of the point in the input.
        index: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
        /// Its z coordinate.
        z: f64,
    },
    /// kiddo refused the input.
    #[error("cannot build the k-d tree: {0}")]
    Build(String),
}

/// One query hit: index into the points the index was built from, and Euclidean distance in
/// the points' units (m). `F` is the coordinate type (`f32` by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit<F = f32> {
    /// Index of the point.
    pub index: u32,
    /// Distance to the query point.
    pub distance: F,
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for glam::Vec3 {}
    impl Sealed for glam::DVec3 {}
}

/// A point type the index can hold: [`Vec3`] (f32) or [`DVec3`] (f64). Sealed; the methods are
/// the kiddo calls for that coordinate type.
pub trait IndexPoint: Copy + Send + Sync + sealed::Sealed + 'static {
    /// Coordinate type.
    type Scalar: Copy + Send + Sync + std::fmt::Debug + PartialEq + 'static;
    /// The kiddo tree over this coordinate type.
    type Tree: Send + Sync;
    /// Coordinates as f64 (for error messages).
    fn to_f64(self) -> [f64; 3];
    /// True when every coordinate is finite.
    fn finite(self) -> bool;
    /// Build the tree.
    fn tree(points: &[Self]) -> Result<Self::Tree, GeomError>;
    /// Points within `radius` (inclusive) of `q`, appended unsorted.
    fn within(tree: &Self::Tree, q: Self, radius: Self::Scalar, out: &mut Vec<Hit<Self::Scalar>>);
    /// The `k` nearest points to `q`, appended unsorted.
    fn nearest_n(tree: &Self::Tree, q: Self, k: NonZeroUsize, out: &mut Vec<Hit<Self::Scalar>>);
    /// The nearest point to `q`.
    fn nearest_one(tree: &Self::Tree, q: Self) -> Hit<Self::Scalar>;
    /// Sort hits by (distance, index).
    fn sort(hits: &mut [Hit<Self::Scalar>]);
}

/// One implementation for both float types (the body is the same; only the types differ).
macro_rules! index_point {
    ($point:ty, $float:ty) => {
        impl IndexPoint for $point {
            type Scalar = $float;
            type Tree = ImmutableKdTree<$float, 3>;
            fn to_f64(self) -> [f64; 3] {
                self.to_array().map(|c| c as f64)
            }
            fn finite(self) -> bool {
                self.is_finite()
            }
            fn tree(points: &[Self]) -> Result<Self::Tree, GeomError> {
                let raw: Vec<[$float; 3]> = points.iter().map(|p| p.to_array()).collect();
                ImmutableKdTree::new_from_slice(&raw)
                    .map_err(|e| GeomError::Build(format!("{e:?}")))
            }
            fn within(tree: &Self::Tree, q: Self, radius: $float, out: &mut Vec<Hit<$float>>) {
                let found = tree
                    .query(&q.to_array())
                    .within::<SquaredEuclidean<$float>>(radius * radius)
                    .unsorted()
                    .execute();
                out.extend(found.into_iter().map(|h| Hit {
                    index: h.item,
                    distance: h.distance.sqrt(),
                }));
            }
            fn nearest_n(tree: &Self::Tree, q: Self, k: NonZeroUsize, out: &mut Vec<Hit<$float>>) {
                let found = tree
                    .query(&q.to_array())
                    .nearest_n::<SquaredEuclidean<$float>>(k)
                    .execute();
                out.extend(found.into_iter().map(|h| Hit {
                    index: h.item,
                    distance: h.distance.sqrt(),
                }));
            }
            fn nearest_one(tree: &Self::Tree, q: Self) -> Hit<$float> {
                let h = tree
                    .query(&q.to_array())
                    .nearest_one::<SquaredEuclidean<$float>>()
                    .execute();
                Hit {
                    index: h.item,
                    distance: h.distance.sqrt(),
                }
            }
            fn sort(hits: &mut [Hit<$float>]) {
                hits.sort_unstable_by(|a, b| {
                    a.distance
                        .total_cmp(&b.distance)
                        .then(a.index.cmp(&b.index))
                });
            }
        }
    };
}

index_point!(Vec3, f32);
index_point!(DVec3, f64);

/// Points per parallel work chunk of [`PointIndex::all_nearest`]; fixed, so the split never
/// depends on the thread count, and results are merged in point order.
const CHUNK: usize = 4096;

/// A static k-d tree over points of type `P` ([`Vec3`] or [`DVec3`]).
pub struct PointIndex<P: IndexPoint = Vec3> {
    tree: Option<P::Tree>,
    len: usize,
}

impl<P: IndexPoint> Default for PointIndex<P> {
    fn default() -> Self {
        Self { tree: None, len: 0 }
    }
}

impl<P: IndexPoint> std::fmt::Debug for PointIndex<P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PointIndex")
            .field("len", &self.len)
            .finish()
    }
}

impl<P: IndexPoint> PointIndex<P> {
    /// Build from points (an empty slice gives an index that finds nothing); refuses
    /// non-finite points.
    pub fn build(points: &[P]) -> Result<Self, GeomError> {
        if let Some(index) = points.iter().position(|p| !p.finite()) {
            let [x, y, z] = points[index].to_f64();
            return Err(GeomError::NonFinite { index, x, y, z });
        }
        if points.is_empty() {
            return Ok(Self::default());
        }
        Ok(Self {
            tree: Some(P::tree(points)?),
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

    /// All points within `radius` (inclusive) of `q`, written to `out` (cleared first), sorted
    /// by (distance, index).
    pub fn within_into(&self, q: P, radius: P::Scalar, out: &mut Vec<Hit<P::Scalar>>) {
        out.clear();
        let Some(tree) = &self.tree else { return };
        P::within(tree, q, radius, out);
        P::sort(out);
    }

    /// All points within `radius` (inclusive) of `q`, sorted by (distance, index).
    pub fn within(&self, q: P, radius: P::Scalar) -> Vec<Hit<P::Scalar>> {
        let mut v = Vec::new();
        self.within_into(q, radius, &mut v);
        v
    }

    /// The `k` nearest points to `q` (fewer if the index holds fewer), sorted by (distance,
    /// index).
    pub fn nearest_n(&self, q: P, k: usize) -> Vec<Hit<P::Scalar>> {
        let mut v = Vec::new();
        let (Some(tree), Some(k)) = (&self.tree, NonZeroUsize::new(k.min(self.len))) else {
            return v;
        };
        P::nearest_n(tree, q, k, &mut v);
        P::sort(&mut v);
        v
    }

    /// The nearest point to `q`, if any.
    pub fn nearest_one(&self, q: P) -> Option<Hit<P::Scalar>> {
        Some(P::nearest_one(self.tree.as_ref()?, q))
    }

    /// For every point `i` of `points` (the points this index was built from), its `k` nearest
    /// other points, sorted by (distance, index); computed in parallel over fixed chunks and
    /// merged in point order.
    pub fn all_nearest(&self, points: &[P], k: usize) -> Vec<Vec<Hit<P::Scalar>>> {
        points
            .par_chunks(CHUNK)
            .enumerate()
            .flat_map_iter(|(c, chunk)| {
                chunk.iter().enumerate().map(move |(i, &p)| {
                    let me = (c * CHUNK + i) as u32;
                    let mut v = self.nearest_n(p, k + 1);
                    v.retain(|h| h.index != me);
                    v.truncate(k);
                    v
                })
            })
            .collect()
    }
}
