//! Tests of `fe::damping` (ways to reach the static state).

use deep_trails::fe::damping::*;

#[test]
fn damped_update_decays_free_velocity() {
    let mut v = 1.0;
    for _ in 0..100 {
        v = damped_velocity(v, 0.0, 0.01, 10.0);
    }
    // Exact decay exp(-D t) = exp(-10) vs the rational (1 - 0.05)/(1 + 0.05) per step.
    assert!((v - (0.95f64 / 1.05).powi(100)).abs() < 1e-15);
    assert!((v - (-10.0f64).exp()).abs() < 1e-5);
}
