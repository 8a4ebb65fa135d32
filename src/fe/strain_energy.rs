//! Elastic strain energy held by each shell element in its current state, for the share of the
//! load a part carries (the ribs of an ornamented shell against the shell around them).

use super::shell::local_geometry;
use super::state::FeState;
use glam::DVec3;

/// One element's strain energy by the way it is stored [J].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnergyParts {
    /// In-plane energy of the thickness-mean stress (stretching) [J].
    pub membrane: f64,
    /// In-plane energy of the rest of the stress through the thickness (bending) [J].
    pub bending: f64,
    /// Transverse shear energy [J].
    pub shear: f64,
}

impl EnergyParts {
    /// Membrane + bending + shear [J].
    pub fn total(&self) -> f64 {
        self.membrane + self.bending + self.shear
    }
}

/// In-plane complementary energy density of linear isotropic plane stress [J/m^3].
fn in_plane(s: &[f64], young: f64, nu: f64) -> f64 {
    (s[0] * s[0] + s[1] * s[1] - 2.0 * nu * s[0] * s[1] + 2.0 * (1.0 + nu) * s[2] * s[2])
        / (2.0 * young)
}

/// Strain energy of element `e` in J, split into membrane, bending and transverse shear, from
/// its integration-point stresses: the complementary energy density of linear isotropic plane
/// stress with transverse shear,
/// u = (s_xx^2 + s_yy^2 - 2 nu s_xx s_yy) / (2 E) + (s_xy^2 + s_yz^2 + s_xz^2) / (2 G)
/// (Timoshenko & Goodier, Theory of Elasticity, 3rd ed., section 82), integrated through the
/// thickness with the section's Gauss weights and over the element's current projected area.
/// The membrane part is that of the thickness-mean in-plane stress, the bending part the rest
/// of the in-plane energy (for stress linear through the thickness the two add up exactly, the
/// cross term of mean and linear parts integrating to zero about the mid-surface).
/// Equal to the stored energy while the material stays elastic; an eroded element holds none.
pub fn element_strain_energy_parts(state: &FeState, e: usize) -> EnergyParts {
    if state.elem[e].eroded {
        return EnergyParts::default();
    }
    let part = &state.parts[state.elem_part[e] as usize];
    let (_, young, nu) = part.material.elastic_constants();
    let shear = young / (2.0 * (1.0 + nu));
    let x: [DVec3; 4] = std::array::from_fn(|i| state.x[state.conn[e][i] as usize]);
    let Some(g) = local_geometry(&x) else {
        return EnergyParts::default();
    };
    let ips = &state.ips[e * state.nip_stride..e * state.nip_stride + part.nip];
    let (mut plane, mut transverse, mut mean) = (0.0, 0.0, [0.0; 3]);
    for (ip, w) in ips.iter().zip(&part.w) {
        let s = &ip.sigma;
        plane += w * in_plane(s, young, nu);
        transverse += w * (s[3] * s[3] + s[4] * s[4]) / (2.0 * shear);
        for (m, v) in mean.iter_mut().zip(s) {
            *m += w * v;
        }
    }
    let t: f64 = part.w[..part.nip].iter().sum();
    let membrane = if t > 0.0 {
        in_plane(&mean.map(|m| m / t), young, nu) * t
    } else {
        0.0
    };
    EnergyParts {
        membrane: membrane * g.area,
        bending: (plane - membrane).max(0.0) * g.area,
        shear: transverse * g.area,
    }
}

/// Strain energy of element `e` in J: the sum of [`element_strain_energy_parts`].
pub fn element_strain_energy(state: &FeState, e: usize) -> f64 {
    element_strain_energy_parts(state, e).total()
}

/// Mass of element `e` in kg (density without mass scaling x thickness x reference area).
pub fn element_mass(state: &FeState, e: usize) -> f64 {
    let part = &state.parts[state.elem_part[e] as usize];
    let (ro, _, _) = part.material.elastic_constants();
    let x: [DVec3; 4] = std::array::from_fn(|i| state.x0[state.conn[e][i] as usize]);
    local_geometry(&x).map_or(0.0, |g| ro * part.thickness * g.area)
}
