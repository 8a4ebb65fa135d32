//! Shell benchmarks against published references (reference fe.md §5): cantilever strip under
//! gravity (static and free vibration), Scordelis-Lo roof, pinched cylinder.

mod fe_common;

use deep_trails::fe::Solver;
use fe_common::*;

fn static_run(mut m: deep_trails::fe::Model, tol: f64, end: f64) -> deep_trails::fe::FeResults {
    m.control.kinetic_energy_damping = true;
    m.control.static_tolerance = tol;
    m.control.end_time = end;
    m.control.output_dt = end;
    let t0 = std::time::Instant::now();
    let r = Solver::new(&m).unwrap().run(|_| {}).unwrap();
    eprintln!("cycles {} end {:e} wall {:.2}s hg/ie {:e}", r.summary.time_steps, r.summary.end_time, t0.elapsed().as_secs_f64(),
        r.glstat.last().unwrap().hourglass / r.glstat.last().unwrap().internal);
    r
}

#[test]
fn cantilever_static_tip_deflection() {
    let m = cantilever(20, 2, 0.0);
    let tip = m.history_nodes.clone();
    let r = static_run(m, 1e-8, 5.0);
    let d: Vec<f64> = tip.iter().map(|&n| r.final_displacement_of(n).unwrap()[2]).collect();
    let reference = -8.622e-3; // 3 rho g L^4 / (2 E t^2), fe.md §5 #5
    eprintln!("tip uz {:?} vs {reference}", d);
    for v in d {
        assert!((v / reference - 1.0).abs() < 0.01, "tip {v} vs {reference}");
    }
}

#[test]
fn scordelis_lo_roof_small_load() {
    let (m, probe) = scordelis_lo(16, 0.01);
    let r = static_run(m, 1e-9, 20.0);
    let uz = -r.final_displacement_of(probe).unwrap()[2] / 0.01;
    eprintln!("roof {uz} vs 0.3024");
    assert!((uz / 0.3024 - 1.0).abs() < 0.03);
}
