//! Geometry kernels shared by every domain (trails, planes, mesh, FE), one file per kernel:
//!
//! - [`point_index`]: the k-d tree over 3D points ([`PointIndex`], f32 or f64 points, kiddo
//!   underneath) whose query results come sorted by (distance, index), so sums over neighbour
//!   lists never depend on the tree layout or the thread count.
//! - [`eigen`]: eigenvalues and eigenvectors of a symmetric 3x3 matrix (cyclic Jacobi).
//! - [`normal`]: the least-squares plane of a neighbourhood (PCA normal estimation).
//! - [`orient`]: consistent normal orientation by minimum-spanning-tree propagation over the
//!   k-nearest-neighbour graph.
//! - [`union_find`]: disjoint sets with a deterministic representative.
//! - [`closest_point`]: the point of a triangle closest to a point.
//! - [`surface_nets`]: the iso level of a scalar grid as a closed triangle mesh (naive
//!   surface nets, one vertex per sheet of a cell: [`surface_nets_sheets`]);
//!   [`surface_nets_sparse`]: the same on a sparse grid of listed blocks.
//!
//! The kernels are pure functions of their inputs; the stages call them, the kernels know
//! nothing of the ECS.

pub mod closest_point;
pub mod eigen;
pub mod normal;
pub mod orient;
pub mod point_index;
pub mod surface_nets;
pub mod surface_nets_sheets;
pub mod surface_nets_sparse;
pub mod union_find;

pub use closest_point::closest_point_on_triangle;
pub use eigen::{scatter, symmetric_eigen};
pub use normal::{PlaneFit, fit_plane};
pub use orient::{orient_normals, riemannian_graph};
pub use point_index::{GeomError, Hit, IndexPoint, PointIndex};
pub use surface_nets::{GridError, Inside, IsoSurface, ScalarGrid, surface_nets};
pub use union_find::UnionFind;
