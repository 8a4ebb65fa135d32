//! Pivoting a ball around a front edge: the first point the rotating ball hits.

use super::grid::Grid;
use glam::DVec3;
use std::f64::consts::TAU;

/// Angles within this many radians below zero count as a hit at zero (a point already on the
/// starting ball, ahead of the edge: co-spherical quadruples on regular samplings).
const ANGLE_EPS: f64 = 1e-9;

/// Rotation (radians) searched first by [`pivot`], in a smaller neighbourhood.
const FIRST_TURN: f64 = std::f64::consts::FRAC_PI_4;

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

/// Monotone stand-in for the rotation angle of unit direction (cos, sin): the "diamond angle"
/// in [-ANGLE_EPS, 4), equal to the angle to first order near zero, so the smallest rotation
/// is found without an `atan2` per candidate. Formula: the position of the L1-normalised
/// direction (cos, sin) / (|cos| + |sin|) along the unit diamond, one unit per quadrant, which
/// is monotone in the angle (a pseudo-angle; exact in ordering, no approximation).
fn diamond_angle(c: f64, s: f64) -> f64 {
    if s >= 0.0 {
        if c >= 0.0 {
            s / (c + s)
        } else {
            1.0 - c / (s - c)
        }
    } else if c < 0.0 {
        2.0 - s / (-c - s)
    } else {
        let k = s / (c - s);
        if k < -ANGLE_EPS { k + 4.0 } else { k }
    }
}

/// One pivot in progress: the circle of ball centres about edge `pi -> pj` and the best
/// candidate so far.
///
/// The centre moves on the circle of radius d = sqrt(r^2 - |e|^2 / 4) about the edge midpoint m
/// in the plane orthogonal to the edge (Bernardini et al. 1999, sec. 4.3). Writing the centre
/// as c(phi) = m + d (cos phi u + sin phi v), v = axis x u, a point x with offset q = x - m and
/// in-plane part p = (q.u, q.v) lies inside the ball when p . (cos phi, sin phi) > K / d with
/// K = (d^2 + |q|^2 - r^2) / 2; it is first touched at phi = atan2(p) - acos(K / (d |p|)).
pub struct PivotFrame {
    m: DVec3,
    u: DVec3,
    v: DVec3,
    d: f64,
    d2: f64,
    /// d^2 - r^2.
    d2_r2: f64,
    r: f64,
    exclude: [u32; 3],
    /// Every point the ball touches before the best hit lies within this sphere (centre,
    /// squared radius); see [`PivotFrame::tighten`].
    prune: (DVec3, f64),
    /// (diamond angle, vertex, cos phi, sin phi) of the best candidate, the last two scaled by
    /// a positive factor.
    best: Option<(f64, u32, f64, f64)>,
}

impl PivotFrame {
    /// Frame for the ball of radius `r` resting on edge `pi -> pj` with centre `c_old`, turning
    /// away from the edge's triangle whose vertices are `exclude`. `None` if the edge is longer
    /// than 2r or the old centre lies on the edge axis.
    pub fn new(pi: DVec3, pj: DVec3, c_old: DVec3, r: f64, exclude: [u32; 3]) -> Option<Self> {
        let edge = pj - pi;
        let len2 = edge.length_squared();
        let d2 = r * r - 0.25 * len2;
        if d2 <= 0.0 || len2 <= 0.0 {
            return None;
        }
        let axis = edge / len2.sqrt();
        let m = 0.5 * (pi + pj);
        let u0 = c_old - m;
        let u = (u0 - axis * u0.dot(axis)).normalize_or_zero();
        if u == DVec3::ZERO {
            return None;
        }
        Some(Self {
            m,
            u,
            v: axis.cross(u),
            d: d2.sqrt(),
            d2,
            d2_r2: d2 - r * r,
            r,
            exclude,
            prune: (m, (r + d2.sqrt()).powi(2)),
            best: None,
        })
    }

    /// Centre and radius of a sphere holding every point the ball can touch (|x - m| <= r + d).
    pub fn reach(&self) -> (DVec3, f64) {
        (self.m, self.r + self.d)
    }

    /// Centre and radius of a sphere holding every point the ball touches while turning by at
    /// most `phi` (radians, in [0, 2 pi)); see [`PivotFrame::tighten`].
    fn swept(&self, phi: f64) -> (DVec3, f64) {
        let (ch, sh) = ((0.5 * phi).cos(), (0.5 * phi).sin());
        let centre = self.m + (self.u * ch + self.v * sh) * self.d;
        let radius = self.r * (1.0 + 1e-7) + 2.0 * self.d * (0.25 * phi).sin() * (1.0 + 1e-9);
        (centre, radius)
    }

