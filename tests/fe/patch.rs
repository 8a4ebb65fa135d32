//! Element-level checks of the Belytschko-Tsay shell (MacNeal & Harder, FEAD 1 (1985) 3-20, patch
//! 0.24 x 0.12): membrane and
//! bending patch tests, hourglass orthogonality to linear fields, the power identity, and the
//! critical time step of a square element.

use deep_trails::fe::hourglass::{self, HourglassProps};
use deep_trails::fe::material::{Elastic, IpState, Material};
use deep_trails::fe::model::HourglassForm;
use deep_trails::fe::shell::{self, ElementState, ShellProps};
use deep_trails::fe::warping;
use glam::DVec3;

const PATCH_NODES: [[f64; 2]; 8] = [
    [0.0, 0.0],
    [0.24, 0.0],
    [0.24, 0.12],
    [0.0, 0.12],
    [0.04, 0.02],
    [0.18, 0.03],
    [0.16, 0.08],
    [0.08, 0.08],
];
const PATCH_ELEMS: [[usize; 4]; 5] = [
    [0, 1, 5, 4],
    [1, 2, 6, 5],
    [2, 3, 7, 6],
    [3, 0, 4, 7],
    [4, 5, 6, 7],
];

fn props(e: f64, pr: f64, t: f64, qm: f64) -> ShellProps {
    let m = Material::Elastic(Elastic {
        id: 1,
        ro: 1000.0,
        e,
        pr,
    });
    ShellProps::new(
        m,
        t,
        2,
        5.0 / 6.0,
        HourglassProps {
            form: HourglassForm::Stiffness,
            qm,
        },
        true,
        0,
    )
}

fn pt(i: usize) -> DVec3 {
    DVec3::new(PATCH_NODES[i][0], PATCH_NODES[i][1], 0.0)
}

/// Rotate a local in-plane tensor [xx, yy, xy] with frame axis e1 back to global components.
fn to_global(s: [f64; 3], e1: DVec3) -> [f64; 3] {
    let (c, si) = (e1.x, e1.y);
    [
        c * c * s[0] + si * si * s[1] - 2.0 * c * si * s[2],
        si * si * s[0] + c * c * s[1] + 2.0 * c * si * s[2],
        c * si * (s[0] - s[1]) + (c * c - si * si) * s[2],
    ]
}

#[test]
fn membrane_patch_is_exact_and_interior_nodes_balance() {
    // u = 1e-3 (x + y/2), v = 1e-3 (y + x/2) applied as a velocity over dt = 1 (MacNeal-Harder patch: sigma_x = sigma_y = 1333, tau_xy = 400).
    let p = props(1e6, 0.25, 0.001, 0.1);
    let field = |x: DVec3| DVec3::new(1e-3 * (x.x + x.y / 2.0), 1e-3 * (x.y + x.x / 2.0), 0.0);
    let mut force = [DVec3::ZERO; 8];
    for el in PATCH_ELEMS {
        let x: [DVec3; 4] = el.map(pt);
        let v = x.map(field);
        let mut ips = [IpState::default(); 2];
        let mut st = ElementState::default();
        let mut out = [DVec3::ZERO; 8];
        shell::element_forces(
            &x,
            &v,
            &[DVec3::ZERO; 4],
            &p,
            1000.0,
            1.0,
            false,
            &mut ips,
            &mut st,
            &mut out,
        )
        .unwrap();
        let g = shell::local_geometry(&x).unwrap();
        for ip in &ips {
            let s = to_global([ip.sigma[0], ip.sigma[1], ip.sigma[2]], g.r[0]);
            // sigma_x = sigma_y = E/(1-nu^2)(1 + nu) 1e-3 = 1333.33, tau = G 1e-3 = 400.
            assert!((s[0] - 4000.0 / 3.0).abs() < 1e-9, "{s:?}");
            assert!((s[1] - 4000.0 / 3.0).abs() < 1e-9, "{s:?}");
            assert!((s[2] - 400.0).abs() < 1e-9, "{s:?}");
        }
        assert!(
            st.hg.iter().all(|q| q.abs() < 1e-14),
            "hourglass stress {:?}",
            st.hg
        );
        for k in 0..4 {
            force[el[k]] += out[k];
        }
    }
    // Constant stress: the interior nodes are in equilibrium.
    for (i, f) in force.iter().enumerate().skip(4) {
        assert!(f.length() < 1e-12, "interior node {i} force {f}");
    }
}

