//! Pivoting a ball around a front edge: the first point the rotating ball hits.

use glam::DVec3;
use std::f64::consts::TAU;

/// Angles within this many radians below zero count as a hit at zero (a point already on the
/// starting ball, ahead of the edge: co-spherical quadruples on regular samplings).
const ANGLE_EPS: f64 = 1e-9;

/// Result of a pivot: the hit vertex, the rotation angle and the new ball centre.
#[derive(Debug, Clone, Copy)]
pub struct Hit {
    /// Index of the vertex hit first.
    pub vertex: u32,
    /// Rotation angle (radians, in [-ANGLE_EPS, 2 pi)).
    pub angle: f64,
    /// Centre of the ball touching i, j and the hit vertex.
    pub centre: DVec3,
}

/// Rotate the ball of radius `r` resting on edge `pi -> pj` (centre `c_old`) about the edge
/// axis, away from the edge's triangle, and return the first candidate it touches.
///
/// The centre moves on the circle of radius d = sqrt(r^2 - |e|^2 / 4) about the edge midpoint m
/// in the plane orthogonal to the edge (Bernardini et al. 1999, sec. 4.3). Writing the centre
/// as c(phi) = m + d (cos phi u + sin phi v), v = axis x u, a point x with offset q = x - m and
/// in-plane part p = (q.u, q.v) lies inside the ball when p . (cos phi, sin phi) > K / d with
/// K = (d^2 + |q|^2 - r^2) / 2; it is first touched at phi = atan2(p) - acos(K / (d |p|)).
#[allow(clippy::too_many_arguments)]
pub fn pivot(
    pi: DVec3,
    pj: DVec3,
    c_old: DVec3,
    r: f64,
    exclude: [u32; 3],
    candidates: &[u32],
    points: &[DVec3],
) -> Option<Hit> {
    let edge = pj - pi;
    let len2 = edge.length_squared();
    let d2 = r * r - 0.25 * len2;
    if d2 <= 0.0 {
        return None;
    }
    let d = d2.sqrt();
    let axis = edge / len2.sqrt();
    let m = 0.5 * (pi + pj);
    let u0 = c_old - m;
    let u = (u0 - axis * u0.dot(axis)).normalize_or_zero();
    if u == DVec3::ZERO {
        return None;
    }
    let v = axis.cross(u);
    let reach2 = 4.0 * r * r;
    let mut best: Option<(f64, u32, f64, f64)> = None;
    for &x in candidates {
        if exclude.contains(&x) {
            continue;
        }
        let px = points[x as usize];
        if px.distance_squared(pj) > reach2 || px.distance_squared(pi) > reach2 {
            continue;
        }
        let q = px - m;
        let (qu, qv) = (q.dot(u), q.dot(v));
        let rho2 = qu * qu + qv * qv;
        if rho2 <= 1e-30 {
            continue;
        }
        let rho = rho2.sqrt();
        let kappa = 0.5 * (d2 + q.length_squared() - r * r) / (d * rho);
        if !(-1.0..=1.0).contains(&kappa) {
            continue;
        }
        let (ca, sa) = (qu / rho, qv / rho);
        let sb = (1.0 - kappa * kappa).sqrt();
        let cos_phi = ca * kappa + sa * sb;
        let sin_phi = sa * kappa - ca * sb;
        let mut angle = sin_phi.atan2(cos_phi);
        if angle < -ANGLE_EPS {
            angle += TAU;
        }
        if best.is_none_or(|b| angle < b.0) {
            best = Some((angle, x, cos_phi, sin_phi));
        }
    }
    best.map(|(angle, vertex, c, s)| Hit {
        vertex,
        angle,
        centre: m + (u * c + v * s) * d,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pivot_over_square_hits_far_corner_with_centre_above() {
        // Unit square split along (0,0)-(1,1): triangle (0, 1, 2) = (0,0),(1,0),(1,1) ccw;
        // the edge 2 -> 0 pivots towards (0,1).
        let pts = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        let r = 1.0;
        let c_old = super::super::ball::ball_centre(pts[0], pts[1], pts[2], r).unwrap();
        let hit = pivot(pts[2], pts[0], c_old, r, [2, 0, 1], &[0, 1, 2, 3], &pts).unwrap();
        assert_eq!(hit.vertex, 3);
        // All four points are co-circular, so the same ball touches (0,1): angle zero.
        assert!(hit.angle.abs() < 1e-9, "angle {}", hit.angle);
        assert!((hit.centre - c_old).length() < 1e-9);
        assert!((hit.centre.distance(pts[3]) - r).abs() < 1e-12);
    }

    #[test]
    fn pivot_over_fold_turns_by_the_dihedral_angle() {
        // Edge along x; old triangle in the z = 0 plane at y < 0, candidate at y = 1, z = -1:
        // the rotation angle is pi/4 relative to flat continuation.
        let pts = vec![
            DVec3::new(-0.5, 0.0, 0.0),
            DVec3::new(0.5, 0.0, 0.0),
            DVec3::new(0.0, -1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0 / 2f64.sqrt(), -1.0 / 2f64.sqrt()),
        ];
        let r = 2.0;
        // triangle (1, 0, 2) is ccw with normal +z; pivot its edge 1 -> 0
        let c_old = super::super::ball::ball_centre(pts[1], pts[0], pts[2], r).unwrap();
        assert!(c_old.z > 0.0);
        let flat = pivot(pts[1], pts[0], c_old, r, [1, 0, 2], &[3], &pts).unwrap();
        let bent = pivot(pts[1], pts[0], c_old, r, [1, 0, 2], &[4], &pts).unwrap();
        // Bending the far side down by 45 deg makes the ball turn 45 deg further.
        assert!((bent.angle - flat.angle - std::f64::consts::FRAC_PI_4).abs() < 1e-9);
        assert!((bent.centre.distance(pts[4]) - r).abs() < 1e-12);
    }
}
