//! Tests of `trails::network::graph` (the skeleton graph).

use deep_trails::trails::network::simplify::Measure;

use deep_trails::trails::network::graph::*;

use crate::support::networks::unit_cube_grid as grid;

#[test]
fn a_digital_y_has_one_junction_and_three_branches() {
    let g = grid(21);
    let mut s = vec![false; g.len()];
    for t in 0..=8 {
        s[g.index(10, 10 + t, 10)] = true; // up
        s[g.index(10 - t, 10 - t, 10)] = true; // diagonal left
        s[g.index(10 + t, 10 - t, 10)] = true; // diagonal right
    }
    let graph = SkeletonGraph::from_skeleton(&s, &g);
    let deg = graph.degrees();
    let junctions: Vec<usize> = (0..graph.nodes.len()).filter(|&n| deg[n] >= 3).collect();
    let ends = (0..graph.nodes.len()).filter(|&n| deg[n] == 1).count();
    assert_eq!(ends, 3);
    assert_eq!(junctions.len(), 1, "{graph:?}");
    // Total chain length: 8 + 2 * 8 sqrt(2) voxel steps, about 30.6.
    let m = Measure {
        tolerance: 0.5,
        smoothing: 0,
    };
    let total: f64 = graph.branches.iter().map(|b| b.length(m)).sum();
    assert!((total - (8.0 + 16.0 * 2f64.sqrt())).abs() < 1.5, "{total}");
}

#[test]
fn a_closed_loop_becomes_one_node_with_a_loop_branch() {
    let g = grid(12);
    let mut s = vec![false; g.len()];
    // A square ring with cut corners: every voxel has exactly two 26-neighbours.
    for t in 3..9 {
        for (x, y) in [(t, 2), (t, 9), (2, t), (9, t)] {
            s[g.index(x, y, 5)] = true;
        }
    }
    let graph = SkeletonGraph::from_skeleton(&s, &g);
    assert_eq!(graph.branches.len(), 1, "{graph:?}");
    let b = &graph.branches[0];
    assert_eq!(b.a, b.b);
    assert_eq!(graph.degrees()[b.a], 2);
}
