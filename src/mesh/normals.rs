//! Normal estimation and orientation repair for point clouds.
//!
//! - Estimation: the normal of a point is the eigenvector of the smallest eigenvalue of the
//!   covariance of its k nearest neighbours (Hoppe, DeRose, Duchamp, McDonald, Stuetzle,
//!   "Surface reconstruction from unorganized points", SIGGRAPH 1992, sec. 3.2).
//! - Orientation: signs are propagated along a minimum spanning tree of the symmetric k-NN graph
//!   with edge cost 1 - |n_i . n_j| (Hoppe et al. 1992, sec. 3.3), rooted in each connected
//!   component at its highest point, whose normal is made to point up (+z): the top of a closed
//!   surface faces outward.

use glam::{DMat3, DVec3};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Neighbours for estimation, orientation and the consistency check.
pub const NORMAL_NEIGHBOURS: usize = 12;

/// Share of k-NN pairs whose normals point apart (dot < 0) in a cloud judged inconsistent.
pub const INCONSISTENT_SHARE: f64 = 0.01;

/// Unit eigenvector of the smallest eigenvalue of a symmetric 3x3 matrix, by cyclic Jacobi
/// rotations (Golub & Van Loan, "Matrix Computations", sec. 8.5).
pub fn smallest_eigenvector(m: DMat3) -> DVec3 {
    let mut a = m.to_cols_array_2d();
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..32 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off < 1e-30 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for row in a.iter_mut() {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (mut rp, mut rq) = (a[p], a[q]);
            for (x, y) in rp.iter_mut().zip(rq.iter_mut()) {
                let (apk, aqk) = (*x, *y);
                *x = c * apk - s * aqk;
                *y = s * apk + c * aqk;
            }
            a[p] = rp;
            a[q] = rq;
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let k = (0..3)
        .min_by(|&i, &j| a[i][i].total_cmp(&a[j][j]))
        .expect("three eigenvalues");
    DVec3::new(v[0][k], v[1][k], v[2][k]).normalize()
}

/// Estimate unoriented unit normals by k-NN PCA (Hoppe et al. 1992) from nearest-neighbour
/// lists (the first NORMAL_NEIGHBOURS of each are used).
pub fn estimate_normals(points: &[DVec3], knn: &[Vec<(u32, f64)>]) -> Vec<DVec3> {
    let nb = knn;
    points
        .iter()
        .zip(nb)
        .map(|(&p, list)| {
            let mut c = p;
            let list = &list[..list.len().min(NORMAL_NEIGHBOURS)];
            for &(j, _) in list {
                c += points[j as usize];
            }
            c /= (list.len() + 1) as f64;
            let mut cov = DMat3::ZERO;
            for q in std::iter::once(p).chain(list.iter().map(|&(j, _)| points[j as usize])) {
                let d = q - c;
                cov += DMat3::from_cols(d * d.x, d * d.y, d * d.z);
            }
            smallest_eigenvector(cov)
        })
        .collect()
}

/// Share of k-NN pairs (i, j) with n_i . n_j < 0: near zero for a consistently oriented,
/// evenly sampled cloud, about one half for random signs.
pub fn inconsistent_share(normals: &[DVec3], knn: &[Vec<(u32, f64)>]) -> f64 {
    let (mut bad, mut all) = (0usize, 0usize);
    for (i, list) in knn.iter().enumerate() {
        for &(j, _) in &list[..list.len().min(8)] {
            all += 1;
            if normals[i].dot(normals[j as usize]) < 0.0 {
                bad += 1;
            }
        }
    }
    bad as f64 / all.max(1) as f64
}

/// Flip normals in place so neighbouring normals agree (Hoppe et al. 1992 MST propagation).
/// Returns how many normals were flipped.
pub fn orient_normals(points: &[DVec3], normals: &mut [DVec3], knn: &[Vec<(u32, f64)>]) -> usize {
    let n = points.len();
    let nb = knn;
    // symmetric adjacency, sorted for determinism
    let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(2 * n * NORMAL_NEIGHBOURS);
    for (i, list) in nb.iter().enumerate() {
        for &(j, _) in &list[..list.len().min(NORMAL_NEIGHBOURS)] {
            pairs.push((i as u32, j));
            pairs.push((j, i as u32));
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    let mut start = vec![0usize; n + 1];
    for &(a, _) in &pairs {
        start[a as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    // roots: highest points first (ties by index)
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.sort_unstable_by(|&a, &b| {
        points[b as usize]
            .z
            .total_cmp(&points[a as usize].z)
            .then(a.cmp(&b))
    });
    let mut done = vec![false; n];
    let mut flipped = 0;
    let mut heap: BinaryHeap<Reverse<(u64, u32, u32)>> = BinaryHeap::new();
    for &root in &order {
        if done[root as usize] {
            continue;
        }
        if normals[root as usize].z < 0.0 {
            normals[root as usize] = -normals[root as usize];
            flipped += 1;
        }
        done[root as usize] = true;
        let push = |heap: &mut BinaryHeap<_>, normals: &[DVec3], done: &[bool], i: u32| {
            for &(_, j) in &pairs[start[i as usize]..start[i as usize + 1]] {
                if !done[j as usize] {
                    let w = 1.0 - normals[i as usize].dot(normals[j as usize]).abs();
                    heap.push(Reverse((w.max(0.0).to_bits(), j, i)));
                }
            }
        };
        push(&mut heap, normals, &done, root);
        while let Some(Reverse((_, j, parent))) = heap.pop() {
            if done[j as usize] {
                continue;
            }
            done[j as usize] = true;
            if normals[j as usize].dot(normals[parent as usize]) < 0.0 {
                normals[j as usize] = -normals[j as usize];
                flipped += 1;
            }
            push(&mut heap, normals, &done, j);
        }
    }
    flipped
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_finds_smallest_axis() {
        let m = DMat3::from_diagonal(DVec3::new(3.0, 0.1, 2.0));
        let v = smallest_eigenvector(m);
        assert!((v.dot(DVec3::Y).abs() - 1.0).abs() < 1e-12);
        // rotated matrix
        let r = DMat3::from_rotation_x(0.7) * DMat3::from_rotation_z(0.3);
        let v = smallest_eigenvector(r * m * r.transpose());
        assert!((v.dot(r * DVec3::Y).abs() - 1.0).abs() < 1e-10);
    }
}
