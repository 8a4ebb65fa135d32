//! A variant's scene is the base scene with its one `Cues(...)` entry replaced: comments and
//! strings that mention `Cues(` are left alone, the rest stays byte for byte, and the result
//! builds as a scene with the variant's cues.

use deep_trails::study::scene_text::{cues_entry, variant_scene};

const BASE: &str = r#"// Cues(cues: []) in a comment is not the entry
Scene(
    name: "Cues(",
    field: Field(dims: (16, 16, 8), voxel_size: 0.1),
    stages: [Stage(name: "trails", spawn: [
        Cues(cues: [Point(at: (0.2, 0.2, 0.2)), Sphere(center: (0.5, (0.5), 0.5), radius: 0.1)]),
        Agents(count: 10),
    ], run: Steps(1), systems: [EmitCues()])],
)
"#;

#[test]
fn the_cues_entry_is_replaced_and_the_rest_kept() {
    let range = cues_entry(BASE, "base.ron").unwrap();
    assert!(BASE[range.clone()].starts_with("Cues(cues: [Point"));
    assert!(BASE[range.clone()].ends_with("radius: 0.1)])"));
    let cues = [[0.25, 0.5, 0.3], [1.0, 1.25, 0.5]];
    let text = variant_scene(BASE, "base.ron", &cues, 0.05).unwrap();
    assert_eq!(&text[..range.start], &BASE[..range.start]);
    assert!(text.ends_with(&BASE[range.end..]));
    assert!(text.contains(
        "Cues(cues: [Sphere(center: (0.25, 0.5, 0.3), radius: 0.05), Sphere(center: (1.0, 1.25, 0.5), radius: 0.05)])"
    ));
    // the variant scene builds, with the variant's two cues
    let mut sim = deep_trails::sim::Simulation::from_scene_str(&text).unwrap();
    sim.step().unwrap();
    let mut q = sim.world_mut().query::<&deep_trails::trails::Cue>();
    let centres: Vec<[f32; 3]> = q
        .iter(sim.world())
        .map(|c| c.spec.centre().to_array())
        .collect();
    assert_eq!(centres, [[0.25, 0.5, 0.3], [1.0, 1.25, 0.5]]);
    // radius 0: points
    let pts = variant_scene(BASE, "base.ron", &cues, 0.0).unwrap();
    assert!(pts.contains("Cues(cues: [Point(at: (0.25, 0.5, 0.3)), Point(at: (1.0, 1.25, 0.5))])"));
}

#[test]
fn a_base_scene_without_or_with_two_cues_entries_is_refused() {
    let none = BASE.replace("Cues(cues: [Point", "Agents(cues: [Point");
    let e = cues_entry(&none, "base.ron").unwrap_err().to_string();
    assert!(
        e.starts_with("base.ron: ") && e.contains("found none"),
        "{e}"
    );
    let two = BASE.replace("Agents(count: 10)", "Cues(cues: [])");
    let e = cues_entry(&two, "base.ron").unwrap_err();
    assert_eq!((e.line, e.col), (7, 9), "{e}");
    assert!(e.to_string().contains("found 2"), "{e}");
}

#[test]
fn the_structure_entry_is_read_and_rewritten_standing_on_one_orientation() {
    use deep_trails::fe::stage::{StructureParams, SupportSelection};
    use deep_trails::fe::supports::{GroundTrim, OrientationChoice};
    use deep_trails::study::scene_text::{structure_entry, with_orientation};
    let scene = include_str!("../../scenes/study_base.ron");
    let (range, p) = structure_entry(scene, "study_base.ron").unwrap();
    assert!(scene[range.clone()].starts_with("Structure(supports: Coplanar"));
    // the values as the scene writes them, defaults elsewhere
    let written = StructureParams {
        supports: SupportSelection::Coplanar,
        plane_tolerance: Some(0.02),
        orientation: OrientationChoice::Largest,
        ground: GroundTrim::Cues,
        ramp_time: 0.1,
        end_time: 0.3,
        output_interval: 0.05,
        ..StructureParams::default()
    };
    assert_eq!(p, written);
    let text = with_orientation(scene, "study_base.ron", OrientationChoice::Index(2)).unwrap();
    assert_eq!(&text[..range.start], &scene[..range.start]);
    assert!(text.ends_with(&scene[range.end..]));
    let (_, q) = structure_entry(&text, "o2.ron").unwrap();
    assert_eq!(
        q,
        StructureParams {
            orientation: OrientationChoice::Index(2),
            ..written
        }
    );
    // the rewritten scene builds
    deep_trails::sim::Simulation::from_scene_str(&text).unwrap();
    // an error inside the entry names its line and column in the scene
    let bad = scene.replace("end_time: 0.3", "end_tme: 0.3");
    let e = structure_entry(&bad, "bad.ron").unwrap_err();
    let at = bad.find("end_tme").unwrap();
    let line = bad[..at].matches('\n').count() + 1;
    let col = at - bad[..at].rfind('\n').unwrap();
    assert_eq!((e.line, e.col), (line, col), "{e}");
}
