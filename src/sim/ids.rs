//! Stable entity ids: assigned in spawn order, independent of bevy's entity allocation.

use bevy_ecs::prelude::*;

/// A stable id for an entity, assigned sequentially at spawn; the canonical sort key for
/// determinism and the key of the entity's random stream.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct StableId(pub u64);

/// Hands out [`StableId`]s in order.
#[derive(Resource, Debug, Default)]
pub struct IdAllocator {
    next: u64,
}

impl IdAllocator {
    /// The next id.
    pub fn next_id(&mut self) -> StableId {
        let id = StableId(self.next);
        self.next += 1;
        id
    }
    /// How many ids were handed out.
    pub fn count(&self) -> u64 {
        self.next
    }
}
