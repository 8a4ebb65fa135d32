//! Tests of `mesh::ball_pivot::out_edges` (the directed mesh edges leaving each vertex during
//! pivoting, in flat per-vertex slots).

use deep_trails::mesh::ball_pivot::out_edges::*;

#[test]
fn edges_beyond_the_inline_slots_are_found() {
    let mut e = OutEdges::new(3);
    for b in 0..3 * SLOTS as u32 {
        e.insert(1, b + 10);
    }
    e.insert(0, 2);
    assert!((0..3 * SLOTS as u32).all(|b| e.contains(1, b + 10)));
    assert!(e.contains(0, 2) && !e.contains(2, 0) && !e.contains(1, 9));
    assert!(!e.contains(1, 10 + 3 * SLOTS as u32));
}
