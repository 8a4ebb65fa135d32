//! Normal estimation and orientation repair for point clouds, on the shared kernels of
//! [`crate::geom`]:
//!
//! - Estimation: the normal of a point is the eigenvector of the smallest eigenvalue of the
//!   covariance of it and its k nearest neighbours ([`crate::geom::fit_plane`]; Hoppe, DeRose,
//!   Duchamp, McDonald & Stuetzle, "Surface reconstruction from unorganized points",
//!   SIGGRAPH 1992, §3.2).
//! - Orientation: [`crate::geom::orient_normals`] (Hoppe et al. 1992, §3.3).
//!
//! In a scene the planes stage (`PlaneCloud`) orients the normals; the mesh stage then keeps
//! them. `deep-trails mesh` on a file orients here, when the check finds them inconsistent.

use crate::geom::{Hit, fit_plane};
use glam::DVec3;

/// Neighbours for estimation, orientation and the consistency check.
pub const NORMAL_NEIGHBOURS: usize = 12;

/// Share of k-NN pairs whose normals point apart (dot < 0) in a cloud judged inconsistent.
pub const INCONSISTENT_SHARE: f64 = 0.01;

/// Estimate unoriented unit normals by k-NN PCA (Hoppe et al. 1992, §3.2) from
/// nearest-neighbour lists (the first NORMAL_NEIGHBOURS of each are used). A point with fewer
/// than two neighbours gets +z.
pub fn estimate_normals(points: &[DVec3], knn: &[Vec<Hit<f64>>]) -> Vec<DVec3> {
    points
        .iter()
        .zip(knn)
        .map(|(&p, list)| {
            let list = &list[..list.len().min(NORMAL_NEIGHBOURS)];
            let around = std::iter::once(p).chain(list.iter().map(|h| points[h.index as usize]));
            fit_plane(around).map_or(DVec3::Z, |f| f.normal())
        })
        .collect()
}

/// Share of k-NN pairs (i, j) with n_i . n_j < 0: near zero for a consistently oriented,
/// evenly sampled cloud, about one half for random signs.
pub fn inconsistent_share(normals: &[DVec3], knn: &[Vec<Hit<f64>>]) -> f64 {
    share_over(normals, knn.iter().enumerate())
}

/// [`inconsistent_share`] over sampled points: `knn[s]` are the neighbours of point
/// `sample[s]`.
pub fn inconsistent_share_sampled(normals: &[DVec3], sample: &[u32], knn: &[Vec<Hit<f64>>]) -> f64 {
    share_over(normals, sample.iter().map(|&i| i as usize).zip(knn))
}

fn share_over<'a>(
    normals: &[DVec3],
    rows: impl Iterator<Item = (usize, &'a Vec<Hit<f64>>)>,
) -> f64 {
    let (mut bad, mut all) = (0usize, 0usize);
    for (i, list) in rows {
        for h in &list[..list.len().min(8)] {
            all += 1;
            if normals[i].dot(normals[h.index as usize]) < 0.0 {
                bad += 1;
            }
        }
    }
    bad as f64 / all.max(1) as f64
}

/// Flip normals in place so neighbouring normals agree ([`crate::geom::orient_normals`] over
/// the first NORMAL_NEIGHBOURS neighbours). Returns how many normals were flipped.
pub fn orient_normals(points: &[DVec3], normals: &mut [DVec3], knn: &[Vec<Hit<f64>>]) -> usize {
    crate::geom::orient_normals(points, normals, knn, NORMAL_NEIGHBOURS)
        .iter()
        .filter(|f| **f)
        .count()
}
