//! Agent components are the truth: a user system that edits `Heading` between sensing and the
//! motor is what `Move` steps along.

use bevy_ecs::prelude::*;
use deep_trails::prelude::*;
use deep_trails::trails::{Agent, Heading, Position};
use glam::Vec3;

deep_trails::sim_params! {
    /// Test system: turns every agent to +X (phase `Steer`, after sensing, before the motor).
    #[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
    #[serde(deny_unknown_fields, default)]
    struct FaceX {}
}

impl SimSystem for FaceX {
    const NAME: &'static str = "FaceX";
    const PHASE: Phase = Phase::Steer;
    const DOC: &'static str = "Test: every agent heads +X.";
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        Ok(system(|mut q: Query<&mut Heading, With<Agent>>| {
            for mut h in &mut q {
                h.0 = Vec3::X;
            }
        }))
    }
}

struct FaceXPlugin;
impl bevy_app::Plugin for FaceXPlugin {
    fn build(&self, app: &mut bevy_app::App) {
        app.add_sim_system::<FaceX>();
    }
}

fn positions(sim: &mut Simulation) -> Vec<Vec3> {
    let w = sim.world_mut();
    let mut q = w.query_filtered::<(&deep_trails::sim::StableId, &Position), With<Agent>>();
    let mut v: Vec<_> = q.iter(w).map(|(id, p)| (id.0, p.0)).collect();
    v.sort_by_key(|(id, _)| *id);
    v.into_iter().map(|(_, p)| p).collect()
}

#[test]
fn move_steps_along_a_heading_set_by_a_user_system() {
    let scene = r#"Scene(name: "edits", seed: 4,
        field: Field(dims: (32, 32, 32), voxel_size: 0.1, boundary: Absorbing),
        stages: [Stage(name: "s",
            spawn: [Agents(count: 60, region: Box(min: (0.5, 0.5, 0.5), max: (2.5, 2.5, 2.5)))],
            run: Steps(2),
            systems: [FaceX(), Move(step: 1.0, random_turn: 0.0)])])"#;
    let mut sim = Simulation::builder()
        .add_plugin(FaceXPlugin)
        .build_str(scene, "edits.ron")
        .unwrap();
    // The first step spawns the agents (at random headings) and moves them once.
    sim.step().unwrap();
    let before = positions(&mut sim);
    sim.step().unwrap();
    let after = positions(&mut sim);
    assert_eq!(before.len(), 60);
    let mut moved = 0;
    for (a, b) in before.iter().zip(&after) {
        let d = *b - *a;
        // Either a whole step along +X (the user's heading) or blocked in place; never a
        // random heading.
        if d == Vec3::ZERO {
            continue;
        }
        assert_eq!(d, Vec3::X, "agent moved by {d} from {a}");
        moved += 1;
    }
    // 60 agents among 20^3 voxels: a blocked target is rare.
    assert!(moved >= 54, "only {moved} of 60 agents stepped +X");
}
