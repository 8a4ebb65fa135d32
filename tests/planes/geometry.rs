//! Acceptance tests of the agent planes against geometry:
//! parallel lines in a plane, trajectories on a cylinder, orthonormal frames and no NaN at every
//! step, and even spacing with separation.

use deep_trails::planes::{AgentPlane, PlaneState, PointCloud, stats::spacing_cv};
use deep_trails::sim::Simulation;
use glam::Vec3;
use std::path::Path;

use crate::support::surfaces::polylines_obj as obj;

fn scene(obj_path: &Path, count: u32, max_steps: u32, systems: &str) -> String {
    format!(
        r#"Scene(name: "t", seed: 3, stages: [Stage(name: "planes",
            spawn: [Trajectories(source: Obj("{}"), spacing: 0.05), Planes(count: {count})],
            run: Until(max_steps: {max_steps}),
            systems: [{systems}])])"#,
        obj_path.display()
    )
}

/// Step to the end, checking after every step that every frame is orthonormal to 1e-5 and
/// that no origin, velocity or frame is NaN. Returns the number of steps.
fn run_checked(sim: &mut Simulation) -> u64 {
    let mut steps = 0;
    while !sim.is_finished() {
        sim.step().expect("step");
        steps += 1;
        let world = sim.world_mut();
        let mut q = world.query::<&AgentPlane>();
        for p in q.iter(world) {
            assert!(p.origin.is_finite(), "non-finite origin at step {steps}");
            let (x, y, z) = (p.x(), p.y(), p.z());
            for (name, v) in [("x", x), ("y", y), ("z", z)] {
                assert!(
                    (v.length() - 1.0).abs() < 1e-5,
                    "|{name}| = {} at step {steps}",
                    v.length()
                );
            }
            for (a, b) in [(x, y), (y, z), (z, x)] {
                assert!(
                    a.dot(b).abs() < 1e-5,
                    "axes not orthogonal ({}) at step {steps}",
                    a.dot(b)
                );
            }
            assert!(
                (x.cross(y) - z).length() < 1e-5,
                "left-handed frame at step {steps}"
            );
        }
    }
    steps
}

const SPACING: f32 = 0.2;

/// Six straight lines y = k · 0.2 m, x in [0, 2] m, in the plane z = 0.
fn parallel_lines() -> Vec<Vec<Vec3>> {
    (0..6)
        .map(|k| {
            let y = k as f32 * SPACING;
            vec![Vec3::new(0.0, y, 0.0), Vec3::new(2.0, y, 0.0)]
        })
        .collect()
}

/// The default (quadric) surface cohesion. A plane beyond the outermost straight line sees one
/// line and a few unsettled planes: the line alone does not fix a tangent plane, so the fit takes
/// the turn about the line from the neighbours' Z (its prior normal) and does not stand across
/// the sheet.
const SHEET_SYSTEMS: &str = "CurveCohesion(weight: 0.02, radius: 0.5), FrameAlignment(rate: 0.2, radius: 0.5), \
    SurfaceCohesion(weight: 0.1, radius: 0.3, align_rate: 0.3), SEPARATION \
    PlaneIntegrate(damping: 0.3, max_speed: 0.02, tolerance: 2e-5, window: 20), PlaneCloud(k: 8)";

fn run_sheet(separation: &str) -> (Simulation, u64) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("lines.obj");
    std::fs::write(&path, obj(&parallel_lines())).unwrap();
    let systems = SHEET_SYSTEMS.replace("SEPARATION", separation);
    let mut sim = Simulation::from_scene_str(&scene(&path, 300, 1500, &systems)).unwrap();
    let steps = run_checked(&mut sim);
    (sim, steps)
}

#[test]
fn parallel_lines_give_one_flat_consistently_oriented_sheet_with_even_spacing() {
    let (sim, steps) = run_sheet("Separation(weight: 0.01, radius: 0.15),");
    let cloud = sim.world().resource::<PointCloud>();
    assert_eq!(cloud.points.len(), 300);
    // Max offset from the plane z = 0 below 10 % of the line spacing.
    let max_off = cloud.points.iter().map(|p| p.z.abs()).fold(0.0, f32::max);
    assert!(
        max_off < 0.1 * SPACING,
        "max |z| = {max_off} m after {steps} steps"
    );
    // Normals parallel to e_z and all oriented the same way.
    let min_dot = cloud.normals.iter().map(|n| n.z.abs()).fold(1.0, f32::min);
    assert!(min_dot > 0.95, "min |n . e_z| = {min_dot}");
    let up = cloud.normals.iter().filter(|n| n.z > 0.0).count();
    assert!(
        up == 0 || up == cloud.normals.len(),
        "{up} of {} normals up",
        cloud.normals.len()
    );
    let cv = spacing_cv(sim.world().resource::<PlaneState>()).unwrap();
    eprintln!(
        "parallel lines: {steps} steps, max |z| = {max_off:.2e} m (bound {:.3}), min |n.z| = {min_dot:.5}, {up}/300 up, spacing CV = {cv:.3}",
        0.1 * SPACING
    );
    assert!(cv < 0.2, "spacing CV with separation = {cv}");
    let png = deep_trails::planes::planes_png(sim.world()).expect("planes picture");
    assert!(png.starts_with(b"\x89PNG"));
}

#[test]
fn without_separation_the_spacing_is_uneven() {
    // The same scene with no separation: planes bunch on the lines, so the CV bound above is
    // something separation earns (a uniform random scatter has CV ~0.5 in 2D).
    let (sim, _) = run_sheet("");
    let cv = spacing_cv(sim.world().resource::<PlaneState>()).unwrap();
    eprintln!("parallel lines without separation: spacing CV = {cv:.3}");
    assert!(cv > 0.3, "spacing CV without separation = {cv}");
}

#[test]
fn trajectories_on_a_cylinder_keep_the_planes_on_it() {
    // Twelve helical strands on a cylinder of radius 0.5 m about the z axis, z in [0, 1] m.
    let r = 0.5f32;
    let lines: Vec<Vec<Vec3>> = (0..12)
        .map(|k| {
            (0..=40)
                .map(|i| {
                    let z = i as f32 / 40.0;
                    let a = k as f32 * std::f32::consts::TAU / 12.0 + 0.4 * z;
                    Vec3::new(r * a.cos(), r * a.sin(), z)
                })
                .collect()
        })
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cyl.obj");
    std::fs::write(&path, obj(&lines)).unwrap();
    let systems = "CurveCohesion(weight: 0.1, radius: 1.0), FrameAlignment(rate: 0.2, radius: 1.0), \
        SurfaceCohesion(weight: 0.02, radius: 0.3, align_rate: 0.3), Separation(weight: 0.005, radius: 0.08), \
        PlaneIntegrate(max_speed: 0.03, tolerance: 2e-5), PlaneCloud()";
    let mut sim = Simulation::from_scene_str(&scene(&path, 400, 1500, systems)).unwrap();
    let steps = run_checked(&mut sim);
    let cloud = sim.world().resource::<PointCloud>();
    let worst = cloud
        .points
        .iter()
        .map(|p| (Vec3::new(p.x, p.y, 0.0).length() - r).abs())
        .fold(0.0, f32::max);
    eprintln!(
        "cylinder: {steps} steps, worst | |p_xy| - R | = {worst:.2e} m (bound {:.3} m)",
        0.05 * r
    );
    assert!(
        worst < 0.05 * r,
        "worst distance from the cylinder {worst} m (radius {r} m)"
    );
}
