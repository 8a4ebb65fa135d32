//! Angles between the branches at a junction.

use glam::DVec3;

use crate::geom::{scatter, symmetric_eigen};

/// Initial direction of a branch leaving a junction. `pts` run from the junction outward; the
/// direction is the principal axis (total least squares line fit, Pearson 1901) of the points
/// whose arc length from the junction lies in `window` (voxels), oriented away from the
/// junction. With fewer than two points in the window, the chord from the junction to the point
/// at arc length `window[1]` (or the branch's end) is used.
pub fn branch_direction(pts: &[DVec3], window: [f64; 2]) -> DVec3 {
    let mut s = 0.0;
    let mut inside = Vec::new();
    let mut chord_end = *pts.last().expect("a branch has points");
    for (i, p) in pts.iter().enumerate() {
        if i > 0 {
            s += p.distance(pts[i - 1]);
        }
        if s >= window[0] && s <= window[1] {
            inside.push(*p);
        }
        if s <= window[1] {
            chord_end = *p;
        }
    }
    let chord = chord_end - pts[0];
    if inside.len() < 2 {
        return chord.normalize_or_zero();
    }
    let mean = inside.iter().sum::<DVec3>() / inside.len() as f64;
    let (_, axes) = symmetric_eigen(scatter(inside.iter().map(|p| *p - mean)));
    let axis = axes[2];
    let outward = *inside.last().unwrap() - inside[0];
    let outward = if outward.length() > 0.0 {
        outward
    } else {
        chord
    };
    if axis.dot(outward) < 0.0 { -axis } else { axis }
}

/// Angles (degrees) between cyclically adjacent branch directions around a junction.
///
/// The directions are ordered by azimuth around the junction's mean plane (normal: the
/// eigenvector of least eigenvalue of `sum d d^T`), starting from the first direction; the
/// result holds, for each direction in that order, its 3D angle to the next one. For a degree-3
/// junction these are the three pairwise angles.
pub fn junction_angles(dirs: &[DVec3]) -> Vec<f64> {
    let dirs: Vec<DVec3> = dirs.iter().map(|d| d.normalize_or_zero()).collect();
    if dirs.len() < 2 {
        return Vec::new();
    }
    let (_, axes) = symmetric_eigen(scatter(dirs.iter().copied()));
    let normal = axes[0];
    let mut u = dirs[0] - normal * dirs[0].dot(normal);
    if u.length() < 1e-12 {
        u = normal.any_orthonormal_vector();
    }
    let u = u.normalize();
    let v = normal.cross(u);
    let mut order: Vec<(f64, usize)> = dirs
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let az = d.dot(v).atan2(d.dot(u));
            (
                if az < -1e-12 {
                    az + std::f64::consts::TAU
                } else {
                    az.max(0.0)
                },
                i,
            )
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let k = order.len();
    let pairs = if k == 2 { 1 } else { k };
    (0..pairs)
        .map(|i| {
            let (a, b) = (dirs[order[i].1], dirs[order[(i + 1) % k].1]);
            a.dot(b).clamp(-1.0, 1.0).acos().to_degrees()
        })
        .collect()
}
