//! Automatic ball radius from the point spacing.
//!
//! The mean nearest-neighbour distance fails on clumpy (random) clouds: clumps make it small
//! while the gaps the ball must bridge stay large (with Open3D 0.20's ball pivoting such clouds
//! needed 4x the mean NN distance to close). Here each point's local density is estimated from the area of the disc
//! reaching its k-th neighbour, rho_i = (k - 1) / (pi d_k^2) (the k-NN density estimator,
//! Loftsgaarden & Quesenberry 1965), turned into the hexagonal spacing that density would have,
//! s_i = sqrt(2 / (sqrt 3 rho_i)), and a high percentile of s_i is taken, so sparse regions are
//! covered while a few outliers are not.

use crate::geom::{Hit, PointIndex};
use glam::DVec3;

/// Neighbours used for the density estimate.
pub const DENSITY_NEIGHBOURS: usize = 12;
/// Percentile of the per-point spacing used as "the" spacing.
pub const SPACING_PERCENTILE: f64 = 75.0;

/// Spacing of the cloud (model units): the SPACING_PERCENTILE-th percentile of the per-point
/// hexagonal spacing implied by the k-NN density.
pub fn spacing(points: &[DVec3], index: &PointIndex<DVec3>) -> f64 {
    spacing_from_knn(&index.all_nearest(points, DENSITY_NEIGHBOURS))
}

/// [`spacing`] from precomputed nearest-neighbour lists (by distance, at least
/// DENSITY_NEIGHBOURS long where the cloud allows).
pub fn spacing_from_knn(knn: &[Vec<Hit<f64>>]) -> f64 {
    let mut s: Vec<f64> = knn
        .iter()
        .filter_map(|nb| {
            let k = nb.len().min(DENSITY_NEIGHBOURS);
            nb.get(k.checked_sub(1)?).map(|h| (k, h.distance))
        })
        .filter(|(_, d)| *d > 0.0)
        .map(|(k, dk)| {
            let rho = (k as f64 - 1.0).max(0.5) / (std::f64::consts::PI * dk * dk);
            (2.0 / (3f64.sqrt() * rho)).sqrt()
        })
        .collect();
    if s.is_empty() {
        return 0.0;
    }
    // the value a sort would put at the percentile's rank, found by selection (linear)
    let at = ((SPACING_PERCENTILE / 100.0) * (s.len() - 1) as f64).round() as usize;
    *s.select_nth_unstable_by(at, f64::total_cmp).1
}

/// Radii for ball pivoting: `factors` times the spacing.
pub fn auto_radii(points: &[DVec3], index: &PointIndex<DVec3>, factors: &[f64]) -> Vec<f64> {
    let s = spacing(points, index);
    factors.iter().map(|f| f * s).collect()
}

/// [`auto_radii`] from precomputed nearest-neighbour lists.
pub fn auto_radii_from_knn(knn: &[Vec<Hit<f64>>], factors: &[f64]) -> Vec<f64> {
    let s = spacing_from_knn(knn);
    factors.iter().map(|f| f * s).collect()
}
