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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seventeen_sensors_are_unit_and_on_two_rings() {
        let sa = 45f32.to_radians();
        let cone = SensorCone::new(2, 8, sa);
        assert_eq!(cone.len(), 17);
        let w = Vec3::new(0.3, -0.5, 0.8).normalize();
        let dirs: Vec<Vec3> = cone.directions(w).collect();
        assert!((dirs[0] - w).length() < 1e-6, "axial sensor on the heading");
        for d in &dirs {
            assert!((d.length() - 1.0).abs() < 1e-5);
        }
        for (ring, phi) in [(0usize, sa / 2.0), (1, sa)] {
            let ring_dirs = &dirs[1 + ring * 8..1 + (ring + 1) * 8];
            for d in ring_dirs {
                assert!((d.dot(w).clamp(-1.0, 1.0).acos() - phi).abs() < 1e-4);
            }
            // Even azimuth spacing: consecutive projections 45 degrees apart.
            let (u, v) = frame(w);
            let az: Vec<f32> = ring_dirs.iter().map(|d| d.dot(v).atan2(d.dot(u))).collect();
            for i in 0..8 {
                let mut da = az[(i + 1) % 8] - az[i];
                da = da.rem_euclid(std::f32::consts::TAU);
                assert!(
                    (da - std::f32::consts::FRAC_PI_4).abs() < 1e-4,
                    "azimuth step {da}"
                );
            }
        }
    }

    #[test]
    fn frame_is_orthonormal_and_right_handed() {
        for w in [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            -Vec3::X,
            Vec3::new(1.0, 1.0, 1.0).normalize(),
        ] {
            let (u, v) = frame(w);
            assert!(u.dot(w).abs() < 1e-6 && v.dot(w).abs() < 1e-6 && u.dot(v).abs() < 1e-6);
            assert!((u.cross(v) - w).length() < 1e-5);
        }
    }

    #[test]
    fn best_prefers_axial_on_ties_and_turn_reaches_the_sensor() {
        assert_eq!(best(&[1.0, 1.0, 0.5]), 0);
        assert_eq!(best(&[1.0, 2.0, 2.0]), 1);
        let w = Vec3::Z;
        let d = Vec3::new(45f32.to_radians().sin(), 0.0, 45f32.to_radians().cos());
        let full = turn(w, d, 45f32.to_radians(), 1.0);
        assert!((full - d).length() < 1e-5);
        let half = turn(w, d, 45f32.to_radians(), 0.5);
        assert!((half.dot(w).acos() - 22.5f32.to_radians()).abs() < 1e-5);
    }
}