#[test]
fn bending_patch_curvature_is_exact() {
    // w = 1e-3 (x^2 + xy + y^2)/2, Kirchhoff rotations theta_x = w_y, theta_y = -w_x (Mindlin fibre signs).
    let w = |x: DVec3| 1e-3 * (x.x * x.x + x.x * x.y + x.y * x.y) / 2.0;
    let rot = |x: DVec3| DVec3::new(1e-3 * (x.x / 2.0 + x.y), -1e-3 * (x.x + x.y / 2.0), 0.0);
    let (e, pr, t) = (1e6, 0.25, 0.001);
    let p = props(e, pr, t, 0.1);
    for el in PATCH_ELEMS {
        let x: [DVec3; 4] = el.map(pt);
        let g = shell::local_geometry(&x).unwrap();
        let mut v = [[0.0; 4]; 3];
        let mut om = [[0.0; 4]; 3];
        for i in 0..4 {
            for c in 0..3 {
                v[c][i] = g.r[c].dot(DVec3::new(0.0, 0.0, w(x[i])));
                om[c][i] = g.r[c].dot(rot(x[i]));
            }
        }
        let r = shell::strain_rates(&g, &v, &om);
        // Curvature tensor [k_xx, k_yy, k_xy] = -[w_xx, w_yy, w_xy] = -1e-3 [1, 1, 0.5].
        let k = to_global(
            [r.curvature[0], r.curvature[1], 0.5 * r.curvature[2]],
            g.r[0],
        );
        assert!(
            (k[0] + 1e-3).abs() < 1e-15
                && (k[1] + 1e-3).abs() < 1e-15
                && (k[2] + 0.5e-3).abs() < 1e-15,
            "{k:?}"
        );
        // Moments from the two Gauss points equal D (k_xx + nu k_yy) exactly (2 points integrate z^2).
        let vel = x.map(|q| DVec3::new(0.0, 0.0, w(q)));
        let omg = x.map(rot);
        let mut ips = [IpState::default(); 2];
        let mut st = ElementState::default();
        let mut out = [DVec3::ZERO; 8];
        shell::element_forces(
            &x, &vel, &omg, &p, 1000.0, 1.0, false, &mut ips, &mut st, &mut out,
        )
        .unwrap();
        let mxx: f64 = (0..2).map(|k| p.w[k] * p.z[k] * ips[k].sigma[0]).sum();
        let myy: f64 = (0..2).map(|k| p.w[k] * p.z[k] * ips[k].sigma[1]).sum();
        let mxy: f64 = (0..2).map(|k| p.w[k] * p.z[k] * ips[k].sigma[2]).sum();
        let m = to_global([mxx, myy, mxy], g.r[0]);
        let d = e * t * t * t / (12.0 * (1.0 - pr * pr));
        let expect = [
            d * (-1e-3 - pr * 1e-3),
            d * (-1e-3 - pr * 1e-3),
            d * (1.0 - pr) * -0.5e-3,
        ];
        for c in 0..3 {
            assert!(
                (m[c] - expect[c]).abs() < 1e-12 * d,
                "moment {m:?} vs {expect:?}"
            );
        }
    }
}

#[test]
fn hourglass_rates_vanish_for_linear_fields() {
    let x: [DVec3; 4] = PATCH_ELEMS[1].map(pt);
    let g = shell::local_geometry(&x).unwrap();
    let gamma = hourglass::gamma(&g.x, &g.y, &g.b1, &g.b2);
    for field in [
        |_x: f64, _y: f64| 1.0,
        |x: f64, _y: f64| x,
        |_x: f64, y: f64| y,
        |x: f64, y: f64| 3.0 - 2.0 * x + 5.0 * y,
    ] {
        let q: f64 = (0..4).map(|i| gamma[i] * field(g.x[i], g.y[i])).sum();
        assert!(q.abs() < 1e-15, "gamma . linear = {q}");
    }
    let hx: f64 = (0..4).map(|i| gamma[i] * hourglass::H[i]).sum();
    assert!((hx - 1.0).abs() < 1e-12, "gamma . h = {hx}");
}

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

