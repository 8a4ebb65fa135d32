//! Tests of `trails::network::prune` (clean-up of the skeleton graph).

use deep_trails::trails::network::graph::{Branch, Node, SkeletonGraph};
use deep_trails::trails::network::{NetworkParams, Thresholds};
use glam::DVec3;

use deep_trails::trails::network::prune::*;

fn node(pos: DVec3) -> Node {
    Node {
        pos,
        members: vec![pos],
        cue: None,
        alive: true,
    }
}

fn line(a: DVec3, b: DVec3) -> Vec<DVec3> {
    let n = a.distance(b).ceil().max(1.0) as usize;
    (0..=n).map(|t| a.lerp(b, t as f64 / n as f64)).collect()
}

/// A Y whose arms stop 3 voxels short of three cues, plus a 4-voxel spur off one arm.
#[test]
fn terminals_join_cues_spurs_go_and_the_y_remains() {
    let centre = DVec3::new(20.0, 20.0, 5.0);
    let dirs: Vec<DVec3> = (0..3)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / 3.0;
            DVec3::new(t.cos(), t.sin(), 0.0)
        })
        .collect();
    let mut g = SkeletonGraph::default();
    g.nodes.push(node(centre));
    for d in &dirs {
        g.nodes.push(node(centre + *d * 12.0));
    }
    let fork = centre + dirs[0] * 6.0;
    g.nodes.push(node(fork));
    g.nodes.push(node(fork + DVec3::Z * 4.0));
    let add = |a: usize, b: usize, g: &mut SkeletonGraph| {
        let pts = line(g.nodes[a].pos, g.nodes[b].pos);
        g.branches.push(Branch {
            a,
            b,
            pts,
            alive: true,
        });
    };
    add(0, 4, &mut g);
    add(4, 1, &mut g);
    add(4, 5, &mut g);
    add(0, 2, &mut g);
    add(0, 3, &mut g);
    let cues: Vec<VoxelCue> = dirs
        .iter()
        .map(|d| VoxelCue {
            centre: centre + *d * 15.0,
            radius: 1.0,
        })
        .collect();
    // The former fixed thresholds, which this graph was drawn for.
    let thresholds = Thresholds {
        spur_length: 8.0,
        junction_merge_distance: 4.0,
        angle_window: [5.0, 15.0],
    };
    clean(&mut g, &cues, &NetworkParams::default(), &thresholds);
    let deg = g.degrees();
    let alive: Vec<usize> = (0..g.nodes.len())
        .filter(|&n| g.nodes[n].alive && deg[n] > 0)
        .collect();
    assert_eq!(alive.len(), 4, "{g:?}");
    assert_eq!(alive.iter().filter(|&&n| deg[n] == 3).count(), 1);
    assert_eq!(
        alive.iter().filter(|&&n| g.nodes[n].cue.is_some()).count(),
        3
    );
    let total: f64 = g
        .branches
        .iter()
        .filter(|b| b.alive)
        .map(|b| b.length(NetworkParams::default().measure()))
        .sum();
    assert!((total - 45.0).abs() < 1e-9, "{total}");
}
