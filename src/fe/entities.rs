//! FE nodes and shell elements as entities of the world the model runs in.
//!
//! Entities are the handles that scenes, tests and exports see: one [`FeNode`] per node and one
//! [`ShellElement`] per shell, spawned once when the model is installed
//! ([`Solver::new`](super::Solver::new)) and kept until another model replaces it. Their state
//! (positions, velocities, forces, masses, constraints, integration-point stresses) lives in the
//! dense [`FeState`] resource at the index each entity carries, which the cycle reads and writes
//! in place, so it is always current: read it with [`FeState::node_motion`] and
//! [`FeState::shell_result`], or edit the arrays (e.g. `FeState::v[node.index]`) between cycles.
//!
//! Why arrays and not one component per node: measured (`benches/fe_cycle.rs` group `gather`,
//! 100 x 100 mesh, a shared 2-core machine), summing the 4 node positions of every element took
//! 41.8 us from the dense arrays and 585 us through `Query::get` on the node entities, 14x
//! slower; the element loop does that gather every cycle.

use super::state::FeState;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// An FE node entity: user id and index into the [`FeState`] node arrays.
#[derive(Debug, Component, Clone, Copy, PartialEq, Eq)]
pub struct FeNode {
    /// User (deck) id.
    pub id: u32,
    /// Index in the [`FeState`] node arrays.
    pub index: u32,
}

/// A shell element entity: user id, index into the [`FeState`] element arrays, part and nodes.
#[derive(Debug, Component, Clone, Copy, PartialEq)]
pub struct ShellElement {
    /// User (deck) id.
    pub id: u32,
    /// Index in the [`FeState`] element arrays.
    pub index: u32,
    /// Part id.
    pub part: u32,
    /// Node entities N1..N4.
    pub nodes: [Entity; 4],
}

/// Despawn the node and shell entities of a previous model (one FE model per world).
pub fn despawn_all(world: &mut World) {
    let mut q = world.query_filtered::<Entity, Or<(With<FeNode>, With<ShellElement>)>>();
    let old: Vec<Entity> = q.iter(world).collect();
    for e in old {
        world.despawn(e);
    }
}

/// Spawn node and element entities for a built state; returns the node entities in index order.
pub fn spawn_all(world: &mut World, s: &FeState, part_ids: &[u32]) -> Vec<Entity> {
    let nodes: Vec<Entity> = world
        .spawn_batch((0..s.node_ids.len()).map(|i| FeNode {
            id: s.node_ids[i],
            index: i as u32,
        }))
        .collect();
    let elems: Vec<ShellElement> = (0..s.elem_ids.len())
        .map(|e| ShellElement {
            id: s.elem_ids[e],
            index: e as u32,
            part: part_ids[s.elem_part[e] as usize],
            nodes: s.conn[e].map(|n| nodes[n as usize]),
        })
        .collect();
    world.spawn_batch(elems);
    nodes
}

/// The motion of one node, read from [`FeState`] ([`FeState::node_motion`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NodeMotion {
    /// Position in m.
    pub position: DVec3,
    /// Displacement from the initial position in m.
    pub displacement: DVec3,
    /// Velocity at the last half step in m/s.
    pub velocity: DVec3,
    /// Angular velocity at the last half step in rad/s.
    pub angular_velocity: DVec3,
    /// Internal force of the last cycle in N (the elements' nodal forces summed; at a support
    /// it is the force the support takes from the structure).
    pub force: DVec3,
    /// Internal moment of the last cycle in N m.
    pub moment: DVec3,
}

/// The integration-point results of one shell, read from [`FeState`]
/// ([`FeState::shell_result`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShellResult {
    /// Von Mises stress at the bottom integration point in Pa.
    pub von_mises_bottom: f64,
    /// Von Mises stress at the top integration point in Pa.
    pub von_mises_top: f64,
    /// Largest effective plastic strain over the integration points.
    pub plastic_strain: f64,
    /// The element has been eroded.
    pub eroded: bool,
}
