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

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DQuat;

    /// `sum lambda_k a_k a_k^T` for orthonormal axes `a_k`.
    fn from_spectrum(axes: [DVec3; 3], lambdas: [f64; 3]) -> [[f64; 3]; 3] {
        let mut m = [[0.0; 3]; 3];
        for (a, l) in axes.iter().zip(lambdas) {
            let s = scatter([*a]);
            for r in 0..3 {
                for c in 0..3 {
                    m[r][c] += l * s[r][c];
                }
            }
        }
        m
    }

    fn axes_of(q: DQuat) -> [DVec3; 3] {
        [q * DVec3::X, q * DVec3::Y, q * DVec3::Z]
    }

    fn assert_orthonormal(v: &[DVec3; 3]) {
        for i in 0..3 {
            assert!((v[i].length() - 1.0).abs() < 1e-13);
            for j in 0..i {
                assert!(v[i].dot(v[j]).abs() < 1e-13, "{i} {j}");
            }
        }
    }

    #[test]
    fn diagonal_matrix_is_its_own_decomposition() {
        let (vals, vecs) = symmetric_eigen([[3.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 2.0]]);
        assert_eq!(vals, [-1.0, 2.0, 3.0]);
        assert_eq!(vecs, [DVec3::Y, DVec3::Z, DVec3::X]);
        let (vals, vecs) = symmetric_eigen([[0.0; 3]; 3]);
        assert_eq!(vals, [0.0; 3]);
        assert_orthonormal(&vecs);
    }

    #[test]
    fn rotated_known_spectrum_is_recovered() {
        let q = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.9);
        let axes = axes_of(q);
        let (vals, vecs) = symmetric_eigen(from_spectrum(axes, [3.0, 0.5, 1.5]));
        for (got, want) in vals.iter().zip([0.5, 1.5, 3.0]) {
            assert!((got - want).abs() < 1e-13, "{vals:?}");
        }
        assert!(vecs[0].dot(axes[1]).abs() > 1.0 - 1e-13);
        assert!(vecs[1].dot(axes[2]).abs() > 1.0 - 1e-13);
        assert!(vecs[2].dot(axes[0]).abs() > 1.0 - 1e-13);
        assert_orthonormal(&vecs);
    }

    #[test]
    fn repeated_eigenvalues_give_an_orthonormal_basis_of_the_eigenspace() {
        let q = DQuat::from_axis_angle(DVec3::new(-0.3, 0.8, 0.2).normalize(), 1.3);
        let axes = axes_of(q);
        // Double eigenvalue 2 in the plane of axes 0 and 1, single 5 along axis 2.
        let (vals, vecs) = symmetric_eigen(from_spectrum(axes, [2.0, 2.0, 5.0]));
        assert!((vals[0] - 2.0).abs() < 1e-13 && (vals[1] - 2.0).abs() < 1e-13);
        assert!((vals[2] - 5.0).abs() < 1e-13);
        assert!(vecs[2].dot(axes[2]).abs() > 1.0 - 1e-13);
        assert!(vecs[0].dot(axes[2]).abs() < 1e-7 && vecs[1].dot(axes[2]).abs() < 1e-7);
        assert_orthonormal(&vecs);
        // Triple eigenvalue: a multiple of the identity in any rotated frame.
        let (vals, vecs) = symmetric_eigen(from_spectrum(axes, [4.0; 3]));
        assert!(vals.iter().all(|v| (v - 4.0).abs() < 1e-13));
        assert_orthonormal(&vecs);
    }

    #[test]
    fn badly_scaled_spectrum_keeps_its_small_eigenvalue() {
        // Covariance of a nearly flat neighbourhood: 16 orders of magnitude between the
        // eigenvalues. The relative stopping rule must still resolve the smallest axis.
        let q = DQuat::from_axis_angle(DVec3::new(0.4, -0.1, 0.9).normalize(), 0.6);
        let axes = axes_of(q);
        let (vals, vecs) = symmetric_eigen(from_spectrum(axes, [1e-8, 1.0, 1e8]));
        assert!((vals[2] / 1e8 - 1.0).abs() < 1e-13);
        assert!((vals[1] - 1.0).abs() < 1e-7);
        assert!(vals[0].abs() < 1e-6);
        assert!(vecs[2].dot(axes[2]).abs() > 1.0 - 1e-13);
        assert!(vecs[0].dot(axes[0]).abs() > 1.0 - 1e-12);
        // Tiny scale: the same decomposition, eigenvalues scaled by 1e-20.
        let small = from_spectrum(axes, [1e-20, 2e-20, 3e-20]);
        let (vals, vecs) = symmetric_eigen(small);
        for (got, want) in vals.iter().zip([1e-20, 2e-20, 3e-20]) {
            assert!((got / want - 1.0).abs() < 1e-12, "{vals:?}");
        }
        assert!(vecs[0].dot(axes[0]).abs() > 1.0 - 1e-12);
    }
}
