//! With fixed cues the trail network converges toward the Steiner minimal tree of the cues
//! (Jones 2010, Artificial Life 16(2); Casalnuovo & Erioli, Deep Trails). Each criterion must hold for at least
//! 4 of 5 seeds. Reference lengths are analytic: an equilateral triangle of side a has
//! SMT = sqrt(3) a and MST = 2a; a square of side a has SMT = (1 + sqrt 3) a and MST = 3a; both
//! Steiner trees meet at 120-degree junctions (one for the triangle, two for the square).

use deep_trails::sim::Simulation;
use deep_trails::trails::Network;
use deep_trails::trails::network::NetworkReport;
use std::path::Path;

/// Side of the triangle and of the square, metres (60 voxels of 0.05 m).
const A: f64 = 3.0;

fn run(scene: &str, seed: u64) -> NetworkReport {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(scene);
    let mut sim = Simulation::builder()
        .seed(Some(seed))
        .build_path(&path)
        .unwrap();
    sim.run(|_, _, _| {}).unwrap();
    sim.world().resource::<Network>().0.clone()
}

/// Run seeds 1-5 in parallel and return (seed, report, failure reason).
fn seeds(
    scene: &'static str,
    check: fn(&NetworkReport) -> Result<(), String>,
) -> Vec<(u64, Result<(), String>)> {
    let handles: Vec<_> = (1..=5u64)
        .map(|s| std::thread::spawn(move || (s, check(&run(scene, s)))))
        .collect();
    handles.into_iter().map(|h| h.join().unwrap()).collect()
}

fn angles_ok(r: &NetworkReport, junctions: usize) -> Result<(), String> {
    if r.junctions != junctions {
        return Err(format!("{} junctions, want {junctions}", r.junctions));
    }
    for a in r.junction_angles_deg.iter().flatten() {
        if (a - 120.0).abs() > 15.0 {
            return Err(format!(
                "junction angle {a:.1} deg outside 120 +- 15 ({:?})",
                r.junction_angles_deg
            ));
        }
    }
    Ok(())
}

fn report(results: &[(u64, Result<(), String>)]) -> usize {
    for (s, r) in results {
        eprintln!(
            "seed {s}: {}",
            r.as_ref().err().map_or("ok", String::as_str)
        );
    }
    results.iter().filter(|(_, r)| r.is_ok()).count()
}

#[test]
fn triangle_converges_to_the_steiner_tree() {
    let results = seeds("steiner_triangle.ron", |r| {
        let smt = 3f64.sqrt() * A;
        let (s, m) = (r.steiner_length.unwrap(), r.mst_length.unwrap());
        if (s - smt).abs() > 1e-3 * smt || (m - 2.0 * A).abs() > 1e-3 {
            return Err(format!(
                "reference lengths {s} / {m} are not sqrt(3) a / 2a"
            ));
        }
        if !r.cues_connected {
            return Err("cues not connected".into());
        }
        let ratio = r.length / smt;
        if (ratio - 1.0).abs() > 0.10 || r.length >= m {
            return Err(format!(
                "length {:.3} m = {ratio:.3} x SMT (MST {m:.3})",
                r.length
            ));
        }
        angles_ok(r, 1)
    });
    assert!(report(&results) >= 4, "{results:?}");
}

#[test]
fn square_converges_to_the_double_y() {
    let results = seeds("steiner_square.ron", |r| {
        let smt = (1.0 + 3f64.sqrt()) * A;
        let s = r.steiner_length.unwrap();
        if (s - smt).abs() > 1e-3 * smt {
            return Err(format!("reference length {s} is not (1 + sqrt 3) a"));
        }
        if !r.cues_connected {
            return Err("cues not connected".into());
        }
        let ratio = r.length / smt;
        if (ratio - 1.0).abs() > 0.10 {
            return Err(format!("length {:.3} m = {ratio:.3} x SMT", r.length));
        }
        angles_ok(r, 2)
    });
    assert!(report(&results) >= 4, "{results:?}");
}
