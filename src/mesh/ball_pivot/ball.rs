//! Ball geometry: circumcentre of a triangle and the centre of a ball of radius r resting on it.

use glam::DVec3;

/// Circumcentre of triangle (a, b, c), or `None` if it is degenerate.
/// Formula: a + (|ac|^2 (n x ab) + |ab|^2 (ac x n)) / (2 |n|^2), n = ab x ac
/// (standard barycentric-free form, e.g. Schneider & Eberly, "Geometric Tools", 2003, sec. 13.3).
pub fn circumcentre(a: DVec3, b: DVec3, c: DVec3) -> Option<DVec3> {
    let ab = b - a;
    let ac = c - a;
    let n = ab.cross(ac);
    let n2 = n.length_squared();
    if n2 <= 1e-30 * ab.length_squared() * ac.length_squared() || n2 == 0.0 {
        return None;
    }
    Some(a + (n.cross(ab) * ac.length_squared() + ac.cross(n) * ab.length_squared()) / (2.0 * n2))
}

/// Centre of the ball of radius `r` that touches a, b, c and lies on the side of the
/// counter-clockwise normal (b - a) x (c - a): circumcentre + sqrt(r^2 - R_circ^2) n
/// (Bernardini et al. 1999, sec. 4; Open3D `ComputeBallCenter`). `None` if R_circ > r.
pub fn ball_centre(a: DVec3, b: DVec3, c: DVec3, r: f64) -> Option<DVec3> {
    let cc = circumcentre(a, b, c)?;
    let h2 = r * r - cc.distance_squared(a);
    if h2 < 0.0 {
        return None;
    }
    let n = (b - a).cross(c - a).normalize();
    Some(cc + n * h2.sqrt())
}

/// Relative tolerance for "strictly inside a ball": a point counts as inside if its squared
/// distance to the centre is below r^2 (1 - EMPTY_TOL). Co-spherical points (common on regular
/// lattices) are thus on the ball, not in it.
pub const EMPTY_TOL: f64 = 1e-9;
