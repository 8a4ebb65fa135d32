//! Shell materials: `*MAT_ELASTIC` (MAT_001) and `*MAT_PLASTIC_KINEMATIC` (MAT_003), plane stress.
//!
//! A material updates one through-thickness integration point ([`IpState`]) from the in-plane
//! strain rate (d_xx, d_yy, 2 d_xy) over a step. Transverse shear is elastic for both (LS-DYNA
//! behaviour, Theory Manual, BT shell) and is handled by the element.

pub mod elastic;
pub mod plastic_kinematic;

pub use elastic::Elastic;
pub use plastic_kinematic::PlasticKinematic;

use super::error::ModelError;

/// State at one integration point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct IpState {
    /// Stress in the co-rotational frame [xx, yy, xy, yz, xz] in Pa.
    pub sigma: [f64; 5],
    /// Back stress [xx, yy, xy] in Pa (kinematic hardening).
    pub alpha: [f64; 3],
    /// Effective plastic strain.
    pub eps_p: f64,
    /// The point has failed (effective plastic strain reached FS) and carries no stress.
    pub failed: bool,
}

/// A material as read from the deck.
#[derive(Debug, Clone, PartialEq)]
pub enum Material {
    /// `*MAT_ELASTIC`.
    Elastic(Elastic),
    /// `*MAT_PLASTIC_KINEMATIC`.
    PlasticKinematic(PlasticKinematic),
}

impl Material {
    /// Material id.
    pub fn id(&self) -> u32 {
        match self {
            Material::Elastic(m) => m.id,
            Material::PlasticKinematic(m) => m.id,
        }
    }
    /// (density kg/m^3, Young's modulus Pa, Poisson's ratio).
    pub fn elastic_constants(&self) -> (f64, f64, f64) {
        match self {
            Material::Elastic(m) => (m.ro, m.e, m.pr),
            Material::PlasticKinematic(m) => (m.ro, m.e, m.pr),
        }
    }
    /// Plane-stress wave speed c = sqrt(E / (rho (1 - nu^2))) in m/s (LS-DYNA Theory Manual, time step
    /// control).
    pub fn plate_wave_speed(&self) -> f64 {
        let (ro, e, pr) = self.elastic_constants();
        (e / (ro * (1.0 - pr * pr))).sqrt()
    }

    pub(crate) fn validate(&self) -> Result<(), ModelError> {
        let (ro, e, pr) = self.elastic_constants();
        let bad = |m: &str| ModelError::Invalid {
            what: super::error::Subject::Material(self.id()),
            message: m.into(),
        };
        if !(ro > 0.0 && ro.is_finite() && e > 0.0 && e.is_finite()) {
            return Err(bad("RO and E must be positive"));
        }
        if !(pr > -1.0 && pr < 0.5) {
            return Err(bad("PR must be in (-1, 0.5)"));
        }
        if let Material::PlasticKinematic(m) = self {
            if !(m.sigy > 0.0) {
                return Err(bad("SIGY must be positive"));
            }
            if !(m.etan >= 0.0 && m.etan < m.e) {
                return Err(bad("ETAN must be in [0, E)"));
            }
            if !(0.0..=1.0).contains(&m.beta) {
                return Err(bad("BETA must be in [0, 1]"));
            }
            if m.src < 0.0 || m.srp < 0.0 || m.fs < 0.0 {
                return Err(bad("SRC, SRP and FS must be >= 0"));
            }
            if m.vp != 0.0 && m.vp != 1.0 {
                return Err(bad("VP must be 0 or 1"));
            }
        }
        Ok(())
    }

    /// Update the in-plane stress of `ip` for the strain rate `d` = [d_xx, d_yy, 2 d_xy] over `dt`.
    #[inline]
    pub fn update(&self, ip: &mut IpState, d: [f64; 3], dt: f64) {
        match self {
            Material::Elastic(m) => m.update(ip, d, dt),
            Material::PlasticKinematic(m) => m.update(ip, d, dt),
        }
    }

    /// Shear modulus G = E / (2 (1 + nu)) in Pa.
    pub fn shear_modulus(&self) -> f64 {
        let (_, e, pr) = self.elastic_constants();
        e / (2.0 * (1.0 + pr))
    }
}

/// Plane-stress elastic increment: sigma += C_ps d dt (Hooke's law in plane stress).
#[inline]
pub(crate) fn plane_stress_increment(e: f64, pr: f64, d: [f64; 3], dt: f64) -> [f64; 3] {
    let c = e / (1.0 - pr * pr);
    [
        c * (d[0] + pr * d[1]) * dt,
        c * (d[1] + pr * d[0]) * dt,
        0.5 * c * (1.0 - pr) * d[2] * dt,
    ]
}

/// Von Mises equivalent of a plane-stress state [xx, yy, xy] (transverse shear ignored).
#[inline]
pub fn von_mises(s: &[f64]) -> f64 {
    (s[0] * s[0] - s[0] * s[1] + s[1] * s[1] + 3.0 * s[2] * s[2])
        .max(0.0)
        .sqrt()
}
