//! With fixed cues the trail network converges toward the Steiner minimal tree of the cues
//! (Jones 2010, Artificial Life 16(2); Casalnuovo & Erioli, Deep Trails). On the shipped scenes
//! each criterion must hold for at least 4 of 5 seeds; at test size, on the one seed run.
//! Reference lengths are analytic: an equilateral triangle of side a has SMT = sqrt(3) a and
//! MST = 2a; a square of side a has SMT = (1 + sqrt 3) a and MST = 3a; both Steiner trees meet
//! at 120-degree junctions (one for the triangle, two for the square).
//!
//! The suite runs one seed of each at test size (side 40 voxels, a 64 x 64 x 24 field, the
//! population, spawn balls, shrinkage window and run length left to the cue-layout defaults);
//! the shipped scenes on seeds 1-5 are `#[ignore]`d (about a minute on 2 cores):
//! `cargo test --test suite trails::steiner -- --ignored`.

use deep_trails::sim::Simulation;
use deep_trails::trails::Network;
use deep_trails::trails::layout::CueLayout;
use deep_trails::trails::network::NetworkReport;
use glam::DVec3;
use std::path::Path;

/// Side of the shipped triangle and square, metres (60 voxels of 0.05 m).
const A: f64 = 3.0;
/// Side at test size, metres (40 voxels of 0.05 m).
const A_SMALL: f64 = 2.0;

fn run_scene(text: &str, seed: u64) -> NetworkReport {
    let mut sim = Simulation::builder()
        .seed(Some(seed))
        .build_str(text, "<steiner>")
        .unwrap();
    sim.run(|_, _, _| {}).unwrap();
    sim.world().resource::<Network>().0.clone()
}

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

/// A test-size scene: cues at `cues` (metres, at z = 0.6 m) in a 64 x 64 x 24 field of 0.05 m
/// voxels, the shipped scenes' sensing, deposit and diffusion, and every layout-dependent value
/// (agents, spawn, shrinkage, run length of `CueLayout::run_steps`) left to the defaults.
fn small_scene(cues: &[[f64; 2]]) -> String {
    let steps = CueLayout::new(
        cues.iter()
            .map(|c| DVec3::new(c[0], c[1], 0.6) / 0.05)
            .collect(),
    )
    .run_steps();
    let spheres: Vec<String> = cues
        .iter()
        .map(|c| {
            format!(
                "Sphere(center: ({:.4}, {:.4}, 0.6), radius: 0.05)",
                c[0], c[1]
            )
        })
        .collect();
    format!(
        r#"Scene(name: "steiner_small", seed: 1,
    field: Field(dims: (64, 64, 24), voxel_size: 0.05, boundary: Absorbing),
    stages: [Stage(name: "trails",
        spawn: [Cues(cues: [{}]), Agents()],
        run: Steps({steps}),
        systems: [
            EmitCues(),
            Sense(sensors: 17, angle_deg: 45.0, offset: 9.0, turn_deg: 45.0),
            Move(step: 1.0, border: Clamp),
            Deposit(amount: 5.0),
            Diffuse(stencil: N26, rate: 1.0, evaporation: 0.1),
            Shrink(),
            AnalyseNetwork(spur_length: 40.0, angle_window: (5.0, 20.0)),
        ])])"#,
        spheres.join(", ")
    )
}

fn check_triangle(r: &NetworkReport, a: f64) -> Result<(), String> {
    let smt = 3f64.sqrt() * a;
    let (s, m) = (r.steiner_length.unwrap(), r.mst_length.unwrap());
    if (s - smt).abs() > 1e-3 * smt || (m - 2.0 * a).abs() > 1e-3 {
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
}

fn check_square(r: &NetworkReport, a: f64) -> Result<(), String> {
    let smt = (1.0 + 3f64.sqrt()) * a;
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
}

#[test]
fn small_triangle_and_square_converge_with_the_layout_defaults() {
    let (a, h) = (A_SMALL, A_SMALL * 3f64.sqrt() / 2.0);
    let (x0, y0) = (0.6, 0.75);
    let triangle = small_scene(&[[x0, y0], [x0 + a, y0], [x0 + a / 2.0, y0 + h]]);
    let square = small_scene(&[[x0, x0], [x0 + a, x0], [x0 + a, x0 + a], [x0, x0 + a]]);
    let t = std::thread::spawn(move || run_scene(&triangle, 1));
    let s = run_scene(&square, 1);
    let t = t.join().unwrap();
    let results = [
        ("triangle", check_triangle(&t, A_SMALL)),
        ("square", check_square(&s, A_SMALL)),
    ];
    eprintln!("{results:?}");
    assert!(results.iter().all(|(_, r)| r.is_ok()), "{results:?}");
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
#[ignore = "shipped scene on seeds 1-5, about 30 s on 2 cores"]
fn triangle_converges_to_the_steiner_tree() {
    let results = seeds("steiner_triangle.ron", |r| check_triangle(r, A));
    assert!(report(&results) >= 4, "{results:?}");
}

#[test]
#[ignore = "shipped scene on seeds 1-5, about 45 s on 2 cores"]
fn square_converges_to_the_double_y() {
    let results = seeds("steiner_square.ron", |r| check_square(r, A));
    assert!(report(&results) >= 4, "{results:?}");
}
