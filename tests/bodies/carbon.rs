//! Tests of `bodies::carbon` (the carbon-fibre rib material).

use deep_trails::bodies::carbon::*;

#[test]
fn an_isotropic_ply_stays_isotropic_and_t300_gives_a_third_of_e1() {
    let (e, nu) = (70e9, 0.3);
    let iso = Ply {
        e1: e,
        e2: e,
        g12: e / (2.0 * (1.0 + nu)),
        nu12: nu,
    };
    let (eq, nuq) = iso.quasi_isotropic();
    assert!((eq - e).abs() < 1e-6 * e && (nuq - nu).abs() < 1e-12);
    // Hand calculation from the invariants: E = 54.1 GPa, nu = 0.307 (about E1 / 2.5).
    let (eq, nuq) = Ply::T300_EPOXY.quasi_isotropic();
    assert!((eq - 54.13e9).abs() < 0.05e9, "{eq}");
    assert!((nuq - 0.3066).abs() < 1e-3, "{nuq}");
}
