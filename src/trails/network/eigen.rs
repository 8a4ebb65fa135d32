//! Eigen-decomposition of symmetric 3x3 matrices (for direction fits and junction planes).

use glam::DVec3;

/// Eigenvalues (ascending) and unit eigenvectors of a symmetric 3x3 matrix `m` (rows), by
/// cyclic Jacobi rotations (Golub & Van Loan, Matrix Computations, §8.5).
pub(crate) fn symmetric_eigen(mut m: [[f64; 3]; 3]) -> ([f64; 3], [DVec3; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = m[0][1].powi(2) + m[0][2].powi(2) + m[1][2].powi(2);
        let scale = m[0][0].powi(2) + m[1][1].powi(2) + m[2][2].powi(2) + off;
        if off <= 1e-30 * scale.max(f64::MIN_POSITIVE) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if m[p][q] == 0.0 {
                continue;
            }
            let theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for row in m.iter_mut() {
                let (a, b) = (row[p], row[q]);
                row[p] = c * a - s * b;
                row[q] = s * a + c * b;
            }
            for k in 0..3 {
                let (a, b) = (m[p][k], m[q][k]);
                m[p][k] = c * a - s * b;
                m[q][k] = s * a + c * b;
            }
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

/// Sum of outer products `d d^T` of the vectors.
pub(crate) fn scatter(vectors: impl IntoIterator<Item = DVec3>) -> [[f64; 3]; 3] {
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

    #[test]
    fn recovers_a_rotated_diagonal_matrix() {
        let q = glam::DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.9);
        let axes = [q * DVec3::X, q * DVec3::Y, q * DVec3::Z];
        let lambdas = [3.0, 0.5, 1.5];
        let mut m = [[0.0; 3]; 3];
        for (a, l) in axes.iter().zip(lambdas) {
            let s = scatter([*a]);
            for r in 0..3 {
                for c in 0..3 {
                    m[r][c] += l * s[r][c];
                }
            }
        }
        let (values, vectors) = symmetric_eigen(m);
        assert!((values[0] - 0.5).abs() < 1e-12 && (values[2] - 3.0).abs() < 1e-12);
        assert!(vectors[0].dot(axes[1]).abs() > 1.0 - 1e-12);
        assert!(vectors[1].dot(axes[2]).abs() > 1.0 - 1e-12);
        assert!(vectors[2].dot(axes[0]).abs() > 1.0 - 1e-12);
    }
}
