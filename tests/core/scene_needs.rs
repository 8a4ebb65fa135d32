//! A system or spawner whose input no entry of the scene provides is an error when the scene is
//! built, at the entry's line, naming the provider; not a silent no-op at run time.

use deep_trails::prelude::*;

fn scene(spawn: &str, systems: &str) -> String {
    format!(
        "Scene(\n    name: \"needs\",\n    field: Field(dims: (8, 8, 8), voxel_size: 0.1),\n    stages: [\n        Stage(\n            name: \"s\",\n            spawn: [{spawn}],\n            run: Steps(1),\n            systems: [\n                {systems},\n            ],\n        ),\n    ],\n)\n"
    )
}

fn error(text: &str) -> deep_trails::scene::SceneError {
    Simulation::from_scene_str(text).expect_err("the scene must not build")
}

#[test]
fn planes_systems_without_planes_name_the_planes_spawner() {
    let e = error(&scene("", "Separation()"));
    assert_eq!(e.line, 10, "{e}");
    assert!(
        e.message.contains("`Separation` needs agent planes")
            && e.message.contains("`Planes(...)`"),
        "{e}"
    );
    let e = error(&scene(
        "Planes(count: 10, region: Field)",
        "FrameAlignment()",
    ));
    assert!(e.message.contains("`Trajectories(...)`"), "{e}");
}

#[test]
fn trails_systems_without_agents_name_the_agents_spawner() {
    let e = error(&scene("", "Sense(offset: 3.0)"));
    assert_eq!((e.line, e.col), (10, 17), "{e}");
    assert!(
        e.message.contains("`Sense` needs physarum agents") && e.message.contains("`Agents(...)`"),
        "{e}"
    );
    // With the spawner the same systems build.
    Simulation::from_scene_str(&scene(
        "Agents(count: 5)",
        "Sense(offset: 3.0), Move(), Deposit()",
    ))
    .unwrap();
}

#[test]
fn mesh_and_structure_stages_without_input_name_their_providers() {
    let e = error(&scene("", "ReconstructMesh()"));
    assert!(
        e.message.contains("point cloud") && e.message.contains("`PlaneCloud(...)`"),
        "{e}"
    );
    let e = error(&scene("", "Structure()"));
    assert!(
        e.message
            .contains("`ReconstructMesh(...)` or `LoadMesh(...)`"),
        "{e}"
    );
    let e = error(&scene("Trajectories()", "Diffuse()"));
    assert!(e.message.contains("`RecordTrails(...)`"), "{e}");
}

#[test]
fn a_provider_in_an_earlier_stage_satisfies_the_need() {
    let text = "Scene(\n    name: \"two\",\n    field: Field(dims: (8, 8, 8), voxel_size: 0.1),\n    stages: [\n        Stage(name: \"a\", spawn: [Planes(count: 10, region: Field)], run: Steps(1), systems: []),\n        Stage(name: \"b\", run: Steps(1), systems: [Separation(), PlaneIntegrate()]),\n    ],\n)\n";
    Simulation::from_scene_str(text).unwrap();
}
