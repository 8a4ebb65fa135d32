//! The carbon-fibre rib material: unidirectional T300 carbon / epoxy plies laid up
//! quasi-isotropically, as one isotropic in-plane stiffness for a shell strip.

use serde::{Deserialize, Serialize};

/// In-plane properties of one unidirectional ply [Pa, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ply {
    /// Modulus along the fibres E1 [Pa].
    pub e1: f64,
    /// Modulus across the fibres E2 [Pa].
    pub e2: f64,
    /// In-plane shear modulus G12 [Pa].
    pub g12: f64,
    /// Major Poisson's ratio nu12 [1].
    pub nu12: f64,
}

impl Ply {
    /// T300 carbon / BSL914C epoxy at fibre volume fraction 0.6 (Soden, Hinton & Kaddour,
    /// "Lamina properties, lay-up configurations and loading conditions for a range of fibre
    /// reinforced composite laminates", Composites Science and Technology 58 (1998) 1011-1022,
    /// Table 1): E1 = 138 GPa, E2 = 11 GPa, G12 = 5.5 GPa, nu12 = 0.28.
    pub const T300_EPOXY: Ply = Ply {
        e1: 138e9,
        e2: 11e9,
        g12: 5.5e9,
        nu12: 0.28,
    };

    /// Young's modulus and Poisson's ratio of a quasi-isotropic laminate of this ply
    /// ([0/45/-45/90]s and the like): E = (U1^2 - U4^2) / U1, nu = U4 / U1 from the stiffness
    /// invariants U1 = (3 Q11 + 3 Q22 + 2 Q12 + 4 Q66) / 8, U4 = (Q11 + Q22 + 6 Q12 - 4 Q66) / 8
    /// (Tsai & Pagano, "Invariant properties of composite materials", 1968; Jones, Mechanics of
    /// Composite Materials, 2nd ed., section 2.9).
    pub fn quasi_isotropic(&self) -> (f64, f64) {
        let nu21 = self.nu12 * self.e2 / self.e1;
        let d = 1.0 - self.nu12 * nu21;
        let (q11, q22, q12, q66) = (self.e1 / d, self.e2 / d, self.nu12 * self.e2 / d, self.g12);
        let u1 = (3.0 * q11 + 3.0 * q22 + 2.0 * q12 + 4.0 * q66) / 8.0;
        let u4 = (q11 + q22 + 6.0 * q12 - 4.0 * q66) / 8.0;
        ((u1 * u1 - u4 * u4) / u1, u4 / u1)
    }
}

/// Density of the T300 / epoxy laminate by the rule of mixtures, rho = Vf rho_f + (1 - Vf) rho_m
/// with Vf = 0.6, T300 fibre 1760 kg/m^3 (Toray T300 data sheet) and epoxy 1200 kg/m^3 [kg/m^3].
pub const T300_EPOXY_DENSITY: f64 = 0.6 * 1760.0 + 0.4 * 1200.0;