#[test]
fn internal_power_equals_f_dot_v() {
    // A warped quad with random velocities, a random stress state and random hourglass stresses:
    // sum f.v + m.w must equal A sum_g w_g sigma_g : d_g + Q . qdot (virtual power of the element).
    let mut seed = 7u64;
    let x = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.1, 0.05),
        DVec3::new(1.1, 0.9, -0.04),
        DVec3::new(-0.1, 1.0, 0.06),
    ];
    let p = props(2e9, 0.3, 0.02, 0.1);
    let v: [DVec3; 4] =
        std::array::from_fn(|_| DVec3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)));
    let om: [DVec3; 4] =
        std::array::from_fn(|_| DVec3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)));
    let mut ips = [IpState::default(); 2];
    for ip in &mut ips {
        for s in &mut ip.sigma {
            *s = 1e6 * lcg(&mut seed);
        }
    }
    let mut st = ElementState::default();
    for q in &mut st.hg {
        *q = 10.0 * lcg(&mut seed);
    }
    for q in &mut st.drill {
        *q = 10.0 * lcg(&mut seed);
    }
    let (ips0, hg0, drill0) = (ips, st.hg, st.drill);
    let mut out = [DVec3::ZERO; 8];
    shell::element_forces(
        &x, &v, &om, &p, 1000.0, 0.0, false, &mut ips, &mut st, &mut out,
    )
    .unwrap();
    let fv: f64 = (0..4)
        .map(|i| out[i].dot(v[i]) + out[4 + i].dot(om[i]))
        .sum();
    // Independent evaluation of the stress power.
    let g = shell::local_geometry(&x).unwrap();
    let mut vl = [[0.0; 4]; 3];
    let mut wl = [[0.0; 4]; 3];
    for i in 0..4 {
        for c in 0..3 {
            vl[c][i] = g.r[c].dot(v[i]);
            wl[c][i] = g.r[c].dot(om[i]);
        }
    }
    warping::project_velocities(&g.z, &g.b1, &g.b2, &mut vl);
    let r = shell::strain_rates(&g, &vl, &wl);
    let mut power = 0.0;
    for (k, ip) in ips0.iter().enumerate() {
        let s = ip.sigma;
        let z = p.z[k];
        power += p.w[k]
            * (s[0] * (r.membrane[0] + z * r.curvature[0])
                + s[1] * (r.membrane[1] + z * r.curvature[1])
                + s[2] * (r.membrane[2] + z * r.curvature[2])
                + s[3] * r.shear[0]
                + s[4] * r.shear[1]);
    }
    power *= g.area;
    let gamma = hourglass::gamma(&g.x, &g.y, &g.b1, &g.b2);
    let dot = |a: &[f64; 4]| (0..4).map(|i| gamma[i] * a[i]).sum::<f64>();
    let qdot = [
        dot(&vl[0]),
        dot(&vl[1]),
        dot(&vl[2]),
        dot(&wl[0]),
        dot(&wl[1]),
    ];
    power += (0..5).map(|i| hg0[i] * qdot[i]).sum::<f64>();
    // Drilling penalty: moments on the drill rotation relative to the in-plane spin.
    let spin = 0.5
        * (0..4)
            .map(|i| g.b1[i] * vl[1][i] - g.b2[i] * vl[0][i])
            .sum::<f64>();
    power += (0..4).map(|i| drill0[i] * (wl[2][i] - spin)).sum::<f64>();
    assert!(
        (fv - power).abs() < 1e-12 * power.abs().max(1.0),
        "f.v = {fv}, power = {power}"
    );
}

