//! The bare shell's stress per element, for placing and orienting bodies.

use crate::fe::shell::local_geometry;
use crate::fe::state::FeState;
use glam::{DVec3, Vec3};
use serde::{Deserialize, Serialize};

/// Which stress measure drives the placement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum StressMeasure {
    /// Von Mises stress, the larger of the shell's top and bottom surfaces.
    #[default]
    VonMises,
    /// Largest principal stress magnitude of the top and bottom surfaces.
    Principal,
}

/// One element's stress.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementStress {
    /// The chosen measure [Pa].
    pub magnitude: f64,
    /// Unit direction of the principal stress of largest magnitude, on the surface (top or
    /// bottom) where the measure is largest, in world axes.
    pub direction: Vec3,
    /// Element centre in the reference shape [m].
    pub centre: Vec3,
    /// Element area in the reference shape [m^2].
    pub area: f64,
}

/// Principal stresses and the angle of the first from local x of an in-plane stress
/// [xx, yy, xy] (Mohr's circle: s = c +- r, tan 2 theta = 2 s_xy / (s_xx - s_yy); e.g.
/// Timoshenko & Goodier, Theory of Elasticity, section 9).
pub fn principal(s: &[f64]) -> (f64, f64, f64) {
    let c = 0.5 * (s[0] + s[1]);
    let r = (0.25 * (s[0] - s[1]).powi(2) + s[2] * s[2]).sqrt();
    let theta = 0.5 * (2.0 * s[2]).atan2(s[0] - s[1]);
    (c + r, c - r, theta)
}

/// Stress of every element of the FE state (its current, final state), in element order.
pub fn element_stresses(state: &FeState, measure: StressMeasure) -> Vec<ElementStress> {
    (0..state.conn.len())
        .map(|e| {
            let nip = state.parts[state.elem_part[e] as usize].nip;
            let ips = &state.ips[e * state.nip_stride..e * state.nip_stride + nip];
            let x: [DVec3; 4] = std::array::from_fn(|i| state.x[state.conn[e][i] as usize]);
            let x0: [DVec3; 4] = std::array::from_fn(|i| state.x0[state.conn[e][i] as usize]);
            let mut best = (f64::NEG_INFINITY, 0.0);
            for ip in [&ips[0], &ips[nip - 1]] {
                let (s1, s2, theta) = principal(&ip.sigma[..3]);
                let m = match measure {
                    StressMeasure::VonMises => crate::fe::material::von_mises(&ip.sigma[..3]),
                    StressMeasure::Principal => s1.abs().max(s2.abs()),
                };
                let angle = if s1.abs() >= s2.abs() {
                    theta
                } else {
                    theta + std::f64::consts::FRAC_PI_2
                };
                if m > best.0 {
                    best = (m, angle);
                }
            }
            let direction = local_geometry(&x).map_or(Vec3::X, |g| {
                (best.1.cos() * g.r[0] + best.1.sin() * g.r[1]).as_vec3()
            });
            let centre = if state.triangle[e] {
                (x0[0] + x0[1] + x0[2]) / 3.0
            } else {
                0.25 * (x0[0] + x0[1] + x0[2] + x0[3])
            };
            let area = local_geometry(&x0).map_or(0.0, |g| g.area);
            ElementStress {
                magnitude: best.0.max(0.0),
                direction,
                centre: centre.as_vec3(),
                area,
            }
        })
        .collect()
}
