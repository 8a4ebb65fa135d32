//! Eigen-decomposition of symmetric 3x3 matrices by the cyclic Jacobi method (Golub & Van Loan,
//! "Matrix Computations", 4th ed., 2013, §8.5.2, Algorithm 8.5.3).
//!
//! Stopping rule: sweeps end when the off-diagonal mass is below (1e-15)² of the whole
//! matrix's Frobenius norm squared, off(A)² ≤ 1e-30 ‖A‖²_F (the relative test of §8.5.2; it
//! is scale-free, so matrices of 1e-12 m² covariances and of 1e6 stiffnesses converge alike),
//! or after 50 sweeps (Jacobi converges quadratically: a 3x3 matrix needs about five). An
//! exactly diagonal or zero matrix returns at once.

use glam::DVec3;

/// Largest number of cyclic sweeps.
const MAX_SWEEPS: usize = 50;
/// Relative off-diagonal mass (squared) at which the sweeps stop.
const REL_OFF: f64 = 1e-30;

/// Eigenvalues in ascending order and the matching unit eigenvectors of the symmetric 3x3
/// matrix `m` (given by rows; only its upper triangle matters up to rounding), by cyclic
/// Jacobi rotations (Golub & Van Loan, Matrix Computations, §8.5.2). The eigenvectors are
/// orthonormal to rounding, also for repeated eigenvalues; equal eigenvalues keep their
/// column order.
pub fn symmetric_eigen(mut m: [[f64; 3]; 3]) -> ([f64; 3], [DVec3; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..MAX_SWEEPS {
        let off = m[0][1].powi(2) + m[0][2].powi(2) + m[1][2].powi(2);
        let norm = m[0][0].powi(2) + m[1][1].powi(2) + m[2][2].powi(2) + 2.0 * off;
        if off <= REL_OFF * norm || !off.is_finite() {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if m[p][q] == 0.0 {
                continue;
            }
            // Symmetric Schur decomposition of the (p, q) block (G&VL Algorithm 8.5.1): the
            // smaller root t of t² + 2 tau t − 1 = 0 keeps the rotation angle below pi/4.
            let tau = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
            let t = if tau == 0.0 {
                1.0
            } else {
                tau.signum() / (tau.abs() + (1.0 + tau * tau).sqrt())
            };
            let c = 1.0 / (1.0 + t * t).sqrt();
            let s = t * c;
            for row in m.iter_mut() {
                let (a, b) = (row[p], row[q]);
                row[p] = c * a - s * b;
                row[q] = s * a + c * b;
            }
            let (rp, rq) = (m[p], m[q]);
            m[p] = std::array::from_fn(|k| c * rp[k] - s * rq[k]);
            m[q] = std::array::from_fn(|k| s * rp[k] + c * rq[k]);
            for row in v.iter_mut() {
                let (a, b) = (row[p], row[q]);
                row[p] = c * a - s * b;
                row[q] = s * a + c * b;
            }
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| m[a][a].total_cmp(&m[b][b]));
    let values = order.map(|k| m[k][k]);
    let vectors = order.map(|k| DVec3::new(v[0][k], v[1][k], v[2][k]).normalize());
    (values, vectors)
}

/// Scatter matrix `sum d d^T` of the vectors (by rows).
pub fn scatter(vectors: impl IntoIterator<Item = DVec3>) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for d in vectors {
        let a = d.to_array();
        for (r, row) in m.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x += a[r] * a[c];
            }
        }
    }
    m
}
