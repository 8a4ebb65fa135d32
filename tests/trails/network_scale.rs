//! Tests of `trails::network::scale`: the tube radius measured on a mask and its skeleton, and
//! the analysis thresholds that follow it and the cue spacing.

use deep_trails::trails::network::scale::tube_radius;
use deep_trails::trails::network::{NetworkParams, NetworkScale, Thresholds, analyse};
use glam::DVec3;

/// A ring of tube radius `r` and centre-line radius `big` (voxels) around the z axis through
/// the middle of a `dims` grid: 1 inside, 0 outside.
fn ring(dims: [usize; 3], big: f64, r: f64) -> Vec<f32> {
    let c = DVec3::new(dims[0] as f64, dims[1] as f64, dims[2] as f64) / 2.0;
    let mut f = vec![0.0f32; dims[0] * dims[1] * dims[2]];
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            for x in 0..dims[0] {
                let p = DVec3::new(x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5) - c;
                let rho = (p.x * p.x + p.y * p.y).sqrt();
                if (rho - big).hypot(p.z) <= r {
                    f[x + dims[0] * (y + dims[1] * z)] = 1.0;
                }
            }
        }
    }
    f
}

#[test]
fn tube_radius_is_the_cylinder_volume_over_the_length() {
    // V = pi r^2 L: 10 voxels of a 3-voxel tube hold 283 voxels.
    let v = (std::f64::consts::PI * 9.0 * 10.0).round() as usize;
    assert!((tube_radius(v, 10) - 3.0).abs() < 0.01);
    assert_eq!(tube_radius(0, 0), 1.0);
    assert_eq!(tube_radius(2, 10), 1.0, "at least a voxel");
}

#[test]
fn the_analysis_measures_the_radius_of_a_ring_tube() {
    // A ring has no ends for thinning to shorten. Its digital centre-line circle (radius 20)
    // has 8 R / sqrt 2 voxels, 0.90 of its length 2 pi R, so the radius comes out 5 % high
    // (1 / sqrt 0.90), give or take the digital disc's area.
    let dims = [64, 64, 24];
    for r in [3.0, 5.0] {
        let field = ring(dims, 20.0, r);
        let rep = analyse(
            &field,
            dims,
            DVec3::ZERO,
            1.0,
            &[],
            &NetworkParams::default(),
        )
        .unwrap();
        let got = rep.scale.tube_radius;
        assert!(
            got >= 0.97 * r && got <= 1.10 * r,
            "tube radius {got} for a {r}-voxel ring"
        );
        // The ring's measured length is its centre-line circle's, within 3 %.
        let circle = std::f64::consts::TAU * 20.0;
        assert!((rep.length / circle - 1.0).abs() < 0.03, "{}", rep.length);
    }
}

#[test]
fn omitted_thresholds_follow_the_tube_radius_and_the_cue_spacing() {
    // Cues 30 voxels apart at least; 2.5-voxel tubes: the rules give a spur length of 3 r =
    // 7.5, a merge distance of 1.5 r = 3.75 and a window from 2 r / sqrt 3 = 2.887 to 8.660.
    let cues = [
        DVec3::ZERO,
        DVec3::new(30.0, 0.0, 0.0),
        DVec3::new(0.0, 40.0, 0.0),
    ];
    let v = (std::f64::consts::PI * 2.5 * 2.5 * 100.0).round() as usize;
    let scale = NetworkScale::new(v, 100, &cues);
    assert!((scale.tube_radius - 2.5).abs() < 0.01);
    assert_eq!(scale.cue_spacing, Some(30.0));
    let t = NetworkParams::default().thresholds(&scale);
    assert!((t.spur_length - 7.5).abs() < 0.03, "{t:?}");
    assert!((t.junction_merge_distance - 3.75).abs() < 0.02, "{t:?}");
    assert!((t.angle_window[0] - 2.887).abs() < 0.01, "{t:?}");
    assert!((t.angle_window[1] - 8.660).abs() < 0.02, "{t:?}");
    // 8-voxel tubes between cues 30 voxels apart: the spur length stops at half the spacing.
    let wide = NetworkScale {
        tube_radius: 8.0,
        cue_spacing: Some(30.0),
    };
    let t = NetworkParams::default().thresholds(&wide);
    assert_eq!(t.spur_length, 15.0);
    assert!((t.angle_window[0] - 9.238).abs() < 1e-3, "{t:?}");
    // Values given in a scene win.
    let p: NetworkParams = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str("(spur_length: 40.0, junction_merge_distance: 2.0, angle_window: (5.0, 20.0))")
        .unwrap();
    assert_eq!(
        p.thresholds(&wide),
        Thresholds {
            spur_length: 40.0,
            junction_merge_distance: 2.0,
            angle_window: [5.0, 20.0],
        }
    );
}
