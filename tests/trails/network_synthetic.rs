//! Network analysis of synthetic fields: exact Steiner trees rasterised as tubes must measure
//! their true length, junctions and 120-degree angles in any orientation; disconnected layouts
//! and spurs must be recognised.

use crate::support::networks as network_support;

use deep_trails::trails::network::{NetworkParams, NetworkReport, analyse};
use glam::{DQuat, DVec3};
use network_support::{Layout, ORIGIN, VOXEL, orientations, rasterise, square, triangle};

/// Tube radius of the rasterised trees (voxels).
const TUBE: f64 = 2.5;
/// Cue radius (voxels).
const CUE_RADIUS: f64 = 2.0;

fn run(layout: &Layout, dims: [usize; 3]) -> NetworkReport {
    let field = rasterise(layout, dims, TUBE, 20.0);
    analyse(
        &field,
        dims,
        ORIGIN,
        VOXEL,
        &layout.cues(CUE_RADIUS),
        &NetworkParams::default(),
    )
    .expect("valid input")
}

fn centre(dims: [usize; 3]) -> DVec3 {
    // Slightly off the voxel lattice so that no orientation is accidentally symmetric.
    DVec3::new(dims[0] as f64, dims[1] as f64, dims[2] as f64) / 2.0 + DVec3::new(0.31, -0.17, 0.23)
}

