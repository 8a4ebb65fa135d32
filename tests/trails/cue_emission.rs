//! Tests of the cues' emission (`EmitCues()`): a sphere's total emission and its centroid do
//! not depend on where its centre falls inside a voxel.

use deep_trails::field::VoxelField;
use deep_trails::field::coverage::ball_coverage;
use deep_trails::sim::Simulation;
use glam::Vec3;

/// The field after one `EmitCues()` step of one sphere cue covered by volume, of `radius`
/// voxels centred at `centre` (voxel coordinates) in a 16^3 field of 0.05 m voxels,
/// stimulus 5.
fn emitted(centre: Vec3, radius: f32) -> VoxelField {
    let w = centre * 0.05;
    let text = format!(
        r#"Scene(name: "cue", seed: 1,
    field: Field(dims: (16, 16, 16), voxel_size: 0.05, boundary: Closed),
    stages: [Stage(name: "emit",
        spawn: [Cues(cues: [Sphere(center: ({}, {}, {}), radius: {}, stimulus: 5.0)], spheres: Volume)],
        run: Steps(1),
        systems: [EmitCues()])])"#,
        w.x,
        w.y,
        w.z,
        radius * 0.05
    );
    let mut sim = Simulation::from_scene_str(&text).unwrap();
    sim.step().unwrap();
    sim.world().resource::<VoxelField>().clone()
}

/// Total and centroid (voxel coordinates, voxel centres at + 0.5) of a field.
fn total_and_centroid(f: &VoxelField) -> (f64, Vec3) {
    let mut sum = 0.0;
    let mut moment = glam::DVec3::ZERO;
    for (i, &v) in f.values().iter().enumerate() {
        let [x, y, z] = f.coords(i);
        let c = glam::DVec3::new(x as f64, y as f64, z as f64) + 0.5;
        sum += v as f64;
        moment += c * v as f64;
    }
    (sum, (moment / sum).as_vec3())
}

/// Sub-voxel positions of a centre: at a voxel centre, at a face, an edge and a corner of the
/// voxel, and generic ones.
const OFFSETS: [[f32; 3]; 7] = [
    [0.5, 0.5, 0.5],
    [0.0, 0.5, 0.5],
    [0.0, 0.0, 0.5],
    [0.0, 0.0, 0.0],
    [0.13, 0.71, 0.42],
    [0.9, 0.05, 0.33],
    [0.27, 0.27, 0.88],
];

#[test]
fn a_sphere_emits_its_volume_wherever_its_centre_falls() {
    // Stimulus 5 x weight 1 x 4/3 pi r^3 voxels per step, to 1e-5 relative (f32 sums of
    // 30-200 voxel shares), and the emission's centroid over the voxel centres within 0.05
    // voxel of the sphere's centre (with exact overlap volumes it is up to 0.04 off at radius
    // 1, over 200 sub-voxel positions: a piece's own centroid is not its voxel's centre).
    // Counting the voxels whose centres lie in the ball gives 2 to 8 voxels at radius 1 (10 to
    // 40 units) and puts the centroid up to 0.35 voxel off.
    for radius in [1.0f32, 1.7, 3.0] {
        let want = 5.0 * 4.0 / 3.0 * std::f64::consts::PI * (radius as f64).powi(3);
        for o in OFFSETS {
            let centre = Vec3::splat(8.0) + Vec3::from(o);
            let (total, centroid) = total_and_centroid(&emitted(centre, radius));
            assert!(
                (total / want - 1.0).abs() < 1e-5,
                "radius {radius}, centre {centre}: total {total}, want {want}"
            );
            assert!(
                centroid.distance(centre) < 0.05,
                "radius {radius}, centre {centre}: centroid {centroid}"
            );
        }
    }
}

#[test]
fn ball_coverage_is_the_overlap_volume() {
    let field = VoxelField::new([8, 8, 8], 1.0, Vec3::ZERO, Default::default());
    // A ball of radius 0.5 at a voxel centre lies in that voxel: all of it there.
    let c = ball_coverage(&field, Vec3::splat(3.5), 0.5);
    assert_eq!(c.len(), 1);
    assert_eq!(c[0].0, field.index(3, 3, 3));
    assert!((c[0].1 as f64 - std::f64::consts::PI / 6.0).abs() < 1e-6);
    // A ball centred on a lattice point is split equally among the 8 voxels around it.
    let c = ball_coverage(&field, Vec3::splat(4.0), 0.8);
    assert_eq!(c.len(), 8);
    let each = 4.0 / 3.0 * std::f64::consts::PI * 0.512 / 8.0;
    for (_, v) in &c {
        assert!((*v as f64 - each).abs() < 1e-6, "{v} against {each}");
    }
    // Radius 2 around a voxel centre: the voxel itself and its 6 face neighbours lie wholly
    // inside (their farthest corners at 1.66 voxels); the shares lie in [0, 1].
    let c = ball_coverage(&field, Vec3::splat(3.5), 2.0);
    for (i, v) in &c {
        let [x, y, z] = field.coords(*i);
        let d: i32 = [x, y, z].iter().map(|&a| (a as i32 - 3).abs()).sum();
        let max = [x, y, z]
            .iter()
            .map(|&a| (a as i32 - 3).abs())
            .max()
            .unwrap();
        if max <= 1 && d <= 1 {
            assert!((v - 1.0).abs() < 1e-3, "voxel {x} {y} {z}: {v}");
        }
        assert!((0.0..=1.0 + 1e-4).contains(v), "voxel {x} {y} {z}: {v}");
    }
    // A ball cut by the grid's face keeps only its part inside.
    let c = ball_coverage(&field, Vec3::new(0.0, 4.0, 4.0), 1.0);
    let half: f64 = c.iter().map(|(_, v)| *v as f64).sum();
    assert!(
        (half - 2.0 / 3.0 * std::f64::consts::PI).abs() < 1e-3,
        "{half}"
    );
}
