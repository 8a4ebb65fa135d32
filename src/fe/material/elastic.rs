//! `*MAT_ELASTIC` (LS-DYNA MAT_001): isotropic linear elastic, plane stress.

use super::{IpState, plane_stress_increment};

/// Isotropic elastic material.
#[derive(Debug, Clone, PartialEq)]
pub struct Elastic {
    /// Material id MID.
    pub id: u32,
    /// Density RO in kg/m^3.
    pub ro: f64,
    /// Young's modulus E in Pa.
    pub e: f64,
    /// Poisson's ratio PR.
    pub pr: f64,
}

impl Elastic {
    /// Hypoelastic plane-stress update in the co-rotational frame (LS-DYNA Theory Manual, BT shell).
    #[inline]
    pub fn update(&self, ip: &mut IpState, d: [f64; 3], dt: f64) {
        let ds = plane_stress_increment(self.e, self.pr, d, dt);
        ip.sigma[0] += ds[0];
        ip.sigma[1] += ds[1];
        ip.sigma[2] += ds[2];
    }
}
