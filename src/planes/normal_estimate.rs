//! Tangent-plane normal of a neighbourhood: the eigenvector of the smallest eigenvalue of the
//! points' covariance (Hoppe, DeRose, Duchamp, McDonald & Stuetzle, "Surface reconstruction
//! from unorganized points", SIGGRAPH 1992, §3.2).

use glam::{DVec3, Vec3};

/// Eigenvalues (ascending) and unit eigenvectors of a symmetric 3×3 matrix by the cyclic Jacobi
/// method (Golub & Van Loan, Matrix Computations, 4th ed., §8.5.2).
pub fn symmetric_eigen3(m: [[f64; 3]; 3]) -> ([f64; 3], [DVec3; 3]) {
    let mut a = m;
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..32 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let scale = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-30 * scale.max(1e-300) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            // Symmetric Schur decomposition of the (p, q) block (G&VL Alg. 8.5.1).
            let tau = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = tau.signum() / (tau.abs() + (1.0 + tau * tau).sqrt());
            let t = if tau == 0.0 { 1.0 } else { t };
            let c = 1.0 / (1.0 + t * t).sqrt();
            let s = t * c;
            for row in &mut a {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (rp, rq) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * rp[k] - s * rq[k];
                a[q][k] = s * rp[k] + c * rq[k];
            }
            for row in &mut v {
                let (vkp, vkq) = (row[p], row[q]);
                row[p] = c * vkp - s * vkq;
                row[q] = s * vkp + c * vkq;
            }
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let vals = order.map(|i| a[i][i]);
    let vecs = order.map(|i| DVec3::new(v[0][i], v[1][i], v[2][i]).normalize());
    (vals, vecs)
}

/// A neighbourhood's normal estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalEstimate {
    /// Unit normal (sign arbitrary).
    pub normal: Vec3,
    /// Centroid of the points, m.
    pub centroid: Vec3,
    /// Eigenvalues of the covariance, ascending, m².
    pub eigenvalues: [f64; 3],
}

/// Normal of the least-squares plane through `points` (at least 3), or `None` when the points
/// are (nearly) collinear: the two smallest eigenvalues within a factor 2, or the middle one
/// below 1e-6 of the largest (a line, up to rounding), leave the normal undefined.
pub fn estimate_normal(points: impl Iterator<Item = Vec3> + Clone) -> Option<NormalEstimate> {
    let (n, sum) = points
        .clone()
        .fold((0usize, DVec3::ZERO), |(n, s), p| (n + 1, s + p.as_dvec3()));
    if n < 3 {
        return None;
    }
    let c = sum / n as f64;
    let mut m = [[0.0f64; 3]; 3];
    for p in points {
        let d = (p.as_dvec3() - c).to_array();
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += d[i] * d[j];
            }
        }
    }
    for row in &mut m {
        for x in row.iter_mut() {
            *x /= n as f64;
        }
    }
    let (vals, vecs) = symmetric_eigen3(m);
    if vals[1].is_nan() || vals[1] <= 2.0 * vals[0].max(0.0) || vals[1] <= 1e-6 * vals[2] {
        return None;
    }
    Some(NormalEstimate {
        normal: vecs[0].as_vec3().normalize(),
        centroid: c.as_vec3(),
        eigenvalues: vals,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_recovers_a_known_spectrum() {
        // A = R diag(1, 2, 5) Rᵀ with R a rotation about (1, 1, 1).
        let r = glam::DMat3::from_axis_angle(DVec3::ONE.normalize(), 0.7);
        let d = glam::DMat3::from_diagonal(DVec3::new(5.0, 1.0, 2.0));
        let a = r * d * r.transpose();
        let m = [0, 1, 2].map(|i| [0, 1, 2].map(|j| a.col(j)[i]));
        let (vals, vecs) = symmetric_eigen3(m);
        assert!((vals[0] - 1.0).abs() < 1e-12 && (vals[2] - 5.0).abs() < 1e-12);
        assert!((vecs[0].dot(r.col(1)).abs() - 1.0).abs() < 1e-12);
        assert!((vecs[2].dot(r.col(0)).abs() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn tilted_plane_normal_and_collinear_refusal() {
        let nrm = Vec3::new(0.3, -0.2, 1.0).normalize();
        let u = nrm.any_orthonormal_vector();
        let v = nrm.cross(u);
        let pts: Vec<Vec3> = (0..25)
            .map(|k| u * (k % 5) as f32 * 0.1 + v * (k / 5) as f32 * 0.1 + Vec3::ONE)
            .collect();
        let e = estimate_normal(pts.iter().copied()).unwrap();
        assert!(e.normal.dot(nrm).abs() > 1.0 - 1e-5);
        let line: Vec<Vec3> = (0..5).map(|k| u * k as f32).collect();
        assert!(estimate_normal(line.iter().copied()).is_none());
    }
}
