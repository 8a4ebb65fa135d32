//! Tests of `mesh::ball_pivot::pivot` (pivoting a ball around a front edge).

use deep_trails::mesh::ball_pivot::grid::Grid;
use glam::DVec3;
use std::f64::consts::TAU;

use deep_trails::mesh::ball_pivot::pivot::*;

#[test]
fn pivot_over_square_hits_far_corner_with_centre_above() {
    // Unit square split along (0,0)-(1,1): triangle (0, 1, 2) = (0,0),(1,0),(1,1) ccw;
    // the edge 2 -> 0 pivots towards (0,1).
    let pts = vec![
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
    ];
    let r = 1.0;
    let c_old =
        deep_trails::mesh::ball_pivot::ball::ball_centre(pts[0], pts[1], pts[2], r).unwrap();
    let hit = pivot(pts[2], pts[0], c_old, r, [2, 0, 1], &Grid::new(&pts, r)).unwrap();
    assert_eq!(hit.vertex, 3);
    // All four points are co-circular, so the same ball touches (0,1): angle zero.
    assert!(hit.angle().abs() < 1e-9, "angle {}", hit.angle());
    assert!((hit.centre - c_old).length() < 1e-9);
    assert!((hit.centre.distance(pts[3]) - r).abs() < 1e-12);
}

/// The rotation angle of the first touch of `x` by the direct formula of [`PivotFrame`]'s
/// doc, phi = atan2(p) - acos(K / (d |p|)), in [-ANGLE_EPS, 2 pi); `None` if never touched.
fn touch_angle(pi: DVec3, pj: DVec3, c_old: DVec3, r: f64, x: DVec3) -> Option<f64> {
    let axis = (pj - pi).normalize();
    let m = 0.5 * (pi + pj);
    let d = (r * r - 0.25 * pi.distance_squared(pj)).sqrt();
    let u0 = c_old - m;
    let u = (u0 - axis * u0.dot(axis)).normalize();
    let v = axis.cross(u);
    let q = x - m;
    let (qu, qv) = (q.dot(u), q.dot(v));
    let rho = qu.hypot(qv);
    let kappa = 0.5 * (d * d + q.length_squared() - r * r) / (d * rho);
    if kappa.abs() > 1.0 {
        return None;
    }
    let mut phi = qv.atan2(qu) - kappa.acos();
    while phi < -ANGLE_EPS {
        phi += TAU;
    }
    while phi >= TAU {
        phi -= TAU;
    }
    Some(phi)
}

#[test]
fn pruned_grid_pivot_finds_the_brute_force_first_touch() {
    // a wavy sheet of jittered lattice points; many edges pivoted, each against the
    // smallest direct-formula angle over all points
    let h = |i: u64| {
        let mut z = i.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut pts = Vec::new();
    for a in 0..30 {
        for b in 0..30 {
            let k = (a * 30 + b) as u64;
            let (x, y) = (a as f64 + 0.3 * h(3 * k), b as f64 + 0.3 * h(3 * k + 1));
            pts.push(DVec3::new(x, y, 0.8 * (0.4 * x).sin() + 0.1 * h(3 * k + 2)));
        }
    }
    let r = 1.6;
    let grid = Grid::new(&pts, r);
    let mut checked = 0;
    for k in (0..pts.len()).step_by(7) {
        let (i, j) = (k, (k + 1) % pts.len());
        let (pi, pj) = (pts[i], pts[j]);
        if pi.distance(pj) > 1.6 {
            continue;
        }
        // old ball above the edge (+z side, tilted)
        let m = 0.5 * (pi + pj);
        let axis = (pj - pi).normalize();
        let up =
            (DVec3::new(0.3, -0.2, 1.0) - axis * DVec3::new(0.3, -0.2, 1.0).dot(axis)).normalize();
        let d = (r * r - 0.25 * pi.distance_squared(pj)).sqrt();
        let c_old = m + up * d;
        let ex = [i as u32, j as u32, u32::MAX];
        let got = pivot(pi, pj, c_old, r, ex, &grid);
        let want = (0..pts.len())
            .filter(|&x| x != i && x != j)
            .filter_map(|x| touch_angle(pi, pj, c_old, r, pts[x]).map(|a| (a, x)))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        match (got, want) {
            (Some(g), Some((a, x))) => {
                assert!(
                    (g.angle() - a).abs() < 1e-9,
                    "edge {i}: {} vs {a}",
                    g.angle()
                );
                assert_eq!(g.vertex as usize, x, "edge {i}");
                assert!((g.centre.distance(pts[x]) - r).abs() < 1e-9);
                checked += 1;
            }
            (None, None) => {}
            (g, w) => panic!("edge {i}: {g:?} vs {w:?}"),
        }
    }
    assert!(checked > 50, "{checked}");
}

#[test]
fn diamond_angle_orders_like_the_angle() {
    let mut last = -1.0;
    for k in 0..4000 {
        let a = k as f64 * std::f64::consts::TAU / 4000.0 + 1e-12;
        let key = diamond_angle(a.cos(), a.sin());
        assert!(key > last, "angle {a}: {key} after {last}");
        last = key;
    }
    // tiny negative angles count as zero rotation, larger ones wrap to a full turn
    assert!(diamond_angle(1.0, -1e-12) < 1e-11);
    assert!(diamond_angle(1.0, -1e-6) > 3.9);
}

#[test]
fn pivot_over_fold_turns_by_the_dihedral_angle() {
    // Edge along x; old triangle in the z = 0 plane at y < 0, candidate at y = 1, z = -1:
    // the rotation angle is pi/4 relative to flat continuation.
    let pts = [
        DVec3::new(-0.5, 0.0, 0.0),
        DVec3::new(0.5, 0.0, 0.0),
        DVec3::new(0.0, -1.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(0.0, 1.0 / 2f64.sqrt(), -1.0 / 2f64.sqrt()),
    ];
    let r = 2.0;
    // triangle (1, 0, 2) is ccw with normal +z; pivot its edge 1 -> 0
    let c_old =
        deep_trails::mesh::ball_pivot::ball::ball_centre(pts[1], pts[0], pts[2], r).unwrap();
    assert!(c_old.z > 0.0);
    let one = |x: usize| {
        let mut f = PivotFrame::new(pts[1], pts[0], c_old, r, [1, 0, 2]).unwrap();
        f.consider(x as u32, pts[x]);
        f.finish().unwrap()
    };
    let (flat, bent) = (one(3), one(4));
    // Bending the far side down by 45 deg makes the ball turn 45 deg further.
    assert!((bent.angle() - flat.angle() - std::f64::consts::FRAC_PI_4).abs() < 1e-9);
    assert!((bent.centre.distance(pts[4]) - r).abs() < 1e-12);
}
