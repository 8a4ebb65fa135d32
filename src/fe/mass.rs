//! Lumped mass, rotary inertia and DT2MS mass scaling (reference fe.md §3.3, §3.4).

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

/// Scaled rotary inertia of one element's share at a node: m_eI (A/9 + t^2/12) (OpenRadioss
/// starter cinmas.F, FAC = 9 for the Belytschko family; fe.md §3.3).
pub fn rotary_inertia(m_node: f64, area: f64, t: f64) -> f64 {
    m_node * (area / 9.0 + t * t / 12.0)
}

/// DT2MS < 0 mass scaling: the density that brings the element step L_s / c up to |DT2MS|,
/// rho' = E / (1 - nu^2) (|DT2MS| / L_s)^2, or `rho` when the element is already slower (fe.md §3.4).
pub fn scaled_density(rho: f64, e: f64, pr: f64, length: f64, dt2ms: f64) -> f64 {
    if dt2ms >= 0.0 {
        return rho;
    }
    let target = -dt2ms;
    let c = (e / (rho * (1.0 - pr * pr))).sqrt();
    if length / c >= target {
        rho
    } else {
        e / (1.0 - pr * pr) * (target / length).powi(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaled_density_reaches_target_step() {
        let (e, pr, rho, l) = (1.3e10, 0.284, 1950.0, 0.01);
        let r = scaled_density(rho, e, pr, l, -1e-5);
        let c = (e / (r * (1.0 - pr * pr))).sqrt();
        assert!((l / c - 1e-5).abs() < 1e-15);
        assert_eq!(scaled_density(rho, e, pr, l, -1e-9), rho);
    }
}
