//! Tests of `trails::network::simple_point` (simple points of 3D binary images, by Bertrand &
//! Malandain's topological numbers (Bertrand & Malandain 1994, "A new characterization of three-
//! dimensional simple points", Pattern Recognition Letters 15)).

use deep_trails::trails::network::simple_point::*;

fn bit(x: i32, y: i32, z: i32) -> u32 {
    1 << ((x + 1) + 3 * (y + 1) + 9 * (z + 1))
}

#[test]
fn textbook_cases() {
    let c = bit(0, 0, 0);
    // The end of a line is simple; the middle of a line is not.
    assert!(is_simple(c | bit(1, 0, 0)));
    assert!(!is_simple(c | bit(1, 0, 0) | bit(-1, 0, 0)));
    // An isolated point is not simple (removing it deletes a component).
    assert!(!is_simple(c));
    // A voxel on a flat face of a solid half-space is simple.
    let mut half = c;
    for z in -1..=0 {
        for y in -1..=1 {
            for x in -1..=1 {
                half |= bit(x, y, z);
            }
        }
    }
    assert!(is_simple(half));
    // The centre of a full 3x3x3 block is interior: removing it makes a cavity.
    assert!(!is_simple((1 << 27) - 1));
    // A point of a plane's interior: removing it punches a tunnel.
    let mut plane = 0;
    for y in -1..=1 {
        for x in -1..=1 {
            plane |= bit(x, y, 0);
        }
    }
    assert!(!is_simple(plane));
    // A staircase corner whose neighbours touch diagonally is simple.
    assert!(is_simple(c | bit(-1, 0, 0) | bit(0, 1, 0)));
    assert!(is_simple(c | bit(-1, 0, 0) | bit(0, 1, 0) | bit(1, 1, 0)));
}

#[test]
fn adjacency_tables_are_symmetric() {
    for p in 0..27 {
        for q in 0..27 {
            assert_eq!((ADJ26[p] >> q) & 1, (ADJ26[q] >> p) & 1);
            assert_eq!((ADJ6[p] >> q) & 1, (ADJ6[q] >> p) & 1);
        }
    }
    assert_eq!(N18.count_ones(), 18);
    // A corner's 2x2x2 block holds 7 other voxels, one of them the (excluded) centre.
    assert_eq!(ADJ26[0].count_ones(), 6);
}
