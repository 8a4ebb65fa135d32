//! An FE model lives in the bevy world it is installed in: one entity per node and shell,
//! indexing into the one dense state the cycle runs on, so an edit of that state between cycles
//! is what the next cycle integrates; installing another model replaces the first.

use crate::support::fe_models as fe_common;

use bevy_ecs::prelude::*;
use deep_trails::fe::Solver;
use deep_trails::fe::cycle::FeTime;
use deep_trails::fe::entities::{FeNode, ShellElement};
use deep_trails::fe::state::FeState;
use glam::DVec3;

/// A free, unloaded 4 x 2 plate 0.4 x 0.2 m, 4 mm, elastic fibreglass-like constants.
fn free_plate(nx: usize, ny: usize) -> deep_trails::fe::Model {
    let (nodes, shells) = fe_common::grid(nx, ny, |i, j| [0.1 * i as f64, 0.1 * j as f64, 0.0]);
    fe_common::base(nodes, shells, 1950.0, 1.3e10, 0.284, 0.004)
}

#[test]
fn entities_index_the_state_the_cycle_runs_on() {
    let mut world = World::new();
    let bystander = world.spawn_empty().id();
    let model = free_plate(4, 2);
    let mut solver = Solver::new(&mut world, &model).unwrap();

    // One entity per node and shell; the shells' node entities are the model's nodes.
    let w = solver.world_mut();
    let mut nodes = w.query::<(Entity, &FeNode)>();
    let by_entity: std::collections::BTreeMap<Entity, FeNode> =
        nodes.iter(w).map(|(e, n)| (e, *n)).collect();
    assert_eq!(by_entity.len(), model.nodes.len());
    let mut shells = w.query::<&ShellElement>();
    let shells: Vec<ShellElement> = shells.iter(w).copied().collect();
    assert_eq!(shells.len(), model.shells.len());
    for el in &shells {
        let deck = model.shells.iter().find(|s| s.id == el.id).unwrap();
        let ids = el.nodes.map(|e| by_entity[&e].id);
        assert_eq!(ids, deck.nodes, "shell {}", el.id);
    }

    // A user sets a uniform velocity in the state: a rigid translation, no strain, no force,
    // so every node moves by v t exactly as far as rounding allows.
    let v = DVec3::new(0.0, 0.0, 0.1);
    solver.state_mut().v.iter_mut().for_each(|x| *x = v);
    for _ in 0..50 {
        solver.cycle().unwrap();
    }
    let t = solver.time().time;
    assert!(t > 0.0 && solver.time().cycle == 50);
    let s = solver.state();
    for n in by_entity.values() {
        let m = s.node_motion(n.index as usize);
        assert!((m.displacement - v * t).length() < 1e-12 * (v * t).length() + 1e-15);
        assert!((m.velocity - v).length() < 1e-12);
        assert!(
            m.force.length() < 1e-9,
            "node {}: force {:?}",
            n.id,
            m.force
        );
    }

    // A second model replaces the first: its entities and state only, the bystander untouched.
    let second = free_plate(2, 1);
    let solver = Solver::new(&mut world, &second).unwrap();
    assert_eq!(solver.time().cycle, 0);
    drop(solver);
    let mut nodes = world.query::<&FeNode>();
    assert_eq!(nodes.iter(&world).count(), second.nodes.len());
    let mut shells = world.query::<&ShellElement>();
    assert_eq!(shells.iter(&world).count(), second.shells.len());
    assert_eq!(world.resource::<FeState>().x.len(), second.nodes.len());
    assert_eq!(world.resource::<FeTime>().time, 0.0);
    assert!(world.get_entity(bystander).is_ok());
}
