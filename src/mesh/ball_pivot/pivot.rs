//! Pivoting a ball around a front edge: the first point the rotating ball hits.

use super::grid::Grid;
use glam::DVec3;
use std::f64::consts::TAU;
use std::sync::atomic::{AtomicU8, AtomicU32, AtomicU64, Ordering};

/// Angles within this many radians below zero count as a hit at zero (a point already on the
/// starting ball, ahead of the edge: co-spherical quadruples on regular samplings).
pub const ANGLE_EPS: f64 = 1e-9;

/// Rotation (radians, about 29 deg) searched first by [`pivot`], in a smaller neighbourhood.
/// Any value gives the same hits; this one scans the fewest candidates on an evenly sampled
/// torus at radius 1.8 spacings (of 0.3, 0.4, 0.5, 0.6, pi / 4 and 1.1 rad, counted with a
/// profiler: 0.5 does 12 % fewer instructions than pi / 4). Most hits there turn by 20-40 deg;
/// a smaller first sphere also holds a first touch for most of the rest, which then bounds
/// the second scan (see [`PivotFrame::tighten`]).
const FIRST_TURN: f64 = 0.5;

/// Result of a pivot: the hit vertex and the new ball centre (the rotation angle on demand).
#[derive(Debug, Clone, Copy)]
pub struct Hit {
    /// Index of the vertex hit first.
    pub vertex: u32,
    /// Centre of the ball touching i, j and the hit vertex.
    pub centre: DVec3,
    /// (cos phi, sin phi) of the rotation.
    turn: (f64, f64),
}

impl Hit {
    /// Rotation angle (radians, in [-ANGLE_EPS, 2 pi)); pivoting itself compares diamond
    /// angles and never needs it.
    pub fn angle(&self) -> f64 {
        let (c, s) = self.turn;
        let angle = s.atan2(c);
        if angle < -ANGLE_EPS {
            angle + TAU
        } else {
            angle
        }
    }
}

/// A [`pivot`] result handed from the thread that computed it to the thread that commits it:
/// the fields in atomics (floats as bits), published by a release store of the state and read
/// after an acquire load of it. A lock or a `OnceLock` per hit cost about 100 instructions a
/// pivot (a twentieth of the pivot itself); this costs a few plain stores and loads.
#[derive(Debug, Default)]
pub struct HitSlot {
    /// 0: not computed yet; 1: no hit; 2: a hit in the other fields.
    state: AtomicU8,
    vertex: AtomicU32,
    /// centre x, y, z and turn (cos, sin), as `f64::to_bits`.
    floats: [AtomicU64; 5],
}

impl HitSlot {
    /// Publish `hit` (once per slot).
    pub fn set(&self, hit: Option<Hit>) {
        if let Some(h) = hit {
            self.vertex.store(h.vertex, Ordering::Relaxed);
            let f = [h.centre.x, h.centre.y, h.centre.z, h.turn.0, h.turn.1];
            for (a, v) in self.floats.iter().zip(f) {
                a.store(v.to_bits(), Ordering::Relaxed);
            }
        }
        self.state
            .store(if hit.is_some() { 2 } else { 1 }, Ordering::Release);
    }

    /// The published result, or `None` while it is not computed yet.
    pub fn get(&self) -> Option<Option<Hit>> {
        match self.state.load(Ordering::Acquire) {
            0 => None,
            1 => Some(None),
            _ => {
                let f = self
                    .floats
                    .each_ref()
                    .map(|a| f64::from_bits(a.load(Ordering::Relaxed)));
                Some(Some(Hit {
                    vertex: self.vertex.load(Ordering::Relaxed),
                    centre: DVec3::new(f[0], f[1], f[2]),
                    turn: (f[3], f[4]),
                }))
            }
        }
    }
}

/// Monotone stand-in for the rotation angle of unit direction (cos, sin): the "diamond angle"
/// in [-ANGLE_EPS, 4), equal to the angle to first order near zero, so the smallest rotation
/// is found without an `atan2` per candidate. Formula: the position of the L1-normalised
/// direction (cos, sin) / (|cos| + |sin|) along the unit diamond, one unit per quadrant, which
/// is monotone in the angle (a pseudo-angle; exact in ordering, no approximation).
pub fn diamond_angle(c: f64, s: f64) -> f64 {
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
            Hit {
                vertex,
                centre: self.m + (self.u * c + self.v * s) * self.d,
                turn: (c, s),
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
    // First look only where a turn of up to FIRST_TURN can touch; a hit within that turn is
    // the first touch overall.
    let (c1, r1) = frame.swept(FIRST_TURN);
    frame.prune = (c1, r1 * r1);
    grid.for_each_near(c1, r1, |x, px| frame.consider(x, px));
    let first_turn_key = diamond_angle(FIRST_TURN.cos(), FIRST_TURN.sin());
    if frame.best.is_none_or(|b| b.0 > first_turn_key) {
        let (m, reach) = frame.reach();
        if frame.best.is_none() {
            frame.prune = (m, reach * reach);
        }
        // every point that can still win lies in both the reach and the pruning sphere: scan
        // the smaller one
        let (centre, radius2) = if frame.prune.1 < reach * reach {
            frame.prune
        } else {
            (m, reach * reach)
        };
        grid.for_each_near(centre, radius2.sqrt(), |x, px| frame.consider(x, px));
    }
    frame.finish()
}
