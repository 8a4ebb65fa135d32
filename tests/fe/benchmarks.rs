//! Shell benchmarks against published references (MacNeal & Harder, FEAD 1 (1985) 3-20;
//! Belytschko et al., CMAME 51 (1985) 221-258; Euler-Bernoulli beam theory): cantilever strip under
//! gravity (static and free vibration), Scordelis-Lo roof, pinched hemisphere, pinched cylinder.

use crate::support::fe_models as fe_common;

use deep_trails::fe::run_model;
use fe_common::*;

fn static_run(mut m: deep_trails::fe::Model, tol: f64, end: f64) -> deep_trails::fe::FeResults {
    m.control.kinetic_energy_damping = true;
    m.control.static_tolerance = tol;
    m.control.end_time = end;
    m.control.output_dt = end;
    let t0 = std::time::Instant::now();
    let r = run_model(&m).unwrap();
    eprintln!(
        "cycles {} end {:e} wall {:.2}s hg/ie {:e}",
        r.summary.time_steps,
        r.summary.end_time,
        t0.elapsed().as_secs_f64(),
        r.glstat.last().unwrap().hourglass / r.glstat.last().unwrap().internal
    );
    r
}

/// Mass-proportional damping near critical for the roof's lowest mode (omega ~ sqrt(g / delta)
/// ~ 1.8 rad/s, so D = 2 omega ~ 3.6 1/s) with a static stop.
fn damped_run(mut m: deep_trails::fe::Model, tol: f64, end: f64) -> deep_trails::fe::FeResults {
    m.damping = Some(deep_trails::fe::model::GlobalDamping {
        curve: 0,
        value: 3.6,
        scale: [1.0; 6],
    });
    m.control.static_tolerance = tol;
    m.control.end_time = end;
    m.control.output_dt = end;
    let r = run_model(&m).unwrap();
    eprintln!(
        "cycles {} end {:e}",
        r.summary.time_steps, r.summary.end_time
    );
    r
}

#[test]
fn cantilever_static_tip_deflection() {
    let m = cantilever(20, 2, 0.0);
    let tip = m.history_nodes.clone();
    let r = static_run(m, 1e-8, 5.0);
    let d: Vec<f64> = tip
        .iter()
        .map(|&n| r.final_displacement_of(n).unwrap()[2])
        .collect();
    let reference = -8.622e-3; // 3 rho g L^4 / (2 E t^2), Euler-Bernoulli
    eprintln!("tip uz {:?} vs {reference}", d);
    for v in d {
        assert!((v / reference - 1.0).abs() < 0.01, "tip {v} vs {reference}");
    }
}

/// Was 0.4612 (+52 %) before the drilling stiffness (shell::DRILL_STIFFNESS): the free drill
/// rotation acted as a hinge between the facets. Now 0.3046 (+0.7 %).
#[test]
fn scordelis_lo_roof_small_load() {
    let (m, probe) = scordelis_lo(16, 0.01);
    let r = damped_run(m, 1e-9, 60.0);
    let uz = -r.final_displacement_of(probe).unwrap()[2] / 0.01;
    eprintln!("roof {uz} vs 0.3024");
    assert!((uz / 0.3024 - 1.0).abs() < 0.03);
}

#[test]
fn scordelis_lo_roof_full_load_is_nonlinear() {
    // Full self weight: the co-rotational solver lands on the geometrically non-linear state,
    // CalculiX NLGEOM 0.2531 (S4) / 0.2540 (S8R) at N = 16 (measured on this machine).
    // Measured 0.2566 (was 0.3426 without drilling stiffness). 3 % covers the 0.7 % this mesh
    // sits above the linear reference at small load plus the S4/S8R spread.
    let (m, probe) = scordelis_lo(16, 1.0);
    let r = damped_run(m, 1e-9, 60.0);
    let uz = -r.final_displacement_of(probe).unwrap()[2];
    eprintln!("roof full load {uz} vs 0.254");
    assert!((uz / 0.254 - 1.0).abs() < 0.03, "{uz}");
}

/// Hourglass energy over internal energy at the end of a run (rule of thumb: below 10 %,
/// LS-DYNA practice).
fn hourglass_ratio(r: &deep_trails::fe::FeResults) -> f64 {
    let last = r.glstat.last().unwrap();
    last.hourglass / last.internal
}

