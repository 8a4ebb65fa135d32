//! Analytic parametric surfaces for the planes and chain tests: a half-cylinder vault, a
//! hemispherical dome, a hyperbolic-paraboloid saddle and a helicoid ramp. Each gives
//! curve sets on itself (iso-parameter lines), area-weighted samples, and the exact distance,
//! foot point and unit normal of any point (closest point on the surface extended beyond its
//! parameter range, so planes just past an edge are measured against the same surface).
//!
//! Surfaces (metres, parameters `(u, v)`):
//! - vault: `(r cos u, v, r sin u)`, u in [0, pi], v in [0, L]; curves: the arcs v = const;
//! - dome: `r (sin v cos u, sin v sin u, cos v)`, u in [0, 2 pi), v in [0, pi/2]; curves: the
//!   meridians u = const;
//! - saddle: `(u, v, k (u² − v²))`; curves: the parabolas v = const;
//! - helicoid: `(v cos u, v sin u, c u)`, a ramp between two radii; curves: the helices v =
//!   const (do Carmo, "Differential Geometry of Curves and Surfaces", 1976, §3-5).
//!
//! Distances: exact for the vault (|√(x² + z²) − r|) and the dome (||p| − r|); for the saddle
//! and the helicoid a coarse parameter grid search then Gauss-Newton iterations on
//! `|S(u, v) − p|²` (Nocedal and Wright, "Numerical Optimization", 2006, §10.3).

use glam::{DVec3, Vec3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::fmt::Write as _;

/// Wavefront OBJ text of polylines (`v` lines, then one `l` element per polyline), metres.
pub fn polylines_obj(lines: &[Vec<Vec3>]) -> String {
    let mut s = String::from("# test curves\n");
    let mut next = 1;
    for l in lines {
        for p in l {
            writeln!(s, "v {} {} {}", p.x, p.y, p.z).unwrap();
        }
        s.push('l');
        for k in 0..l.len() {
            write!(s, " {}", next + k).unwrap();
        }
        s.push('\n');
        next += l.len();
    }
    s
}

/// The analytic shape and its constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Half-cylinder of radius `r` about the y axis.
    Vault { r: f64 },
    /// Hemisphere of radius `r` about the origin, z >= 0.
    Dome { r: f64 },
    /// z = k (x² − y²).
    Saddle { k: f64 },
    /// Helicoid of pitch `c` per radian about the z axis.
    Helicoid { c: f64 },
}

/// A patch of an analytic surface with the curves that span it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Which surface.
    pub shape: Shape,
    /// Parameter range of u.
    pub u: (f64, f64),
    /// Parameter range of v.
    pub v: (f64, f64),
    /// Number of curves.
    pub curves: usize,
}

impl Surface {
    /// Half-cylinder vault of radius `r` and length `length`, arcs every `spacing` along it.
    pub fn vault(r: f64, length: f64, spacing: f64) -> Self {
        Self {
            shape: Shape::Vault { r },
            u: (0.0, PI),
            v: (0.0, length),
            curves: (length / spacing).round() as usize + 1,
        }
    }
    /// Hemispherical dome of radius `r` with `meridians` meridians.
    pub fn dome(r: f64, meridians: usize) -> Self {
        Self {
            shape: Shape::Dome { r },
            u: (0.0, TAU),
            v: (0.0, FRAC_PI_2),
            curves: meridians,
        }
    }
    /// Saddle z = k (x² − y²) over x in [−a, a], y in [−b, b], parabolas y = const every
    /// `spacing`.
    pub fn saddle(k: f64, a: f64, b: f64, spacing: f64) -> Self {
        Self {
            shape: Shape::Saddle { k },
            u: (-a, a),
            v: (-b, b),
            curves: (2.0 * b / spacing).round() as usize + 1,
        }
    }
    /// Helicoid ramp of pitch `c` per radian, radii `rho`, turned through `turn` radians, helices
    /// every `spacing` in radius.
    pub fn helicoid(c: f64, rho: (f64, f64), turn: f64, spacing: f64) -> Self {
        Self {
            shape: Shape::Helicoid { c },
            u: (0.0, turn),
            v: rho,
            curves: ((rho.1 - rho.0) / spacing).round() as usize + 1,
        }
    }

    /// The point at parameters (u, v).
    pub fn point(&self, u: f64, v: f64) -> DVec3 {
        match self.shape {
            Shape::Vault { r } => DVec3::new(r * u.cos(), v, r * u.sin()),
            Shape::Dome { r } => r * DVec3::new(v.sin() * u.cos(), v.sin() * u.sin(), v.cos()),
            Shape::Saddle { k } => DVec3::new(u, v, k * (u * u - v * v)),
            Shape::Helicoid { c } => DVec3::new(v * u.cos(), v * u.sin(), c * u),
        }
    }

