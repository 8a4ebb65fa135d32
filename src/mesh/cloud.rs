//! Oriented point clouds: positions with unit normals.

use super::MeshError;
use glam::DVec3;

/// A point cloud with one normal per point (normals may be empty when none are known).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OrientedCloud {
    /// Positions (model units).
    pub points: Vec<DVec3>,
    /// Unit normals, one per point, or empty when the cloud carries none.
    pub normals: Vec<DVec3>,
}

impl OrientedCloud {
    /// Build from glam vectors.
    pub fn new(points: Vec<DVec3>, normals: Vec<DVec3>) -> Self {
        Self { points, normals }
    }

    /// Build from plain arrays.
    pub fn from_arrays(points: &[[f64; 3]], normals: &[[f64; 3]]) -> Self {
        Self {
            points: points.iter().map(|&p| DVec3::from_array(p)).collect(),
            normals: normals.iter().map(|&n| DVec3::from_array(n)).collect(),
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True if there are no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// True if every point has a normal.
    pub fn has_normals(&self) -> bool {
        !self.points.is_empty() && self.normals.len() == self.points.len()
    }

    /// Check the cloud before any work: at least 3 points, finite coordinates, normals (if any)
    /// finite, non-zero and one per point. Normals are normalised in place.
    pub fn validate(&mut self) -> Result<(), MeshError> {
        if self.points.len() < 3 {
            return Err(MeshError::TooFewPoints {
                found: self.points.len(),
                needed: 3,
            });
        }
        // the first bad entry, as a serial scan would find it, searched in parallel
        use rayon::prelude::*;
        let finite = |v: &DVec3| v.is_finite();
        if let Some(index) = self.points.par_iter().position_first(|p| !finite(p)) {
            let p = self.points[index].to_array();
            return Err(MeshError::NonFinite {
                index,
                what: "position",
                value: *p
                    .iter()
                    .find(|c| !c.is_finite())
                    .expect("a non-finite coordinate"),
            });
        }
        check_spread(&self.points)?;
        if self.normals.is_empty() {
            return Ok(());
        }
        if self.normals.len() != self.points.len() {
            return Err(MeshError::Normals(format!(
                "{} normals for {} points",
                self.normals.len(),
                self.points.len()
            )));
        }
        let bad = |n: &DVec3| !finite(n) || n.length() < 1e-12;
        if let Some(index) = self.normals.par_iter().position_first(bad) {
            let n = self.normals[index].to_array();
            return Err(match n.iter().find(|c| !c.is_finite()) {
                Some(&value) => MeshError::NonFinite {
                    index,
                    what: "normal",
                    value,
                },
                None => MeshError::Normals(format!("point {index} has a zero normal")),
            });
        }
        self.normals
            .par_iter_mut()
            .with_min_len(4096)
            .for_each(|n| *n /= n.length());
        Ok(())
    }
}

/// The points span a surface: they neither all coincide nor all lie on one straight line
/// (judged by the principal variances of the points, Pearson 1901: the second largest must be
/// more than 1e-12 of the largest, a relative spread of 1e-6). Ball pivoting finds no triangle
/// on such a cloud, and a normal estimate has no plane to fit.
fn check_spread(points: &[DVec3]) -> Result<(), MeshError> {
    // a serial sum: the same bits, and so the same message, on any thread count
    let mean = points.iter().copied().sum::<DVec3>() / points.len() as f64;
    let (variances, axes) =
        crate::geom::symmetric_eigen(crate::geom::scatter(points.iter().map(|p| *p - mean)));
    let largest = variances[2].max(0.0);
    // equal points, tested as such: their mean need not be representable, and then the
    // scatter is rounding noise rather than 0
    if points.iter().all(|p| *p == points[0]) {
        return Err(MeshError::Degenerate(format!(
            "all {} points coincide at ({}, {}, {})",
            points.len(),
            points[0].x,
            points[0].y,
            points[0].z
        )));
    }
    if variances[1] <= 1e-12 * largest || largest <= 0.0 {
        let d = axes[2];
        return Err(MeshError::Degenerate(format!(
            "the {} points lie on one straight line (through ({}, {}, {}) along ({:.4}, {:.4}, {:.4})); a surface needs points spread in two directions",
            points.len(),
            mean.x,
            mean.y,
            mean.z,
            d.x,
            d.y,
            d.z
        )));
    }
    Ok(())
}
