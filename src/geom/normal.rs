//! Tangent plane of a neighbourhood: centroid and covariance eigen-decomposition; the normal is
//! the eigenvector of the smallest eigenvalue (Hoppe, DeRose, Duchamp, McDonald & Stuetzle,
//! "Surface reconstruction from unorganized points", SIGGRAPH 1992, §3.2).

use super::eigen::symmetric_eigen;
use glam::DVec3;

/// The least-squares plane through a set of points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneFit {
    /// Centroid of the points, model units (m).
    pub centroid: DVec3,
    /// Eigenvalues of the covariance (mean of `d d^T` about the centroid), ascending, m².
    pub eigenvalues: [f64; 3],
    /// Unit eigenvectors matching `eigenvalues`; `axes[0]` is the normal (sign arbitrary).
    pub axes: [DVec3; 3],
}

impl PlaneFit {
    /// Unit normal of the plane (sign arbitrary).
    pub fn normal(&self) -> DVec3 {
        self.axes[0]
    }

    /// True when the points lie (nearly) along a line, which leaves the normal undefined: the two
    /// smallest eigenvalues within a factor 2 of each other, or the middle one below 1e-6 of the
    /// largest (a line, up to rounding).
    pub fn is_line_like(&self) -> bool {
        let [l0, l1, l2] = self.eigenvalues;
        l1.is_nan() || l1 <= 2.0 * l0.max(0.0) || l1 <= 1e-6 * l2
    }
}

/// Fit the least-squares plane through `points` by principal component analysis of their
/// covariance (Hoppe et al. 1992, §3.2); `None` for fewer than 3 points.
pub fn fit_plane(points: impl Iterator<Item = DVec3> + Clone) -> Option<PlaneFit> {
    let (n, sum) = points
        .clone()
        .fold((0usize, DVec3::ZERO), |(n, s), p| (n + 1, s + p));
    if n < 3 {
        return None;
    }
    let c = sum / n as f64;
    let mut m = [[0.0f64; 3]; 3];
    for p in points {
        let d = (p - c).to_array();
        for (i, row) in m.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x += d[i] * d[j];
            }
        }
    }
    for x in m.iter_mut().flatten() {
        *x /= n as f64;
    }
    let (eigenvalues, axes) = symmetric_eigen(m);
    Some(PlaneFit {
        centroid: c,
        eigenvalues,
        axes,
    })
}