    /// Partial derivatives (S_u, S_v) at (u, v).
    pub fn tangents(&self, u: f64, v: f64) -> (DVec3, DVec3) {
        match self.shape {
            Shape::Vault { r } => (r * DVec3::new(-u.sin(), 0.0, u.cos()), DVec3::Y),
            Shape::Dome { r } => (
                r * v.sin() * DVec3::new(-u.sin(), u.cos(), 0.0),
                r * DVec3::new(v.cos() * u.cos(), v.cos() * u.sin(), -v.sin()),
            ),
            Shape::Saddle { k } => (
                DVec3::new(1.0, 0.0, 2.0 * k * u),
                DVec3::new(0.0, 1.0, -2.0 * k * v),
            ),
            Shape::Helicoid { c } => (
                DVec3::new(-v * u.sin(), v * u.cos(), c),
                DVec3::new(u.cos(), u.sin(), 0.0),
            ),
        }
    }

    /// The curves spanning the patch, as polylines of `points` points each: vault arcs, dome
    /// meridians, saddle parabolas, helicoid helices (lines of constant v, except the dome's
    /// meridians of constant u).
    pub fn curve_set(&self, points: usize) -> Vec<Vec<Vec3>> {
        let m = points.max(2);
        let lerp = |(a, b): (f64, f64), t: f64| a + (b - a) * t;
        (0..self.curves)
            .map(|k| {
                (0..m)
                    .map(|i| {
                        let t = i as f64 / (m - 1) as f64;
                        let p = match self.shape {
                            Shape::Dome { .. } => {
                                let u = lerp(self.u, k as f64 / self.curves as f64);
                                self.point(u, lerp(self.v, t))
                            }
                            _ => {
                                let v = lerp(self.v, k as f64 / (self.curves - 1) as f64);
                                self.point(lerp(self.u, t), v)
                            }
                        };
                        p.as_vec3()
                    })
                    .collect()
            })
            .collect()
    }

    /// Points of an `n × n` parameter grid (cell midpoints) with their area shares
    /// |S_u × S_v| du dv, m².
    pub fn area_samples(&self, n: usize) -> Vec<(DVec3, f64)> {
        let (du, dv) = (
            (self.u.1 - self.u.0) / n as f64,
            (self.v.1 - self.v.0) / n as f64,
        );
        let mut out = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let (u, v) = (
                    self.u.0 + (i as f64 + 0.5) * du,
                    self.v.0 + (j as f64 + 0.5) * dv,
                );
                let (su, sv) = self.tangents(u, v);
                out.push((self.point(u, v), su.cross(sv).length() * du * dv));
            }
        }
        out
    }

    /// Surface area of the patch, m² (midpoint rule on a 200 × 200 grid).
    pub fn area(&self) -> f64 {
        self.area_samples(200).iter().map(|s| s.1).sum()
    }

    /// Closest point of the (extended) surface to `p`: (distance m, foot, unit normal). The
    /// normal is radial (outward) for vault and dome, S_u × S_v for saddle and helicoid.
    pub fn closest(&self, p: DVec3) -> (f64, DVec3, DVec3) {
        match self.shape {
            Shape::Vault { r } => {
                let radial = DVec3::new(p.x, 0.0, p.z).normalize();
                let foot = DVec3::new(0.0, p.y, 0.0) + radial * r;
                (p.distance(foot), foot, radial)
            }
            Shape::Dome { r } => {
                let radial = p.normalize();
                (p.distance(radial * r), radial * r, radial)
            }
            _ => self.closest_numeric(p),
        }
    }

    fn closest_numeric(&self, p: DVec3) -> (f64, DVec3, DVec3) {
        // Parameter window extended by half its span on every side.
        let grow = |(a, b): (f64, f64)| (a - 0.5 * (b - a), b + 0.5 * (b - a));
        let (ur, vr) = (grow(self.u), grow(self.v));
        let steps = 48;
        let (mut bu, mut bv, mut bd) = (0.0, 0.0, f64::INFINITY);
        for i in 0..=steps {
            for j in 0..=steps {
                let u = ur.0 + (ur.1 - ur.0) * i as f64 / steps as f64;
                let v = vr.0 + (vr.1 - vr.0) * j as f64 / steps as f64;
                let d = self.point(u, v).distance_squared(p);
                if d < bd {
                    (bu, bv, bd) = (u, v, d);
                }
            }
        }
        for _ in 0..30 {
            let r = self.point(bu, bv) - p;
            let (su, sv) = self.tangents(bu, bv);
            // Gauss-Newton step: (JᵀJ) δ = −Jᵀ r with J = [S_u S_v].
            let (a, b, c) = (su.dot(su), su.dot(sv), sv.dot(sv));
            let (g1, g2) = (su.dot(r), sv.dot(r));
            let det = a * c - b * b;
            if det.abs() < 1e-18 {
                break;
            }
            let du = -(c * g1 - b * g2) / det;
            let dv = -(a * g2 - b * g1) / det;
            bu += du;
            bv += dv;
            if du.abs() + dv.abs() < 1e-13 {
                break;
            }
        }
        let foot = self.point(bu, bv);
        let (su, sv) = self.tangents(bu, bv);
        (p.distance(foot), foot, su.cross(sv).normalize())
    }
}