    /// Consider candidate `x` at `px` (points outside the current pruning sphere are skipped).
    #[inline(always)]
    pub fn consider(&mut self, x: u32, px: DVec3) {
        if px.distance_squared(self.prune.0) > self.prune.1 || self.exclude.contains(&x) {
            return;
        }
        let q = px - self.m;
        let q2 = q.length_squared();
        let (qu, qv) = (q.dot(self.u), q.dot(self.v));
        let rho2 = qu * qu + qv * qv;
        // |kappa| <= 1 with kappa = K / (d rho), tested squared (no root, no division)
        let k = 0.5 * (self.d2_r2 + q2);
        let w2 = self.d2 * rho2 - k * k;
        if w2 < 0.0 || rho2 <= 1e-30 {
            return;
        }
        // (cos phi, sin phi) times the positive factor d |p|^2: the diamond angle only needs
        // the direction
        let w = w2.sqrt();
        let cos_phi = qu * k + qv * w;
        let sin_phi = qv * k - qu * w;
        let key = diamond_angle(cos_phi, sin_phi);
        if self
            .best
            .is_none_or(|b| key < b.0 || (key == b.0 && x < b.1))
        {
            self.best = Some((key, x, cos_phi, sin_phi));
            self.tighten(key, cos_phi, sin_phi);
        }
    }

    /// Shrink the pruning sphere after a new best hit at angle phi_b (direction (c, s), any
    /// positive scale). The balls with centres on the arc phi in [0, phi_b] all lie inside the
    /// ball about the arc's middle centre c(phi_b / 2) of radius r + 2 d sin(phi_b / 4) (the
    /// farthest arc point from the middle is a half-arc chord away; half-angle formulas give
    /// the cosines without trigonometric calls). A point outside it is first touched after
    /// phi_b, so it cannot win; the result is the same as without pruning.
    fn tighten(&mut self, key: f64, c: f64, s: f64) {
        let (c, s) = if key < 0.0 {
            (1.0, 0.0)
        } else {
            let len = (c * c + s * s).sqrt();
            (c / len, s / len)
        };
        // phi in [0, 2 pi): cos(phi / 2) has the sign of sin(phi) (negative past pi)
        let ch = (0.5 * (1.0 + c))
            .max(0.0)
            .sqrt()
            .copysign(if s < 0.0 { -1.0 } else { 1.0 });
        let sh = (0.5 * (1.0 - c)).max(0.0).sqrt();
        let sq = (0.5 * (1.0 - ch)).max(0.0).sqrt();
        let centre = self.m + (self.u * ch + self.v * sh) * self.d;
        let radius = self.r * (1.0 + 1e-7) + 2.0 * self.d * sq * (1.0 + 1e-9);
        self.prune = (centre, radius * radius);
    }

    /// The first candidate touched, if any.
    pub fn finish(self) -> Option<Hit> {
        self.best.map(|(_, vertex, c, s)| {
            let len = c.hypot(s);
            let (c, s) = (c / len, s / len);
            let mut angle = s.atan2(c);
            if angle < -ANGLE_EPS {
                angle += TAU;
            }
            Hit {
                vertex,
                angle,
                centre: self.m + (self.u * c + self.v * s) * self.d,
            }
        })
    }
}

