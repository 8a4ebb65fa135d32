//! Single-point and single-element tests of `*MAT_PLASTIC_KINEMATIC` (LS-DYNA material
//! model 3, Theory Manual):
//! yield at SIGY, hardening slope ETAN, kinematic vs isotropic reversal (BETA), Cowper-Symonds
//! rate scaling 1 + (rate/C)^(1/P) for VP = 0 and VP = 1, failure at FS and element erosion.

use deep_trails::fe::hourglass::HourglassProps;
use deep_trails::fe::material::{IpState, Material, PlasticKinematic};
use deep_trails::fe::model::HourglassForm;
use deep_trails::fe::shell::{self, ElementState, ShellProps};
use glam::DVec3;

fn steel() -> PlasticKinematic {
    PlasticKinematic {
        id: 1,
        ro: 7850.0,
        e: 2e11,
        pr: 0.3,
        sigy: 2.5e8,
        etan: 0.0,
        beta: 1.0,
        src: 0.0,
        srp: 0.0,
        fs: 0.0,
        vp: 0.0,
    }
}

/// Drive a uniaxial-stress path: axial strain rate `rate` for `n` steps of `dt`, with the lateral
/// rate solved each step (secant) so that sigma_yy stays 0. Returns (axial strain, sigma_xx, lateral rate).
fn uniaxial(
    m: &PlasticKinematic,
    ip: &mut IpState,
    rate: f64,
    dt: f64,
    n: usize,
) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::with_capacity(n);
    let mut eps = 0.0;
    let mut lat = -m.pr * rate;
    for _ in 0..n {
        let syy = |l: f64| {
            let mut t = *ip;
            m.update(&mut t, [rate, l, 0.0], dt);
            t.sigma[1]
        };
        let (mut a, mut fa) = (lat, syy(lat));
        let (mut b, mut fb) = (lat * 1.01 - 1e-9, syy(lat * 1.01 - 1e-9));
        for _ in 0..60 {
            if fa.abs() < 1e-9 * m.sigy || fb == fa {
                break;
            }
            let c = b - fb * (b - a) / (fb - fa);
            a = b;
            fa = fb;
            b = c;
            fb = syy(c);
        }
        lat = if fa.abs() < fb.abs() { a } else { b };
        m.update(ip, [rate, lat, 0.0], dt);
        eps += rate * dt;
        out.push((eps, ip.sigma[0], lat));
    }
    out
}

#[test]
fn yields_at_sigy_and_hardens_with_etan() {
    let mut m = steel();
    let mut ip = IpState::default();
    let path = uniaxial(&m, &mut ip, 1.0, 1e-5, 400); // to 0.4 % strain; yield at 0.125 %
    let ey = m.sigy / m.e;
    for &(e, s, _) in &path {
        if e < ey * 0.999 {
            assert!((s - m.e * e).abs() < 1e-6 * m.sigy, "elastic {e} {s}");
        } else if e > ey * 1.01 {
            assert!((s - m.sigy).abs() < 1e-6 * m.sigy, "plateau {e} {s}");
        }
    }
    // Hardening: the uniaxial tangent after yield equals ETAN.
    m.etan = 2e10;
    let mut ip = IpState::default();
    let path = uniaxial(&m, &mut ip, 1.0, 1e-5, 400);
    let (e1, s1, _) = path[250];
    let (e2, s2, _) = path[399];
    let slope = (s2 - s1) / (e2 - e1);
    assert!(
        (slope / m.etan - 1.0).abs() < 1e-6,
        "slope {slope:e} vs ETAN {:e}",
        m.etan
    );
    // The stress follows SIGY + ETAN (eps - eps_y).
    let expect = m.sigy + m.etan * (e2 - ey);
    assert!((s2 / expect - 1.0).abs() < 1e-6, "{s2} vs {expect}");
}

#[test]
fn beta_mixes_kinematic_and_isotropic_reversal() {
    // Load to sigma_max on the hardening branch, then reverse: isotropic (BETA 1) re-yields at
    // -sigma_max, kinematic (BETA 0) at sigma_max - 2 SIGY (Prager).
    for beta in [0.0, 1.0] {
        let m = PlasticKinematic {
            etan: 2e10,
            beta,
            ..steel()
        };
        let mut ip = IpState::default();
        let up = uniaxial(&m, &mut ip, 1.0, 1e-5, 400);
        let smax = up.last().unwrap().1;
        let down = uniaxial(&m, &mut ip, -1.0, 1e-6, 6000);
        // Re-yield: first step whose stress departs from the elastic line.
        let mut prev = smax;
        let mut reyield = None;
        for &(_, s, _) in &down {
            let ds = prev - s;
            if ds < 0.99 * m.e * 1e-6 {
                reyield = Some(prev);
                break;
            }
            prev = s;
        }
        let r = reyield.expect("re-yields");
        let expect = if beta == 1.0 {
            -smax
        } else {
            smax - 2.0 * m.sigy
        };
        assert!(
            (r - expect).abs() < 0.01 * m.sigy,
            "beta {beta}: re-yield {r:e} vs {expect:e}"
        );
    }
}

