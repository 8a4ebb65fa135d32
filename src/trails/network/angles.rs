//! Angles between the branches at a junction.

use glam::DVec3;

use crate::geom::{scatter, symmetric_eigen};

/// Initial direction of a branch leaving a junction. `pts` run from the junction outward; the
/// direction is the principal axis (total least squares line fit, Pearson 1901) of the points
/// whose arc length from the junction lies in `window` (voxels), oriented away from the
/// junction. With fewer than two points in the window, the chord from the junction to the point
/// at arc length `window[1]` (or the branch's end) is used.
pub(crate) fn branch_direction(pts: &[DVec3], window: [f64; 2]) -> DVec3 {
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
pub(crate) fn junction_angles(dirs: &[DVec3]) -> Vec<f64> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_y_and_a_cross_have_their_angles() {
        let q = glam::DQuat::from_axis_angle(DVec3::new(0.3, -1.0, 2.0).normalize(), 1.2);
        let y: Vec<DVec3> = [0.0f64, 100.0, 230.0]
            .iter()
            .map(|a| q * DVec3::new(a.to_radians().cos(), a.to_radians().sin(), 0.0))
            .collect();
        let angles = junction_angles(&y);
        let mut sorted = angles.clone();
        sorted.sort_by(f64::total_cmp);
        for (got, want) in sorted.iter().zip([100.0, 130.0, 130.0]) {
            assert!((got - want).abs() < 1e-9, "{angles:?}");
        }
        let x: Vec<DVec3> = [0.0f64, 180.0, 90.0, 270.0]
            .iter()
            .map(|a| q * DVec3::new(a.to_radians().cos(), a.to_radians().sin(), 0.0))
            .collect();
        for a in junction_angles(&x) {
            assert!(
                (a - 90.0).abs() < 1e-9,
                "adjacent, not opposite, branches: {a}"
            );
        }
    }

    #[test]
    fn direction_fit_ignores_a_bend_at_the_junction() {
        // A branch that leaves the junction sideways for 2 voxels, then runs along +x.
        let mut pts = vec![
            DVec3::ZERO,
            DVec3::new(0.5, 1.0, 0.0),
            DVec3::new(1.0, 1.5, 0.0),
        ];
        for i in 2..20 {
            pts.push(DVec3::new(i as f64, 1.5, 0.0));
        }
        let d = branch_direction(&pts, [2.0, 10.0]);
        assert!(d.dot(DVec3::X) > 0.9999, "{d}");
    }
}
