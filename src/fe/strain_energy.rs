//! Elastic strain energy held by each shell element in its current state, for the share of the
//! load a part carries (the ribs of an ornamented shell against the shell around them).

use super::shell::local_geometry;
use super::state::FeState;
use glam::DVec3;

/// Strain energy of element `e` in J from its integration-point stresses: the complementary
/// energy density of linear isotropic plane stress with transverse shear,
/// u = (s_xx^2 + s_yy^2 - 2 nu s_xx s_yy) / (2 E) + (s_xy^2 + s_yz^2 + s_xz^2) / (2 G)
/// (Timoshenko & Goodier, Theory of Elasticity, 3rd ed., section 82), integrated through the
/// thickness with the section's Gauss weights and over the element's current projected area.
/// Equal to the stored energy while the material stays elastic; an eroded element holds none.
pub fn element_strain_energy(state: &FeState, e: usize) -> f64 {
    if state.elem[e].eroded {
        return 0.0;
    }
    let part = &state.parts[state.elem_part[e] as usize];
    let (_, young, nu) = part.material.elastic_constants();
    let shear = young / (2.0 * (1.0 + nu));
    let x: [DVec3; 4] = std::array::from_fn(|i| state.x[state.conn[e][i] as usize]);
    let Some(g) = local_geometry(&x) else {
        return 0.0;
    };
    let ips = &state.ips[e * state.nip_stride..e * state.nip_stride + part.nip];
    let per_area: f64 = ips
        .iter()
        .zip(&part.w)
        .map(|(ip, w)| {
            let s = &ip.sigma;
            let normal = (s[0] * s[0] + s[1] * s[1] - 2.0 * nu * s[0] * s[1]) / (2.0 * young);
            let shear_part = (s[2] * s[2] + s[3] * s[3] + s[4] * s[4]) / (2.0 * shear);
            w * (normal + shear_part)
        })
        .sum();
    per_area * g.area
}

/// Mass of element `e` in kg (density without mass scaling x thickness x reference area).
pub fn element_mass(state: &FeState, e: usize) -> f64 {
    let part = &state.parts[state.elem_part[e] as usize];
    let (ro, _, _) = part.material.elastic_constants();
    let x: [DVec3; 4] = std::array::from_fn(|i| state.x0[state.conn[e][i] as usize]);
    local_geometry(&x).map_or(0.0, |g| ro * part.thickness * g.area)
}