/// Check one placed tree; returns its junction angles' absolute errors from 120 degrees.
fn check_tree(
    name: &str,
    layout: &Layout,
    dims: [usize; 3],
    truth: f64,
    junctions: usize,
    angle_tolerance: f64,
) -> Vec<f64> {
    let r = run(layout, dims);
    let ratio = r.length / truth;
    eprintln!(
        "{name}: length {:.5} m / truth {:.5} m = {ratio:.4}; junctions {}; angles {:?}",
        r.length, truth, r.junctions, r.junction_angles_deg
    );
    assert!((ratio - 1.0).abs() <= 0.03, "{name}: length ratio {ratio}");
    assert_eq!(r.junctions, junctions, "{name}: {:?}", r.graph);
    let mut errors = Vec::new();
    for angles in &r.junction_angles_deg {
        assert_eq!(angles.len(), 3, "{name}: degree-3 junctions");
        for a in angles {
            assert!((a - 120.0).abs() <= angle_tolerance, "{name}: angle {a}");
            errors.push((a - 120.0).abs());
        }
    }
    assert!(r.cues_connected, "{name}");
    errors
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn triangle_steiner_tree_measures_its_length_in_every_orientation() {
    let a = 40.0;
    let dims = [64, 64, 64];
    // The analytic Steiner tree of the equilateral triangle is sqrt(3) a.
    let truth = 3f64.sqrt() * a * VOXEL;
    let base = triangle(a);
    assert!((base.length() * VOXEL - truth).abs() < 1e-12);
    let mut errors = Vec::new();
    for (name, q) in orientations() {
        let layout = base.placed(q, centre(dims));
        errors.extend(check_tree(
            &format!("triangle, {name}"),
            &layout,
            dims,
            truth,
            1,
            5.0,
        ));
    }
    assert!(mean(&errors) <= 2.0, "mean angle error {}", mean(&errors));
}

#[test]
fn square_double_y_measures_its_length_in_every_orientation() {
    let a = 36.0;
    let dims = [72, 72, 72];
    // The analytic Steiner tree of the square is (1 + sqrt 3) a, with two junctions.
    let truth = (1.0 + 3f64.sqrt()) * a * VOXEL;
    let base = square(a);
    assert!((base.length() * VOXEL - truth).abs() < 1e-12);
    // The double-Y's middle branch is short (0.42 a = 15 voxels) and its two thick junctions
    // bend the skeleton at both ends: the worst single angle measured is about 6.6 degrees off
    // (3 of 36 angles beyond 5), so single angles are held to 8 degrees and their mean to 3.
    let mut errors = Vec::new();
    for (name, q) in orientations() {
        let layout = base.placed(q, centre(dims));
        errors.extend(check_tree(
            &format!("square, {name}"),
            &layout,
            dims,
            truth,
            2,
            8.0,
        ));
    }
    assert!(mean(&errors) <= 3.0, "mean angle error {}", mean(&errors));
}

#[test]
fn reported_cue_tree_lengths_match_the_analytic_values() {
    let dims = [64, 64, 64];
    let a = 40.0;
    let layout = triangle(a).placed(DQuat::from_rotation_y(0.4), centre(dims));
    let r = run(&layout, dims);
    let smt = r.steiner_length.unwrap();
    let mst = r.mst_length.unwrap();
    assert!((smt - 3f64.sqrt() * a * VOXEL).abs() < 1e-9, "{smt}");
    assert!((mst - 2.0 * a * VOXEL).abs() < 1e-9, "{mst}");
    let json = serde_json::to_value(&r).unwrap();
    for key in [
        "length",
        "junctions",
        "junction_angles_deg",
        "cues_connected",
        "steiner_length",
        "mst_length",
    ] {
        assert!(json.get(key).is_some(), "summary key {key} missing: {json}");
    }
}

#[test]
fn a_disconnected_layout_reports_unconnected_cues() {
    let dims = [64, 64, 40];
    let c = centre(dims);
    // Two separate bars, each joining two cues: four cues, two components.
    let a0 = c + DVec3::new(-20.0, -10.0, 0.0);
    let a1 = c + DVec3::new(20.0, -10.0, 0.0);
    let b0 = c + DVec3::new(-20.0, 10.0, 3.0);
    let b1 = c + DVec3::new(20.0, 12.0, -2.0);
    let layout = Layout {
        segments: vec![(a0, a1), (b0, b1)],
        terminals: vec![a0, a1, b0, b1],
    };
    let r = run(&layout, dims);
    assert!(!r.cues_connected, "{r:?}");
    let truth = (a0.distance(a1) + b0.distance(b1)) * VOXEL;
    assert!(
        (r.length / truth - 1.0).abs() < 0.03,
        "{} vs {truth}",
        r.length
    );
    assert_eq!(r.junctions, 0);

    // A Y whose third arm stops 10 voxels short of its cue.
    let tri = triangle(40.0).placed(DQuat::from_rotation_x(0.5), centre([64, 64, 64]));
    let mut cut = tri.clone();
    let (s, t) = cut.segments[2];
    cut.segments[2] = (s, s + (t - s) * ((s.distance(t) - 10.0) / s.distance(t)));
    let r = run(&cut, [64, 64, 64]);
    assert!(!r.cues_connected, "{r:?}");
}

#[test]
fn short_side_bumps_are_pruned_and_long_arms_kept() {
    let dims = [64, 64, 64];
    let base = triangle(40.0).placed(DQuat::from_rotation_z(0.2), centre(dims));
    let truth = 3f64.sqrt() * 40.0 * VOXEL;
    // Bumps: 4-voxel side tubes at mid-span of two spokes, perpendicular to the tree plane
    // (they stick out ~1.5 voxels past the tube's surface).
    let mut bumpy = base.clone();
    for k in [0, 1] {
        let (s, t) = base.segments[k];
        let mid = s.lerp(t, 0.55);
        bumpy.segments.push((mid, mid + DVec3::Z * 4.0));
    }
    let r = run(&bumpy, dims);
    assert_eq!(r.junctions, 1, "bumps pruned: {:?}", r.graph);
    assert!(
        (r.length / truth - 1.0).abs() <= 0.03,
        "{}",
        r.length / truth
    );
    assert!(r.cues_connected);

    // A long free arm (15 voxels, ending at no cue) is a real branch, not a spur.
    let mut armed = base.clone();
    let (s, t) = base.segments[0];
    let mid = s.lerp(t, 0.5);
    armed.segments.push((mid, mid + DVec3::Z * 15.0));
    let r = run(&armed, dims);
    assert_eq!(r.junctions, 2, "{:?}", r.graph);
    let with_arm = truth + 15.0 * VOXEL;
    assert!(
        (r.length / with_arm - 1.0).abs() <= 0.05,
        "{}",
        r.length / with_arm
    );
}
