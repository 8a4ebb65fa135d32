//! The conical sensor array and the turn rule (pure functions, unit-tested).
//!
//! Layout after Physarealm's 3D port of Jones (2010) (maajor/Physarealm, `Amoeba.cs`): one axial sensor plus `rings` rings of `per_ring` sensors,
//! ring j at polar angle j * SA / rings and azimuths i * 360 / per_ring, all on the spherical
//! cap of radius SO. 17 sensors = 1 + 2 rings of 8 (rings at SA/2 and SA).

use glam::Vec3;

/// Sensor directions in the agent's local frame `(u, v, w)` with `w` the heading, and each
/// sensor's polar angle (radians).
#[derive(Debug, Clone)]
pub struct SensorCone {
    /// Local unit directions (x along u, y along v, z along w); the axial sensor first.
    pub local: Vec<Vec3>,
    /// Polar angle of each sensor from the heading, radians.
    pub polar: Vec<f32>,
}

impl SensorCone {
    /// A cone of `1 + rings * per_ring` sensors with outer half-angle `sa` (radians).
    pub fn new(rings: u32, per_ring: u32, sa: f32) -> Self {
        let mut local = vec![Vec3::Z];
        let mut polar = vec![0.0];
        for j in 1..=rings {
            let phi = j as f32 * sa / rings as f32;
            for i in 0..per_ring {
                let theta = i as f32 * std::f32::consts::TAU / per_ring as f32;
                local.push(Vec3::new(
                    phi.sin() * theta.cos(),
                    phi.sin() * theta.sin(),
                    phi.cos(),
                ));
                polar.push(phi);
            }
        }
        Self { local, polar }
    }
    /// Number of sensors.
    pub fn len(&self) -> usize {
        self.local.len()
    }
    /// True without sensors (never: the axial sensor always exists).
    pub fn is_empty(&self) -> bool {
        self.local.is_empty()
    }
    /// World directions of the sensors for heading `w`.
    pub fn directions(&self, w: Vec3) -> impl Iterator<Item = Vec3> + '_ {
        let (u, v) = frame(w);
        self.local.iter().map(move |d| d.x * u + d.y * v + d.z * w)
    }
}

/// An orthonormal pair (u, v) completing unit `w` to a right-handed frame (u x v = w);
/// deterministic in `w`.
#[inline]
pub fn frame(w: Vec3) -> (Vec3, Vec3) {
    let a = if w.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    let u = (a - a.dot(w) * w).normalize();
    let v = w.cross(u);
    (u, v)
}

/// Index of the largest sample, strict `>` so ties keep the earlier (axial) sensor.
#[inline]
pub fn best(samples: &[f32]) -> usize {
    let mut b = 0;
    for (i, &s) in samples.iter().enumerate().skip(1) {
        if s > samples[b] {
            b = i;
        }
    }
    b
}

/// Rotate heading `w` toward sensor direction `d` (polar angle `phi` from `w`) by
/// `phi * ra / sa` in the plane of `w` and `d` (Physarealm's turn rule: with RA = SA the agent
/// turns fully onto the best sensor).
#[inline]
pub fn turn(w: Vec3, d: Vec3, phi: f32, ra_over_sa: f32) -> Vec3 {
    if phi == 0.0 {
        return w;
    }
    let a = phi * ra_over_sa;
    turn_by(w, d, a.cos(), a.sin())
}

/// [`turn`] with the cosine and sine of the turn angle given (precomputed per sensor): the
/// same bits, without trigonometry per agent.
#[inline]
pub fn turn_by(w: Vec3, d: Vec3, cos_a: f32, sin_a: f32) -> Vec3 {
    let p = (d - d.dot(w) * w).normalize_or_zero();
    if p == Vec3::ZERO {
        return w;
    }
    (cos_a * w + sin_a * p).normalize()
}