#[test]
fn square_element_critical_step_matches_its_highest_frequency() {
    // Power iteration on M^-1 K of one free square element (lumped mass, scaled rotary
    // inertia); the analytic limit 2 / omega_max equals h / c for nu = 0 (uniform dilatation
    // mode: omega^2 = 4 E / (rho (1 - nu) h^2)). Our step L_s / c must be within 1 % of it.
    for pr in [0.0, 0.284] {
        let (h, t, e, ro) = (0.1, 0.004, 1.3e10, 1950.0);
        let p = {
            let m = Material::Elastic(Elastic { id: 1, ro, e, pr });
            ShellProps::new(
                m,
                t,
                2,
                5.0 / 6.0,
                HourglassProps {
                    form: HourglassForm::Stiffness,
                    qm: 0.1,
                },
                false,
                0,
            )
        };
        let x = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(h, 0.0, 0.0),
            DVec3::new(h, h, 0.0),
            DVec3::new(0.0, h, 0.0),
        ];
        let m = ro * t * h * h / 4.0;
        let inertia = deep_trails::fe::mass::rotary_inertia(
            m,
            h * h,
            t,
            deep_trails::fe::mass::rotary_inertia_factor(pr, 5.0 / 6.0),
        );
        let apply = |u: &[f64; 24]| -> [f64; 24] {
            let v: [DVec3; 4] =
                std::array::from_fn(|i| DVec3::new(u[6 * i], u[6 * i + 1], u[6 * i + 2]));
            let w: [DVec3; 4] =
                std::array::from_fn(|i| DVec3::new(u[6 * i + 3], u[6 * i + 4], u[6 * i + 5]));
            let mut ips = [IpState::default(); 2];
            let mut st = ElementState::default();
            let mut out = [DVec3::ZERO; 8];
            shell::element_forces(&x, &v, &w, &p, ro, 1.0, false, &mut ips, &mut st, &mut out)
                .unwrap();
            std::array::from_fn(|k| {
                let (i, c) = (k / 6, k % 6);
                if c < 3 {
                    out[i][c] / m
                } else {
                    out[4 + i][c - 3] / inertia
                }
            })
        };
        let mut seed = 3u64;
        let mut u: [f64; 24] = std::array::from_fn(|_| lcg(&mut seed));
        let mut lambda = 0.0;
        for _ in 0..3000 {
            let y = apply(&u);
            let n = y.iter().map(|a| a * a).sum::<f64>().sqrt();
            lambda = y.iter().zip(&u).map(|(a, b)| a * b).sum::<f64>()
                / u.iter().map(|a| a * a).sum::<f64>();
            u = y.map(|a| a / n);
        }
        let dt_exact = 2.0 / lambda.sqrt();
        let g = shell::local_geometry(&x).unwrap();
        let c = deep_trails::fe::mass::element_wave_speed(ro, e, pr);
        let ours = deep_trails::fe::timestep::element_step(
            shell::characteristic_length(&x, g.area, false, 0),
            c,
        );
        assert!(
            (ours / dt_exact - 1.0).abs() < 0.01,
            "nu {pr}: L_s/c = {ours:e}, 2/omega_max = {dt_exact:e}"
        );
        // Analytic: the uniform dilatation, 2 / omega = h sqrt(rho (1 - nu) / E).
        let analytic = h * (ro * (1.0 - pr) / e).sqrt();
        assert!(
            (dt_exact / analytic - 1.0).abs() < 0.01,
            "nu {pr}: 2/omega_max = {dt_exact:e}, analytic {analytic:e}"
        );
    }
}

#[test]
fn drilling_penalty_vanishes_for_a_rigid_spin() {
    // A flat quad spinning about its normal with the nodes' drill rotations equal to the spin:
    // no drilling moment and no force may appear.
    let x = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.1, 0.0),
        DVec3::new(1.1, 0.9, 0.0),
        DVec3::new(-0.1, 1.0, 0.0),
    ];
    let p = props(2e9, 0.3, 0.02, 0.1);
    assert!(p.drill > 0.0);
    let om = DVec3::new(0.0, 0.0, 3.0);
    let v: [DVec3; 4] = std::array::from_fn(|i| om.cross(x[i]));
    let mut ips = [IpState::default(); 2];
    let mut st = ElementState::default();
    let mut out = [DVec3::ZERO; 8];
    shell::element_forces(
        &x, &v, &[om; 4], &p, 1000.0, 1e-4, false, &mut ips, &mut st, &mut out,
    )
    .unwrap();
    for q in st.drill {
        assert!(q.abs() < 1e-6, "{:?}", st.drill);
    }
    for f in out {
        assert!(f.length() < 1e-6, "{out:?}");
    }
}

