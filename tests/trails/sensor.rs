//! Tests of `trails::sensor` (the conical sensor array and the turn rule (pure functions, unit-
//! tested)).

use glam::Vec3;

use deep_trails::trails::sensor::*;

#[test]
fn seventeen_sensors_are_unit_and_on_two_rings() {
    let sa = 45f32.to_radians();
    let cone = SensorCone::new(2, 8, sa);
    assert_eq!(cone.len(), 17);
    let w = Vec3::new(0.3, -0.5, 0.8).normalize();
    let dirs: Vec<Vec3> = cone.directions(w).collect();
    assert!((dirs[0] - w).length() < 1e-6, "axial sensor on the heading");
    for d in &dirs {
        assert!((d.length() - 1.0).abs() < 1e-5);
    }
    for (ring, phi) in [(0usize, sa / 2.0), (1, sa)] {
        let ring_dirs = &dirs[1 + ring * 8..1 + (ring + 1) * 8];
        for d in ring_dirs {
            assert!((d.dot(w).clamp(-1.0, 1.0).acos() - phi).abs() < 1e-4);
        }
        // Even azimuth spacing: consecutive projections 45 degrees apart.
        let (u, v) = frame(w);
        let az: Vec<f32> = ring_dirs.iter().map(|d| d.dot(v).atan2(d.dot(u))).collect();
        for i in 0..8 {
            let mut da = az[(i + 1) % 8] - az[i];
            da = da.rem_euclid(std::f32::consts::TAU);
            assert!(
                (da - std::f32::consts::FRAC_PI_4).abs() < 1e-4,
                "azimuth step {da}"
            );
        }
    }
}

#[test]
fn frame_is_orthonormal_and_right_handed() {
    for w in [
        Vec3::X,
        Vec3::Y,
        Vec3::Z,
        -Vec3::X,
        Vec3::new(1.0, 1.0, 1.0).normalize(),
    ] {
        let (u, v) = frame(w);
        assert!(u.dot(w).abs() < 1e-6 && v.dot(w).abs() < 1e-6 && u.dot(v).abs() < 1e-6);
        assert!((u.cross(v) - w).length() < 1e-5);
    }
}

#[test]
fn best_prefers_axial_on_ties_and_turn_reaches_the_sensor() {
    assert_eq!(best(&[1.0, 1.0, 0.5]), 0);
    assert_eq!(best(&[1.0, 2.0, 2.0]), 1);
    let w = Vec3::Z;
    let d = Vec3::new(45f32.to_radians().sin(), 0.0, 45f32.to_radians().cos());
    let full = turn(w, d, 45f32.to_radians(), 1.0);
    assert!((full - d).length() < 1e-5);
    let half = turn(w, d, 45f32.to_radians(), 0.5);
    assert!((half.dot(w).acos() - 22.5f32.to_radians()).abs() < 1e-5);
}
