//! Tests of `fe::mass` (lumped mass, rotary inertia and DT2MS mass scaling (LS-DYNA Theory Manual).

use deep_trails::fe::mass::*;

#[test]
fn scaled_density_reaches_target_step() {
    let (e, pr, rho, l) = (1.3e10, 0.284, 1950.0, 0.01);
    let r = scaled_density(rho, e, pr, l, -1e-5);
    let c = element_wave_speed(r, e, pr);
    assert!((l / c - 1e-5).abs() < 1e-15);
    assert_eq!(scaled_density(rho, e, pr, l, -1e-9), rho);
}
