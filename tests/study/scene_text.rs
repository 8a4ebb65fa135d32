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
