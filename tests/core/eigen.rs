//! Tests of `geom::eigen` (eigen-decomposition of symmetric 3x3 matrices by the cyclic Jacobi
//! method (Golub & Van Loan, "Matrix Computations", 4th ed., 2013, §8.5.2, Algorithm 8.5.3)).

use glam::DVec3;

use deep_trails::geom::eigen::*;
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
