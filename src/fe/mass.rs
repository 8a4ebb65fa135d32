//! Lumped mass, rotary inertia and DT2MS mass scaling (LS-DYNA Theory Manual; OpenRadioss
//! starter `cinmas.F`).

/// Translational mass per element slot: rho t A / 4 on each quad node (row sum of the bilinear
/// consistent mass on a parallelogram); a triangle gives rho t A / 3 to its three nodes.
pub fn element_nodal_mass(rho: f64, t: f64, area: f64, triangle: bool) -> [f64; 4] {
    let m = rho * t * area;
    if triangle {
        [m / 3.0, m / 3.0, m / 3.0, 0.0]
    } else {
        [m / 4.0; 4]
    }
}

/// Scaled rotary inertia of one element's share at a node: m_eI (alpha A + t^2/12), with
/// alpha = 1/9 as in OpenRadioss's starter (cinmas.F, FAC = 9 for the Belytschko family) unless the transverse-shear/rotation mode would then outrun the membrane one.
///
/// Derivation (square element, side h, lumped mass m = rho t h^2 / 4): the mode theta uniform
/// plus w = beta theta x has omega^2 = 4 k G / (rho h^2) (1 + beta)^2 / (beta^2 + 4 alpha), at
/// most 4 k G (1 + 1/(4 alpha)) / (rho h^2); the uniform dilatation has omega^2 =
/// 4 E / ((1 - nu) rho h^2). Keeping the first 10 % below the second needs
/// alpha >= 1.1 / (4 (2 (1 + nu) / ((1 - nu) k) - 1)); e.g. 0.196 for nu = 0, k = 5/6.
pub fn rotary_inertia(m_node: f64, area: f64, t: f64, alpha: f64) -> f64 {
    m_node * (alpha * area + t * t / 12.0)
}

/// The rotary-inertia area factor alpha for Poisson's ratio `nu` and shear factor `k` (see
/// [`rotary_inertia`]).
pub fn rotary_inertia_factor(nu: f64, k: f64) -> f64 {
    let r = 2.0 * (1.0 + nu) / ((1.0 - nu) * k) - 1.0;
    (1.0f64 / 9.0).max(1.1 / (4.0 * r))
}

/// Dilatational wave speed of the one-point element, c = sqrt(E / (rho (1 - nu))).
///
/// The uniform dilatation of a square element (side h, lumped mass) has omega^2 =
/// 4 E / ((1 - nu) rho h^2), so its exact critical step is 2 / omega = h / c with this c. The
/// LS-DYNA form sqrt(E / (rho (1 - nu^2))) (Theory Manual, time step control) gives a step sqrt(1 + nu) times longer,
/// beyond the element's stability limit for nu > 0.23 at TSSFAC 0.9; we use the exact one.
pub fn element_wave_speed(rho: f64, e: f64, nu: f64) -> f64 {
    (e / (rho * (1.0 - nu))).sqrt()
}

/// DT2MS < 0 mass scaling: the density that brings the element step L_s / c up to |DT2MS|,
/// rho' = E / (1 - nu) (|DT2MS| / L_s)^2 (LS-DYNA *CONTROL_TIMESTEP DT2MS < 0, with the wave speed of
/// [`element_wave_speed`]), or `rho` when the element is already slower.
pub fn scaled_density(rho: f64, e: f64, pr: f64, length: f64, dt2ms: f64) -> f64 {
    if dt2ms >= 0.0 {
        return rho;
    }
    let target = -dt2ms;
    if length / element_wave_speed(rho, e, pr) >= target {
        rho
    } else {
        e / (1.0 - pr) * (target / length).powi(2)
    }
}