#[test]
fn cowper_symonds_scales_the_plateau() {
    let (c, p) = (40.0, 5.0);
    for vp in [0.0, 1.0] {
        let m = PlasticKinematic {
            src: c,
            srp: p,
            vp,
            ..steel()
        };
        let rate = 100.0;
        let mut ip = IpState::default();
        let path = uniaxial(&m, &mut ip, rate, 1e-7, 1500); // 1.5 % strain
        let (_, s, lat) = *path.last().unwrap();
        // VP = 1: the effective plastic strain rate, which equals the axial rate on the plateau.
        // VP = 0: the total strain rate sqrt(d_xx^2 + d_yy^2) of the driven path.
        let r = if vp == 1.0 {
            rate
        } else {
            (rate * rate + lat * lat).sqrt()
        };
        let expect = m.sigy * (1.0 + (r / c).powf(1.0 / p));
        assert!(
            (s / expect - 1.0).abs() < 2e-3,
            "VP {vp}: plateau {s:e} vs {expect:e}"
        );
    }
    // Elastic response is rate independent for VP = 1.
    let m = PlasticKinematic {
        src: c,
        srp: p,
        vp: 1.0,
        ..steel()
    };
    let mut ip = IpState::default();
    m.update(&mut ip, [1e3, -0.3e3, 0.0], 1e-6);
    let mut e = IpState::default();
    Material::Elastic(deep_trails::fe::material::Elastic {
        id: 1,
        ro: 1.0,
        e: m.e,
        pr: m.pr,
    })
    .update(&mut e, [1e3, -0.3e3, 0.0], 1e-6);
    assert_eq!(ip.sigma, e.sigma);
}

#[test]
fn fails_at_fs_and_the_element_erodes() {
    let m = PlasticKinematic {
        fs: 0.01,
        ..steel()
    };
    let mut ip = IpState::default();
    let path = uniaxial(&m, &mut ip, 1.0, 1e-5, 1300);
    assert!(ip.failed && ip.eps_p >= 0.01, "eps_p {}", ip.eps_p);
    // Failure happens when the effective plastic strain first reaches FS: not before.
    let i_fail = path.iter().position(|p| p.1 == 0.0).unwrap();
    let e_fail = path[i_fail].0;
    assert!(
        e_fail > 0.01 + m.sigy / m.e * 0.9 && e_fail < 0.0125,
        "failed at total strain {e_fail}"
    );
    // One element stretched in x: both integration points fail and the element is deleted.
    let props = ShellProps::new(
        Material::PlasticKinematic(m.clone()),
        0.002,
        2,
        5.0 / 6.0,
        HourglassProps {
            form: HourglassForm::Stiffness,
            qm: 0.1,
        },
        false,
        0,
    );
    let x = [
        DVec3::ZERO,
        DVec3::new(0.1, 0.0, 0.0),
        DVec3::new(0.1, 0.1, 0.0),
        DVec3::new(0.0, 0.1, 0.0),
    ];
    let v = x.map(|p| DVec3::new(p.x, -0.5 * p.y, 0.0));
    let mut ips = [IpState::default(); 2];
    let mut st = ElementState::default();
    let mut out = [DVec3::ZERO; 8];
    let mut steps = 0;
    while !st.eroded && steps < 5000 {
        shell::element_forces(
            &x,
            &v,
            &[DVec3::ZERO; 4],
            &props,
            m.ro,
            1e-5,
            false,
            &mut ips,
            &mut st,
            &mut out,
        )
        .unwrap();
        steps += 1;
    }
    assert!(st.eroded, "element not eroded after {steps} steps");
    assert!(ips.iter().all(|ip| ip.failed));
    shell::element_forces(
        &x,
        &v,
        &[DVec3::ZERO; 4],
        &props,
        m.ro,
        1e-5,
        false,
        &mut ips,
        &mut st,
        &mut out,
    )
    .unwrap();
    assert!(
        out.iter().all(|f| *f == DVec3::ZERO),
        "an eroded element carries no load"
    );
}