/// Rotate the ball of radius `r` resting on edge `pi -> pj` (centre `c_old`) about the edge
/// axis, away from the edge's triangle, and return the first point of `grid` it touches
/// (Bernardini et al. 1999, sec. 4.3; see [`PivotFrame`]).
pub fn pivot(
    pi: DVec3,
    pj: DVec3,
    c_old: DVec3,
    r: f64,
    exclude: [u32; 3],
    grid: &Grid,
) -> Option<Hit> {
    let mut frame = PivotFrame::new(pi, pj, c_old, r, exclude)?;
    // First look only where a turn of up to FIRST_TURN can touch (most hits on even clouds
    // turn by 20-40 deg); a hit within that turn is the first touch overall.
    let (c1, r1) = frame.swept(FIRST_TURN);
    frame.prune = (c1, r1 * r1);
    grid.for_each_near(c1, r1, |x, px| frame.consider(x, px));
    let first_turn_key = diamond_angle(FIRST_TURN.cos(), FIRST_TURN.sin());
    if frame.best.is_none_or(|b| b.0 > first_turn_key) {
        if frame.best.is_none() {
            frame.prune = (frame.m, (frame.r + frame.d).powi(2));
        }
        let (m, reach) = frame.reach();
        grid.for_each_near(m, reach, |x, px| frame.consider(x, px));
    }
    frame.finish()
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
        let hit = pivot(pts[2], pts[0], c_old, r, [2, 0, 1], &Grid::new(&pts, r)).unwrap();
        assert_eq!(hit.vertex, 3);
        // All four points are co-circular, so the same ball touches (0,1): angle zero.
        assert!(hit.angle.abs() < 1e-9, "angle {}", hit.angle);
        assert!((hit.centre - c_old).length() < 1e-9);
        assert!((hit.centre.distance(pts[3]) - r).abs() < 1e-12);
    }

    /// The rotation angle of the first touch of `x` by the direct formula of [`PivotFrame`]'s
    /// doc, phi = atan2(p) - acos(K / (d |p|)), in [-ANGLE_EPS, 2 pi); `None` if never touched.
    fn touch_angle(pi: DVec3, pj: DVec3, c_old: DVec3, r: f64, x: DVec3) -> Option<f64> {
        let axis = (pj - pi).normalize();
        let m = 0.5 * (pi + pj);
        let d = (r * r - 0.25 * pi.distance_squared(pj)).sqrt();
        let u0 = c_old - m;
        let u = (u0 - axis * u0.dot(axis)).normalize();
        let v = axis.cross(u);
        let q = x - m;
        let (qu, qv) = (q.dot(u), q.dot(v));
        let rho = qu.hypot(qv);
        let kappa = 0.5 * (d * d + q.length_squared() - r * r) / (d * rho);
        if kappa.abs() > 1.0 {
            return None;
        }
        let mut phi = qv.atan2(qu) - kappa.acos();
        while phi < -ANGLE_EPS {
            phi += TAU;
        }
        while phi >= TAU {
            phi -= TAU;
        }
        Some(phi)
    }

    #[test]
    fn pruned_grid_pivot_finds_the_brute_force_first_touch() {
        // a wavy sheet of jittered lattice points; many edges pivoted, each against the
        // smallest direct-formula angle over all points
        let h = |i: u64| {
            let mut z = i.wrapping_add(0x9E37_79B9_7F4A_7C15);
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut pts = Vec::new();
        for a in 0..30 {
            for b in 0..30 {
                let k = (a * 30 + b) as u64;
                let (x, y) = (a as f64 + 0.3 * h(3 * k), b as f64 + 0.3 * h(3 * k + 1));
                pts.push(DVec3::new(x, y, 0.8 * (0.4 * x).sin() + 0.1 * h(3 * k + 2)));
            }
        }
        let r = 1.6;
        let grid = Grid::new(&pts, r);
        let mut checked = 0;
        for k in (0..pts.len()).step_by(7) {
            let (i, j) = (k, (k + 1) % pts.len());
            let (pi, pj) = (pts[i], pts[j]);
            if pi.distance(pj) > 1.6 {
                continue;
            }
            // old ball above the edge (+z side, tilted)
            let m = 0.5 * (pi + pj);
            let axis = (pj - pi).normalize();
            let up = (DVec3::new(0.3, -0.2, 1.0) - axis * DVec3::new(0.3, -0.2, 1.0).dot(axis))
                .normalize();
            let d = (r * r - 0.25 * pi.distance_squared(pj)).sqrt();
            let c_old = m + up * d;
            let ex = [i as u32, j as u32, u32::MAX];
            let got = pivot(pi, pj, c_old, r, ex, &grid);
            let want = (0..pts.len())
                .filter(|&x| x != i && x != j)
                .filter_map(|x| touch_angle(pi, pj, c_old, r, pts[x]).map(|a| (a, x)))
                .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            match (got, want) {
                (Some(g), Some((a, x))) => {
                    assert!((g.angle - a).abs() < 1e-9, "edge {i}: {} vs {a}", g.angle);
                    assert_eq!(g.vertex as usize, x, "edge {i}");
                    assert!((g.centre.distance(pts[x]) - r).abs() < 1e-9);
                    checked += 1;
                }
                (None, None) => {}
                (g, w) => panic!("edge {i}: {g:?} vs {w:?}"),
            }
        }
        assert!(checked > 50, "{checked}");
    }

    #[test]
    fn diamond_angle_orders_like_the_angle() {
        let mut last = -1.0;
        for k in 0..4000 {
            let a = k as f64 * std::f64::consts::TAU / 4000.0 + 1e-12;
            let key = diamond_angle(a.cos(), a.sin());
            assert!(key > last, "angle {a}: {key} after {last}");
            last = key;
        }
        // tiny negative angles count as zero rotation, larger ones wrap to a full turn
        assert!(diamond_angle(1.0, -1e-12) < 1e-11);
        assert!(diamond_angle(1.0, -1e-6) > 3.9);
    }

    #[test]
    fn pivot_over_fold_turns_by_the_dihedral_angle() {
        // Edge along x; old triangle in the z = 0 plane at y < 0, candidate at y = 1, z = -1:
        // the rotation angle is pi/4 relative to flat continuation.
        let pts = [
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
        let one = |x: usize| {
            let mut f = PivotFrame::new(pts[1], pts[0], c_old, r, [1, 0, 2]).unwrap();
            f.consider(x as u32, pts[x]);
            f.finish().unwrap()
        };
        let (flat, bent) = (one(3), one(4));
        // Bending the far side down by 45 deg makes the ball turn 45 deg further.
        assert!((bent.angle - flat.angle - std::f64::consts::FRAC_PI_4).abs() < 1e-9);
        assert!((bent.centre.distance(pts[4]) - r).abs() < 1e-12);
    }
}
