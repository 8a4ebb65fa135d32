//! The drift budget of `PlaneIntegrate`: each behaviour's share of the planes' mean drift.
//!
//! Reference: summing the damped update v ← (1 − c)(v + a), x ← x + v over a window gives each
//! plane's net move D = ((1 − c)/c)(Σ a + v₀ − v_W) exactly while the speed cap does not bind,
//! so the shares (behaviours and velocity change, projected on D/|D|) must add up to the
//! measured mean drift |D| / steps, to f32 rounding.

use deep_trails::planes::PlanesStats;
use deep_trails::sim::Simulation;
use glam::Vec3;

use crate::support::surfaces::polylines_obj as obj;

/// Planes born around two parallel straight curves 0.4 m apart, 40 steps of curve cohesion and
/// separation (the speed cap 10 m/step never binds: the pulls stay below 0.05 m/step²).
fn run(systems: &str) -> PlanesStats {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("curves.obj");
    let lines: Vec<Vec<Vec3>> = [0.0f32, 0.4]
        .iter()
        .map(|&y| vec![Vec3::new(0.0, y, 0.0), Vec3::new(1.5, y, 0.0)])
        .collect();
    std::fs::write(&path, obj(&lines)).unwrap();
    let scene = format!(
        r#"Scene(name: "budget", seed: 7, stages: [Stage(name: "planes",
            spawn: [Trajectories(source: Obj("{}"), spacing: 0.05), Planes(count: 150, margin: 0.2)],
            run: Until(max_steps: 40),
            systems: [{systems}, PlaneIntegrate(damping: 0.3, max_speed: 10.0, tolerance: 1e-9, window: 10)])])"#,
        path.display()
    );
    let mut sim = Simulation::from_scene_str(&scene).unwrap();
    sim.run(|_, _, _| {}).unwrap();
    sim.world().resource::<PlanesStats>().clone()
}

fn share(stats: &PlanesStats, name: &str) -> f64 {
    stats
        .contributions
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no share for {name}: {:?}", stats.contributions))
        .1
}

#[test]
fn shares_add_up_to_the_mean_drift() {
    let stats =
        run("CurveCohesion(weight: 0.05, radius: 1.0), Separation(weight: 0.01, radius: 0.1)");
    assert!(!stats.converged && stats.steps == 40, "{stats:?}");
    let names: Vec<&str> = stats
        .contributions
        .iter()
        .map(|(n, _)| n.as_str())
        .collect();
    assert_eq!(names, ["CurveCohesion", "Separation", "velocity change"]);
    let sum: f64 = stats.contributions.iter().map(|c| c.1).sum();
    let drift = stats.last_mean_drift;
    assert!(
        drift > 1e-4,
        "the planes still travel at step 40: {drift:e}"
    );
    assert!(
        (sum - drift).abs() <= 1e-3 * drift,
        "shares {:?} add up to {sum:e}, the drift is {drift:e}",
        stats.contributions
    );
    // Both behaviours push: neither share is empty.
    for name in ["CurveCohesion", "Separation"] {
        assert!(
            share(&stats, name).abs() > 1e-6,
            "{:?}",
            stats.contributions
        );
    }
}

#[test]
fn a_behaviour_without_pull_has_no_share() {
    // Frame alignment only turns the frames: its share of the drift is exactly zero.
    let stats =
        run("CurveCohesion(weight: 0.05, radius: 1.0), FrameAlignment(rate: 0.2, radius: 1.0)");
    assert_eq!(share(&stats, "FrameAlignment"), 0.0);
    let sum: f64 = stats.contributions.iter().map(|c| c.1).sum();
    assert!((sum - stats.last_mean_drift).abs() <= 1e-3 * stats.last_mean_drift);
}
