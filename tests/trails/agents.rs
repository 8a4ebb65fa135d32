//! Physarum agents stepped headlessly: Jones' exclusion rule holds at every step, agents stay
//! inside the grid, and a population shrinkage reaches its target.

use deep_trails::prelude::*;
use deep_trails::trails::{Agent, Position};
use std::collections::BTreeSet;

fn scene(extra: &str, border: &str) -> String {
    format!(
        r#"Scene(
    name: "crowd",
    seed: 4,
    field: Field(dims: (24, 20, 12), voxel_size: 0.1, boundary: Closed),
    stages: [Stage(
        name: "trails",
        spawn: [Cues(cues: [Point(at: (1.2, 1.0, 0.6))]), Agents(fraction: 0.3)],
        run: Steps(60),
        systems: [EmitCues(), Sense(offset: 4.0), Move(border: {border}, random_turn: 0.05), Deposit(), Diffuse(){extra}],
    )],
)"#
    )
}

fn voxels(sim: &mut Simulation) -> (usize, BTreeSet<[i32; 3]>) {
    let dims = sim.world().resource::<VoxelField>().dims();
    let mut q = sim
        .world_mut()
        .query_filtered::<&Position, bevy_ecs::query::With<Agent>>();
    let mut set = BTreeSet::new();
    let mut n = 0;
    for p in q.iter(sim.world()) {
        let v = p.0.floor();
        assert!(v.x >= 0.0 && v.y >= 0.0 && v.z >= 0.0, "inside: {v}");
        assert!(
            (v.x as usize) < dims[0] && (v.y as usize) < dims[1] && (v.z as usize) < dims[2],
            "inside: {v}"
        );
        set.insert([v.x as i32, v.y as i32, v.z as i32]);
        n += 1;
    }
    (n, set)
}

#[test]
fn no_two_agents_ever_share_a_voxel() {
    for border in ["Clamp", "Reflect", "Wrap"] {
        let mut sim = Simulation::from_scene_str(&scene("", border)).unwrap();
        sim.step().unwrap();
        let (n0, _) = voxels(&mut sim);
        assert_eq!(n0, (24.0f64 * 20.0 * 12.0 * 0.3).round() as usize);
        let mut moved_any = false;
        let mut last = BTreeSet::new();
        for _ in 0..59 {
            sim.step().unwrap();
            let (n, set) = voxels(&mut sim);
            assert_eq!(
                set.len(),
                n,
                "{border}: {} agents share voxels",
                n - set.len()
            );
            moved_any |= !last.is_empty() && set != last;
            last = set;
        }
        assert!(moved_any, "{border}: agents moved");
    }
}

#[test]
fn shrink_reaches_its_target_and_keeps_exclusion() {
    let mut sim = Simulation::from_scene_str(&scene(
        ", Shrink(from_step: 10, to_step: 40, to_count: 300)",
        "Clamp",
    ))
    .unwrap();
    sim.step_n(25).unwrap();
    let (mid, set) = voxels(&mut sim);
    assert_eq!(set.len(), mid);
    let n0 = (24.0f64 * 20.0 * 12.0 * 0.3).round() as usize;
    assert!(mid < n0 && mid > 300, "half-way: {mid}");
    sim.step_n(35).unwrap();
    let (end, set) = voxels(&mut sim);
    assert_eq!(end, 300);
    assert_eq!(set.len(), end);
}

#[test]
fn the_domain_mask_absorbs_and_blocks_agents() {
    // A ball of radius 0.8 m in a 2.4 x 2.0 x 1.2 m box: everything else is outside the domain.
    let text = scene("", "Clamp").replace(
        "boundary: Closed)",
        "boundary: Closed, mask: [Sphere(center: (1.2, 1.0, 0.6), radius: 0.8)])",
    );
    let mut sim = Simulation::from_scene_str(&text).unwrap();
    for _ in 0..40 {
        sim.step().unwrap();
        let world = sim.world_mut();
        let field = world.resource::<VoxelField>().clone();
        for (i, v) in field.values().iter().enumerate() {
            if !field.is_inside(i) {
                assert_eq!(*v, 0.0, "masked voxel {i} holds attractant");
            }
        }
        let mut q = world.query_filtered::<&Position, bevy_ecs::query::With<Agent>>();
        let mut n = 0;
        for p in q.iter(world) {
            let i = field.index_of(p.0).unwrap();
            assert!(field.is_inside(i), "agent in a masked voxel at {}", p.0);
            n += 1;
        }
        assert!(n > 0);
    }
}

#[test]
fn recycled_agents_leave_the_margin_for_a_cue_and_keep_exclusion() {
    // A tenth of the 24 x 20 x 12 voxels hold agents, spawned over the whole field: the 320 or
    // so in the 2-voxel margin must find room off it, and none may stay there. (Each of the 32
    // picks in the cue's ball is off the margin and free with a chance of about 0.4 here, so
    // a miss, which leaves an agent in place for a step, has a chance of about 1e-7.)
    let text = scene(", Recycle()", "Clamp").replace("fraction: 0.3", "fraction: 0.1");
    let mut sim = Simulation::from_scene_str(&text).unwrap();
    let n0 = (24.0f64 * 20.0 * 12.0 * 0.1).round() as usize;
    for _ in 0..30 {
        sim.step().unwrap();
        let (n, set) = voxels(&mut sim);
        assert_eq!(n, n0, "the population is kept");
        assert_eq!(set.len(), n, "{} agents share voxels", n - set.len());
        let occupied = sim
            .world()
            .resource::<deep_trails::trails::Occupancy>()
            .count();
        assert_eq!(occupied, n, "the occupancy grid follows the agents");
        let in_margin = set
            .iter()
            .filter(|v| (0..3).any(|a| v[a] < 2 || v[a] >= [24, 20, 12][a] - 2))
            .count();
        assert_eq!(in_margin, 0, "agents left in the margin");
    }
}
