//! The directed mesh edges leaving each vertex during pivoting, in flat per-vertex slots.
//!
//! Ball pivoting asks, before every join, whether the directed edge `a -> b` already exists
//! (Bernardini et al. 1999, sec. 4.4: a new triangle may not repeat an edge direction, which
//! keeps the output edge-manifold and consistently oriented). On an evenly sampled surface a
//! vertex has about six triangles, so each vertex gets [`SLOTS`] inline slots in one flat
//! array (one allocation for the whole cloud, nothing to free per vertex); the rare vertex with
//! more keeps the rest in an overflow map that is only looked up, never iterated, so its order
//! cannot reach results.

use std::collections::HashMap;

/// Inline slots per vertex (out-degree held without the overflow map).
pub const SLOTS: usize = 8;

/// Marks an empty slot.
const EMPTY: u32 = u32::MAX;

/// Directed edges `a -> b` by start vertex.
#[derive(Debug, Clone)]
pub struct OutEdges {
    slots: Vec<[u32; SLOTS]>,
    overflow: HashMap<u32, Vec<u32>>,
}

impl OutEdges {
    /// No edges over `n` vertices.
    pub fn new(n: usize) -> Self {
        Self {
            slots: vec![[EMPTY; SLOTS]; n],
            overflow: HashMap::new(),
        }
    }

    /// True if the directed edge `a -> b` was inserted.
    #[inline]
    pub fn contains(&self, a: u32, b: u32) -> bool {
        let row = &self.slots[a as usize];
        if row.contains(&b) {
            return true;
        }
        row[SLOTS - 1] != EMPTY && self.overflow.get(&a).is_some_and(|l| l.contains(&b))
    }

    /// Insert the directed edge `a -> b` (`b` must not be `u32::MAX`).
    #[inline]
    pub fn insert(&mut self, a: u32, b: u32) {
        let row = &mut self.slots[a as usize];
        match row.iter_mut().find(|s| **s == EMPTY) {
            Some(s) => *s = b,
            None => self.overflow.entry(a).or_default().push(b),
        }
    }
}
