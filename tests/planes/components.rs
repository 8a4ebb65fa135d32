//! The plane components are the truth: a user system that edits an `AgentPlane` or
//! `PlaneVelocity` component is honoured by the next step, and planes systems without a
//! `Planes` spawner are a scene error.

use bevy_ecs::prelude::*;
use deep_trails::planes::{AgentPlane, PlaneState, PlaneVelocity};
use deep_trails::sim::registry::{SimSystem, SystemConfig, SystemError, system};
use deep_trails::sim::{Clock, Phase, RegisterSim, Simulation, StableId};
use glam::{Quat, Vec3};

/// Where the test system puts the plane with the smallest stable id, m.
const TARGET: Vec3 = Vec3::new(50.0, -20.0, 7.0);
/// The velocity it gives it, m/step.
const KICK: Vec3 = Vec3::new(0.01, 0.0, -0.004);
/// Step (stage step) at whose end the edit happens.
const EDIT_STEP: u64 = 3;

fn target_rotation() -> Quat {
    Quat::from_axis_angle(Vec3::new(1.0, 2.0, -0.5).normalize(), 1.1)
}

deep_trails::sim_params! {
    /// Test system: at the end of step `EDIT_STEP` (phase `Record`, after `PlaneIntegrate`),
    /// move the first plane to `TARGET`, turn it to `target_rotation()` and give it velocity `KICK`.
    #[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
    #[serde(deny_unknown_fields, default)]
    struct Teleport {}
}

impl SimSystem for Teleport {
    const NAME: &'static str = "Teleport";
    const PHASE: Phase = Phase::Record;
    const DOC: &'static str = "Test: moves the first plane once.";
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        Ok(system(
            |clock: Res<Clock>,
             mut planes: Query<(&StableId, &mut AgentPlane, &mut PlaneVelocity)>| {
                if clock.stage_step != EDIT_STEP {
                    return;
                }
                let first = planes.iter().map(|(id, _, _)| id.0).min().unwrap();
                for (id, mut plane, mut vel) in &mut planes {
                    if id.0 == first {
                        plane.origin = TARGET;
                        plane.rotation = target_rotation();
                        vel.0 = KICK;
                    }
                }
            },
        ))
    }
}

struct TestPlugin;

impl bevy_app::Plugin for TestPlugin {
    fn build(&self, app: &mut bevy_app::App) {
        app.add_sim_system::<Teleport>();
    }
}

fn first_plane(sim: &mut Simulation) -> (AgentPlane, Vec3) {
    let world = sim.world_mut();
    let mut q = world.query::<(&StableId, &AgentPlane, &PlaneVelocity)>();
    let (_, p, v) = q.iter(world).min_by_key(|(id, _, _)| id.0).unwrap();
    (*p, v.0)
}

#[test]
fn a_user_system_moving_a_plane_is_honoured_by_the_next_step() {
    // No behaviours: planes rest (zero velocity) unless the test system moves one. With
    // damping c the integrator gives v' = (1 − c) v and x' = x + v' (symplectic Euler).
    let scene = r#"Scene(name: "edit", seed: 5, stages: [Stage(name: "planes",
        spawn: [Planes(count: 40, region: Some(Box(min: (0.0, 0.0, 0.0), max: (1.0, 1.0, 0.2))))],
        run: Steps(6),
        systems: [Separation(weight: 0.0), PlaneIntegrate(damping: 0.3), Teleport()])])"#;
    let mut sim = Simulation::builder()
        .add_plugin(TestPlugin)
        .build_str(scene, "edit.ron")
        .unwrap();
    sim.step_n(EDIT_STEP).unwrap();
    let (plane, vel) = first_plane(&mut sim);
    assert_eq!(plane.origin, TARGET);
    assert_eq!(vel, KICK);
    sim.step().unwrap();
    // One step later the edit is the base of the integration, not overwritten by the dense copy.
    let (plane, vel) = first_plane(&mut sim);
    let v1 = KICK * 0.7;
    assert!((vel - v1).length() < 1e-7, "velocity {vel} vs {v1}");
    let x1 = TARGET + v1;
    assert!(
        (plane.origin - x1).length() < 1e-5,
        "origin {} vs {x1}",
        plane.origin
    );
    assert!(plane.rotation.dot(target_rotation()).abs() > 1.0 - 1e-6);
    // The dense copy and its k-d tree follow the components.
    let state = sim.world().resource::<PlaneState>();
    assert_eq!(state.origins[0], plane.origin);
    let hit = state.index.nearest_one(x1).unwrap();
    assert_eq!(hit.index, 0);
    assert!(hit.distance < 1e-5);
    // The other planes never moved: all inside the spawn box.
    assert!(
        state.origins[1..]
            .iter()
            .all(|o| o.cmpge(Vec3::ZERO).all() && o.cmple(Vec3::new(1.0, 1.0, 0.2)).all())
    );
}

#[test]
fn planes_systems_without_a_planes_spawner_are_a_scene_error() {
    for system in [
        "Separation()",
        "SurfaceCohesion()",
        "PlaneIntegrate()",
        "PlaneCloud()",
    ] {
        let scene = format!(
            "Scene(name: \"none\", stages: [Stage(name: \"planes\",\n    spawn: [],\n    run: Steps(3),\n    systems: [{system}])])"
        );
        let err = Simulation::from_scene_str(&scene).unwrap_err().to_string();
        let name = system.trim_end_matches("()");
        assert!(
            err.contains(&format!("`{name}` needs agent planes"))
                && err.contains("`Planes(...)` in this or an earlier stage"),
            "{system}: {err}"
        );
        // Points at the system's entry: line 4.
        assert!(err.contains(":4:"), "{system}: {err}");
    }
}
