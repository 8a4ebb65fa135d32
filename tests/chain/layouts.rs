//! The whole chain at test size (a 48 x 48 x 16 field of 0.1 m voxels spanning the flagship's
//! 4.8 x 4.8 x 1.6 m volume, 150 agents per cue, 400 steps, 500 planes, 0.3 m quads, 0.3 s of
//! structure) on the flagship's cue layout, read from `scenes/deep_trails.ron`, and on seeded
//! other valid layouts: each gives an FE-ready shell, a finite displacement under gravity and
//! supports on the coplanar boundary, turned into the z = 0 ground.

use super::assert_fe_ready;
use crate::support::split_mix::SplitMix;
use deep_trails::fe::StructureResults;
use deep_trails::fe::model::SpcTarget;
use deep_trails::mesh::ShellMesh;
use deep_trails::prelude::*;
use glam::DVec3;

/// The flagship's field: 4.8 x 4.8 x 1.6 m.
const SIZE: [f64; 3] = [4.8, 4.8, 1.6];
/// A valid cue keeps 10 flagship voxels (0.5 m) from every face.
const MARGIN: f64 = 0.5;

/// Cue centres of the `Cues(cues: [...])` spawner of the flagship scene.
fn flagship_cues() -> Vec<DVec3> {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/deep_trails.ron"),
    )
    .expect("flagship scene");
    let start = text.find("Cues(cues: [").expect("a Cues spawner");
    let end = start + text[start..].find("])").expect("end of the cue list");
    text[start..end]
        .split("center: (")
        .skip(1)
        .map(|s| {
            let c: Vec<f64> = s[..s.find(')').expect("centre")]
                .split(',')
                .map(|v| v.trim().parse().expect("a number"))
                .collect();
            DVec3::new(c[0], c[1], c[2])
        })
        .collect()
}

/// `n` cues inside the flagship's field, MARGIN from its faces, at least 1.5 m apart in plan
/// (SplitMix draws: no two share a coordinate).
fn layout(seed: u64, n: usize) -> Vec<DVec3> {
    let mut rng = SplitMix(seed);
    let mut cues: Vec<DVec3> = Vec::new();
    while cues.len() < n {
        let c = DVec3::new(
            MARGIN + (SIZE[0] - 2.0 * MARGIN) * rng.unit(),
            MARGIN + (SIZE[1] - 2.0 * MARGIN) * rng.unit(),
            MARGIN + (SIZE[2] - 2.0 * MARGIN) * rng.unit(),
        );
        if cues
            .iter()
            .all(|o| o.truncate().distance(c.truncate()) >= 1.5)
        {
            cues.push(c);
        }
    }
    cues
}

/// The chain scene at test size with these cues.
fn scene(cues: &[DVec3], seed: u64) -> String {
    let f = |c: &DVec3| format!("({:.3}, {:.3}, {:.3})", c.x, c.y, c.z);
    let cue_list: Vec<String> = cues
        .iter()
        .map(|c| format!("Sphere(center: {}, radius: 0.1)", f(c)))
        .collect();
    let agents: Vec<String> = cues
        .iter()
        .map(|c| {
            format!(
                "Agents(count: 150, region: Sphere(center: {}, radius: 0.5))",
                f(c)
            )
        })
        .collect();
    format!(
        r#"Scene(name: "chain", seed: {seed},
    field: Field(dims: (48, 48, 16), voxel_size: 0.1, boundary: Absorbing),
    stages: [
        Stage(name: "trails", spawn: [Cues(cues: [{}]), {}], run: Steps(400), systems: [
            EmitCues(), Sense(sensors: 17, angle_deg: 45.0, offset: 5.0, turn_deg: 45.0),
            Move(step: 1.0, border: Clamp), Deposit(amount: 5.0),
            Diffuse(stencil: N26, rate: 1.0, evaporation: 0.1),
            RecordTrails(every: 5, max_points: 80, agents: 60)]),
        Stage(name: "planes",
            spawn: [Trajectories(source: Trails, spacing: 0.1), Planes(count: 500, margin: 0.2)],
            run: Until(max_steps: 150), systems: [
            CurveCohesion(weight: 0.05, radius: 1.0), FrameAlignment(rate: 0.2, radius: 1.0),
            SurfaceCohesion(weight: 0.1, radius: 0.5, align_rate: 0.3),
            Separation(weight: 0.01, radius: 0.16),
            PlaneIntegrate(damping: 0.3, max_speed: 0.04, tolerance: 2e-5, window: 20),
            PlaneCloud()]),
        Stage(name: "mesh", run: Once,
            systems: [ReconstructMesh(method: Sheet(cell: 0.3), quads: true)]),
        Stage(name: "structure", run: Once, systems: [Structure(
            ground: Cues, ramp_time: 0.1, end_time: 0.3,
            output_interval: 0.1)]),
    ])"#,
        cue_list.join(", "),
        agents.join(", ")
    )
}

/// Run the chain on `cues` and check the shell, the supports and the displacement.
fn check_chain(cues: &[DVec3], seed: u64, what: &str) {
    let text = scene(cues, seed);
    let mut sim = Simulation::from_scene_str(&text).expect("scene builds");
    sim.run(|_, _, _| {}).expect("chain runs");
    let world = sim.world();
    let shell = world.resource::<ShellMesh>();
    assert_fe_ready(&shell.report, what);
    let fe = world.resource::<StructureResults>();
    assert_eq!(fe.dropped_elements, 0, "{what}: one piece, nothing dropped");
    assert!(fe.supported_nodes >= 1, "{what}: supports");
    let max = fe.results.summary.max_displacement;
    assert!(max.is_finite(), "{what}: max displacement {max}");
    // supports as the paper tags them: coplanar boundary points, their plane turned into the
    // z = 0 ground with the whole mesh above it (or the cut line of the ground trim)
    let model = &fe.model;
    let z_of = |id: u32| {
        model
            .nodes
            .iter()
            .find(|n| n.id == id)
            .map(|n| n.x[2])
            .expect("support node")
    };
    let mut supports = Vec::new();
    for s in &model.spcs {
        match s.target {
            SpcTarget::Node(id) => supports.push(z_of(id)),
            SpcTarget::Set(set) => {
                supports.extend(model.node_sets[&set].iter().map(|&id| z_of(id)))
            }
        }
    }
    assert!(supports.len() >= 3, "{what}: {} supports", supports.len());
    let off = supports.iter().fold(0.0f64, |m, z| m.max(z.abs()));
    assert!(off <= 1e-9, "{what}: supports {off} m off the z = 0 ground");
    let lowest = model
        .nodes
        .iter()
        .map(|n| n.x[2])
        .fold(f64::INFINITY, f64::min);
    assert!(
        lowest >= -1e-9,
        "{what}: the mesh reaches {lowest} m below the ground"
    );
}

#[test]
fn flagship_layout_gives_an_fe_ready_supported_shell() {
    let cues = flagship_cues();
    assert!(cues.len() >= 3, "{cues:?}");
    check_chain(&cues, 1, "flagship layout");
}

#[test]
fn other_valid_layouts_give_fe_ready_supported_shells() {
    for (seed, n) in [(21u64, 3usize), (22, 4), (23, 5)] {
        let cues = layout(seed, n);
        check_chain(&cues, seed, &format!("layout {seed} ({n} cues) {cues:?}"));
    }
}