#[test]
fn pinched_hemisphere_small_load() {
    // MacNeal-Harder pinched hemisphere with an 18 degree hole, 16 x 16 per quarter (the mesh the
    // CalculiX 2.20 comparison run used). F = +-2 moves the load points by 0.094, 2.35
    // thicknesses: geometrically non-linear, so 1 % of the load is applied and the result scaled
    // back (the reference is linear, the solver co-rotational). The static state comes from kinetic-energy damping;
    // mass does not enter it, so the density is 1.
    let (m, a, b) = pinched_hemisphere(16, 0.01);
    let r = static_run(m, 1e-9, 100.0);
    let ua = r.final_displacement_of(a).unwrap()[0] / 0.01;
    let ub = -r.final_displacement_of(b).unwrap()[1] / 0.01;
    eprintln!("hemisphere {ua} (outward) {ub} (inward) vs 0.094");
    for u in [ua, ub] {
        assert!((u / 0.094 - 1.0).abs() < 0.05, "{u} vs 0.094");
    }
    // The two load points move alike (the load is antisymmetric, the mesh symmetric).
    assert!((ua / ub - 1.0).abs() < 1e-3, "{ua} {ub}");
    assert!(r.summary.end_time < 100.0, "did not reach the static stop");
    assert!(hourglass_ratio(&r) < 0.1, "{}", hourglass_ratio(&r));
}

#[test]
fn pinched_cylinder_32_small_load() {
    // Pinched cylinder with rigid end diaphragms, 32 x 32 per octant (the mesh the issue fixes),
    // P/4 = 0.25 on the octant. u / t is 6e-6 at the full load, so it is linear already; 1 % of
    // the load is applied and scaled back as for the other linear references (MacNeal-Harder 1.8248e-5).
    // The static stop at a kinetic-energy window peak of 1e-6 of the internal energy (the FE
    // stage's default) takes 5 200 cycles where 1e-9 took 30 000, and leaves the probe within
    // 0.5 % of its 1e-9 value (1.8276e-5 against 1.8362e-5 measured), far inside the 10 %
    // tolerance, which is the 32 x 32 mesh's discretisation allowance.
    let (m, p) = pinched_cylinder(32, 0.01);
    let r = static_run(m, 1e-6, 1e4);
    let u = -r.final_displacement_of(p).unwrap()[2] / 0.01;
    eprintln!("pinched cylinder {u:e} vs 1.8248e-5");
    assert!((u / 1.8248e-5 - 1.0).abs() < 0.1, "{u:e}");
    assert!(r.summary.end_time < 1e4, "did not reach the static stop");
    assert!(hourglass_ratio(&r) < 0.1, "{}", hourglass_ratio(&r));
}

#[test]
fn cantilever_free_vibration_frequency_and_energy_balance() {
    // Gravity applied as a step with no damping (Euler-Bernoulli first mode): f1 = 6.674 Hz, peak ~ 2 delta_static.
    let mut m = cantilever(20, 2, 0.0);
    m.control.end_time = 0.33;
    m.control.output_dt = 1e-4;
    let tip = m.history_nodes[0];
    let r = run_model(&m).unwrap();
    let h: Vec<(f64, f64)> = r
        .nodout
        .iter()
        .filter(|row| row.1 == tip)
        .map(|row| (row.0, row.2[2]))
        .collect();
    let (lo, hi) = h.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.1), a.1.max(p.1))
    });
    let mid = 0.5 * (lo + hi);
    let mut down = Vec::new();
    for w in h.windows(2) {
        if w[0].1 > mid && w[1].1 <= mid {
            down.push(w[0].0 + (w[1].0 - w[0].0) * (w[0].1 - mid) / (w[0].1 - w[1].1));
        }
    }
    assert!(down.len() >= 2, "{down:?}");
    let f = 1.0 / (down[1] - down[0]);
    eprintln!("f1 = {f} Hz vs 6.674, peak {lo} vs 2 x -8.622e-3");
    assert!((f / 6.674 - 1.0).abs() < 0.02, "f1 = {f}");
    assert!((lo / (2.0 * -8.622e-3) - 1.0).abs() < 0.1, "peak {lo}");
    // Undamped: |KE + IE + HG - W_ext| < 1 % of W_ext.
    eprintln!("energy balance error {:e}", r.summary.energy_balance_error);
    assert!(
        r.summary.energy_balance_error < 0.01,
        "{}",
        r.summary.energy_balance_error
    );
    let last = r.glstat.last().unwrap();
    let err = (last.kinetic + last.internal + last.hourglass - last.external_work).abs()
        / last.external_work;
    assert!(err < 0.01, "{err}");
}

