//! The ornament network as a graph: length, junctions, pieces and polylines of a constructed
//! network with known answers.

use deep_trails::bodies::OrnamentNetwork;
use glam::Vec3;

/// A three-armed star (arms of 1 m along +x, +y and -x, each in two 0.5 m edges) and a separate
/// 0.5 m segment.
fn star() -> OrnamentNetwork {
    let nodes = vec![
        Vec3::ZERO,
        Vec3::new(0.5, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 0.5, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(-0.5, 0.0, 0.0),
        Vec3::new(-1.0, 0.0, 0.0),
        Vec3::new(3.0, 3.0, 0.0),
        Vec3::new(3.0, 3.5, 0.0),
    ];
    OrnamentNetwork {
        nodes,
        edges: vec![[0, 1], [1, 2], [3, 0], [3, 4], [0, 5], [5, 6], [7, 8]],
        rib_radius: 0.02,
    }
}

#[test]
fn length_junctions_pieces_and_polylines_of_a_star() {
    let net = star();
    assert!((net.total_length() - 3.5).abs() < 1e-6);
    assert_eq!(net.junctions(), 1);
    assert_eq!(net.components(), 2);
    assert_eq!(net.degrees(), vec![3, 2, 1, 2, 1, 2, 1, 1, 1]);
    let lines = net.polylines();
    assert_eq!(lines.len(), 4, "{lines:?}");
    // Every edge is drawn exactly once, and the arms run from the junction to their ends.
    let drawn: usize = lines.iter().map(|l| l.len() - 1).sum();
    assert_eq!(drawn, net.edges.len());
    for l in &lines[..3] {
        assert_eq!(l[0], Vec3::ZERO);
        assert_eq!(l.len(), 3);
        assert!((l[2].length() - 1.0).abs() < 1e-6);
    }
    let length: f32 = lines
        .iter()
        .map(|l| l.windows(2).map(|w| w[0].distance(w[1])).sum::<f32>())
        .sum();
    assert!((f64::from(length) - net.total_length()).abs() < 1e-6);
}

#[test]
fn a_closed_loop_is_one_polyline() {
    let net = OrnamentNetwork {
        nodes: vec![Vec3::ZERO, Vec3::X, Vec3::ONE, Vec3::Y],
        edges: vec![[0, 1], [1, 2], [2, 3], [3, 0]],
        rib_radius: 0.01,
    };
    let lines = net.polylines();
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].len(), 5);
    assert_eq!(lines[0][0], lines[0][4]);
    assert_eq!((net.junctions(), net.components()), (0, 1));
}