#[test]
fn four_element_lane_kernel_is_bit_identical_to_the_scalar_one() {
    // The batched kernel (fe::lanes) promises the scalar kernel's exact arithmetic. Four warped,
    // distorted quads with random velocities, both hourglass forms, over several cycles so that
    // the stored stresses, hourglass and drilling states feed back; one element is driven past
    // yield of a plastic material so a lane takes the return map.
    use deep_trails::fe::lanes;
    use deep_trails::fe::material::PlasticKinematic;
    let mut seed = 7u64;
    for form in [HourglassForm::Stiffness, HourglassForm::Viscous] {
        let mut p = props(1e6, 0.25, 0.01, 0.1);
        p.hourglass.form = form;
        p.material = Material::PlasticKinematic(PlasticKinematic {
            id: 1,
            ro: 1000.0,
            e: 1e6,
            pr: 0.25,
            sigy: 2e3,
            etan: 1e5,
            beta: 0.5,
            src: 0.0,
            srp: 0.0,
            fs: 0.0,
            vp: 0.0,
        });
        let x: [[DVec3; 4]; 4] = std::array::from_fn(|_| {
            let base = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
            std::array::from_fn(|i| {
                DVec3::new(
                    base[i][0] + 0.2 * lcg(&mut seed),
                    base[i][1] + 0.2 * lcg(&mut seed),
                    0.1 * lcg(&mut seed),
                )
            })
        });
        let builds = [false, deep_trails::cpu::has_avx2()];
        let mut ips_s = vec![IpState::default(); 8];
        let mut ips_l = [ips_s.clone(), ips_s.clone()];
        let mut st_s = [ElementState::default(); 4];
        let mut st_l = [st_s; 2];
        let rho = [1000.0, 1100.0, 900.0, 1000.0];
        // Element l has nodes 4 l .. 4 l + 4.
        let conn: [[u32; 4]; 4] =
            std::array::from_fn(|l| std::array::from_fn(|i| (4 * l + i) as u32));
        let flat = |a: &[[DVec3; 4]; 4]| a.iter().flatten().copied().collect::<Vec<_>>();
        for cycle in 0..6 {
            let amp = if cycle == 3 { 50.0 } else { 0.5 };
            let v: [[DVec3; 4]; 4] = std::array::from_fn(|l| {
                std::array::from_fn(|_| {
                    let s = if l == 2 { amp } else { 0.5 };
                    s * DVec3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed))
                })
            });
            let w: [[DVec3; 4]; 4] = std::array::from_fn(|_| {
                std::array::from_fn(|_| DVec3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)))
            });
            let dt = 1e-3;
            let mut out_s = [[DVec3::ZERO; 8]; 4];
            let mut steps_s = Vec::new();
            for l in 0..4 {
                steps_s.push(
                    shell::element_forces(
                        &x[l],
                        &v[l],
                        &w[l],
                        &p,
                        rho[l],
                        dt,
                        false,
                        &mut ips_s[2 * l..2 * l + 2],
                        &mut st_s[l],
                        &mut out_s[l],
                    )
                    .unwrap(),
                );
            }
            let (xs, vs, ws) = (flat(&x), flat(&v), flat(&w));
            // Both builds when the CPU has AVX2 (the portable one twice otherwise).
            for (k, &wide) in builds.iter().enumerate() {
                let mut out_l = [[DVec3::ZERO; 8]; 4];
                let mut b = lanes::Batch {
                    nodes: lanes::Nodes {
                        x: &xs,
                        v: &vs,
                        w: &ws,
                    },
                    conn: &conn,
                    p: &p,
                    rho: &rho,
                    dt,
                    ips: &mut ips_l[k],
                    stride: 2,
                    st: &mut st_l[k],
                    out: &mut out_l,
                };
                let steps_l = lanes::batch(&mut b, wide)
                    .expect("no collapsed element")
                    .unwrap();
                assert_eq!(steps_s, steps_l.to_vec(), "cycle {cycle}, wide {wide}");
                assert_eq!(out_s, out_l, "cycle {cycle}, wide {wide}");
                assert_eq!(st_s, st_l[k], "cycle {cycle}, wide {wide}");
                assert_eq!(ips_s, ips_l[k], "cycle {cycle}, wide {wide}");
            }
        }
        assert!(ips_s[4].eps_p > 0.0, "the plastic lane never yielded");
    }
}