#[test]
fn static_state_does_not_depend_on_the_damping() {
    // Same cantilever, three ways to the static state: kinetic-energy damping, global damping
    // 2 omega_1 and dynamic relaxation; all within 1e-4 of each other and 1 % of E-B.
    let tip_of = |m: deep_trails::fe::Model| {
        let tip = m.history_nodes[0];
        run_model(&m).unwrap().final_displacement_of(tip).unwrap()[2]
    };
    // Kinetic-energy damping without a static stop, run four times past the static state
    // (reached by t = 0.15 s): near rest it resets every other cycle, which blew the strip up
    // at t = 0.138 s before the reset restarted with a half step (integrator::node_chunk).
    let mut ke = cantilever(20, 2, 0.0);
    ke.control.kinetic_energy_damping = true;
    ke.control.end_time = 0.6;
    let mut gd = cantilever(20, 2, 0.0);
    gd.damping = Some(deep_trails::fe::model::GlobalDamping {
        curve: 0,
        value: 4.0 * std::f64::consts::PI * 6.674,
        scale: [1.0; 6],
    });
    gd.curves[0] = deep_trails::fe::loads::LoadCurve::new(1, vec![(0.0, 0.0), (0.3, 1.0)]);
    gd.control.static_tolerance = 1e-10;
    gd.control.end_time = 5.0;
    let mut dr = cantilever(20, 2, 0.0);
    dr.curves[0].sidr = 2;
    dr.control.dynamic_relaxation = Some(deep_trails::fe::model::DynamicRelaxation {
        drfctr: 0.9995,
        drtol: 1e-6,
        ..Default::default()
    });
    dr.control.end_time = 1e-4;
    let (a, b, c) = (tip_of(ke), tip_of(gd), tip_of(dr));
    eprintln!("KE damping {a}, global {b}, DR {c}");
    // Dynamic relaxation used to stop 0.29 % short of the others: its kinetic-energy test alone
    // passed at a turning point of the first mode (see Solver::relax); with the out-of-balance
    // force test as well it lands within 1e-4.
    for (x, y) in [(a, b), (a, c), (b, c)] {
        assert!((x / y - 1.0).abs() < 1e-4, "{a} {b} {c}");
    }
    for v in [a, b, c] {
        assert!((v / -8.622e-3 - 1.0).abs() < 0.01, "{v}");
    }
}

#[test]
fn structure_stage_runs_a_mesh_with_lowest_boundary_supports() {
    use deep_trails::fe::stage::{StructureParams, run_structure};
    // A 1 m x 0.1 m strip sagging under gravity, supported along its lowest edge (x = 0 row at
    // z = 0, the rest rises slightly): the stage picks those nodes and runs to rest.
    let (nx, ny) = (10, 2);
    let mut pos = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            let x = 0.3 * i as f64 / nx as f64;
            pos.push(glam::DVec3::new(x, 0.05 * j as f64 / ny as f64, 1e-3 * x));
        }
    }
    let mut quads = Vec::new();
    for j in 0..ny as u32 {
        for i in 0..nx as u32 {
            let id = |i: u32, j: u32| i + j * (nx as u32 + 1);
            quads.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let p: StructureParams = ron::from_str("(clamped: true, ramp_time: 0.05, end_time: 2.0, supports: LowestBoundary(tolerance: 1e-6))").unwrap();
    let r = run_structure(&pos, &quads, &p).unwrap();
    // Clamped 0.3 m strip of 4 mm fibreglass: E-B tip 3 rho g L^4 / (2 E t^2); a narrow strip
    // with free edges and nu = 0.284 sits 1.5 % below it (CalculiX S8R 8.489e-3).
    let expect = -3.0 * 1950.0 * 9.81 * 0.3f64.powi(4) / (2.0 * 1.3e10 * 0.004f64.powi(2));
    let (_, d) = r.summary.final_displacement.iter().next().unwrap();
    eprintln!("stage tip {d:?} vs {expect}");
    assert!((d[2] / expect - 1.0).abs() < 0.03, "{d:?} vs {expect}");
    assert!(
        ron::from_str::<StructureParams>("(thicknes: 0.004)").is_err(),
        "unknown fields are rejected"
    );
}
