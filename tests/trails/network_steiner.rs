//! Steiner minimal tree and minimum spanning tree lengths against analytic values, and the
//! Gilbert-Pollak bounds on random point sets.

use crate::support::split_mix::SplitMix;
use deep_trails::trails::network::{
    fermat_torricelli_length, minimum_spanning_tree_length, steiner_minimal_tree_length,
};
use glam::{DQuat, DVec3};

const SQRT3: f64 = 1.732_050_807_568_877_2;

/// Points of the plane z = 0 moved by a rotation and a shift, so that nothing depends on axes.
fn embed(points: &[[f64; 2]], q: DQuat, shift: DVec3) -> Vec<DVec3> {
    points
        .iter()
        .map(|p| q * DVec3::new(p[0], p[1], 0.0) + shift)
        .collect()
}

fn tilt() -> (DQuat, DVec3) {
    (
        DQuat::from_axis_angle(DVec3::new(0.4, -1.0, 2.0).normalize(), 0.83),
        DVec3::new(3.0, -1.0, 7.0),
    )
}

#[test]
fn equilateral_triangle() {
    let (q, shift) = tilt();
    for a in [1.0, 0.37, 60.0] {
        let p = embed(
            &[[0.0, 0.0], [a, 0.0], [a / 2.0, a * SQRT3 / 2.0]],
            q,
            shift,
        );
        let smt = steiner_minimal_tree_length(&p);
        assert!(
            (smt - SQRT3 * a).abs() <= 1e-12 * a,
            "SMT {smt} vs sqrt(3) {a}"
        );
        let mst = minimum_spanning_tree_length(&p);
        assert!((mst - 2.0 * a).abs() <= 1e-12 * a, "MST {mst} vs 2 {a}");
    }
}

#[test]
fn triangle_with_a_120_degree_angle_or_more_is_its_mst() {
    // Isosceles with apex angle 130 degrees: the Steiner point sits on the apex.
    let apex = 130f64.to_radians() / 2.0;
    let p = [
        DVec3::ZERO,
        DVec3::new(apex.sin(), apex.cos(), 0.0),
        DVec3::new(-apex.sin(), apex.cos(), 0.0),
    ];
    assert!((fermat_torricelli_length(p[0], p[1], p[2]) - 2.0).abs() < 1e-12);
    // Exactly 120 degrees: Fermat point and apex coincide, both formulas give 2.
    let apex = 60f64.to_radians();
    let p = [
        DVec3::ZERO,
        DVec3::new(apex.sin(), apex.cos(), 0.0),
        DVec3::new(-apex.sin(), apex.cos(), 0.0),
    ];
    assert!((fermat_torricelli_length(p[0], p[1], p[2]) - 2.0).abs() < 1e-12);
}

#[test]
fn square_and_rectangle() {
    let (q, shift) = tilt();
    for a in [1.0, 2.5, 36.0] {
        let p = embed(&[[0.0, 0.0], [a, 0.0], [a, a], [0.0, a]], q, shift);
        let smt = steiner_minimal_tree_length(&p);
        assert!(
            (smt - (1.0 + SQRT3) * a).abs() <= 1e-9 * a,
            "SMT {smt} vs (1 + sqrt 3) {a}"
        );
        let mst = minimum_spanning_tree_length(&p);
        assert!((mst - 3.0 * a).abs() <= 1e-12 * a, "MST {mst}");
    }
    // Rectangle w x L (L >= w): the double-Y along the long side has length L + sqrt(3) w.
    // The points are listed in an order that puts the right topology last.
    let (w, l) = (1.0, 2.0);
    let p = embed(&[[0.0, 0.0], [l, w], [0.0, w], [l, 0.0]], q, shift);
    let smt = steiner_minimal_tree_length(&p);
    assert!((smt - (l + SQRT3 * w)).abs() <= 1e-9, "{smt}");
}

#[test]
fn regular_tetrahedron_in_3d() {
    // Edge 1: the Steiner tree pairs opposite edges; its length is sqrt(3) + 1/sqrt(2)
    // (Steiner ratio 0.8131 of the MST's 3, Smith 1992) - below the planar sqrt(3)/2 bound.
    let h = 1.0 / (2.0 * 2f64.sqrt());
    let (q, shift) = tilt();
    let p: Vec<DVec3> = [
        DVec3::new(0.5, 0.0, -h),
        DVec3::new(-0.5, 0.0, -h),
        DVec3::new(0.0, 0.5, h),
        DVec3::new(0.0, -0.5, h),
    ]
    .iter()
    .map(|v| q * *v + shift)
    .collect();
    let smt = steiner_minimal_tree_length(&p);
    assert!((smt - (SQRT3 + 1.0 / 2f64.sqrt())).abs() < 1e-9, "{smt}");
    assert!((minimum_spanning_tree_length(&p) - 3.0).abs() < 1e-12);
}

#[test]
fn random_planar_sets_obey_the_gilbert_pollak_bounds() {
    // For planar sets, MST >= SMT >= (sqrt 3 / 2) MST (Gilbert & Pollak 1968; the lower bound
    // is proved for n = 3 [Gilbert & Pollak], 4 [Pollak 1978], 5 [Du, Yao & Hwang 1985] and
    // 6 [Rubinstein & Weng 1997]). n <= 4 is exact; n = 5, 6 use the heuristic, which can only
    // be longer than the true SMT, so the lower bound must hold for it too.
    let mut rng = SplitMix(2026);
    let mut ratios = Vec::new();
    for trial in 0..400 {
        let n = 3 + trial % 4;
        let pts: Vec<[f64; 2]> = (0..n)
            .map(|_| [rng.unit() * 10.0, rng.unit() * 10.0])
            .collect();
        let q = DQuat::from_axis_angle(
            DVec3::new(rng.unit() - 0.5, rng.unit() - 0.5, rng.unit() + 0.1).normalize(),
            rng.unit() * 3.0,
        );
        let p = embed(&pts, q, DVec3::new(rng.unit(), rng.unit(), rng.unit()));
        let smt = steiner_minimal_tree_length(&p);
        let mst = minimum_spanning_tree_length(&p);
        assert!(smt <= mst * (1.0 + 1e-12), "n {n}: SMT {smt} > MST {mst}");
        assert!(
            smt >= SQRT3 / 2.0 * mst * (1.0 - 1e-12),
            "n {n}: SMT {smt} below bound, MST {mst}"
        );
        ratios.push(smt / mst);
    }
    // The Steiner points must actually help on random sets (mean ratio about 0.96-0.97).
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    assert!(mean < 0.985, "mean SMT/MST {mean}");
}

#[test]
fn random_3d_sets_are_never_longer_than_their_mst() {
    let mut rng = SplitMix(7);
    for trial in 0..200 {
        let n = 3 + trial % 5;
        let p: Vec<DVec3> = (0..n)
            .map(|_| DVec3::new(rng.unit(), rng.unit(), rng.unit()) * 5.0)
            .collect();
        let smt = steiner_minimal_tree_length(&p);
        let mst = minimum_spanning_tree_length(&p);
        assert!(smt <= mst * (1.0 + 1e-12), "SMT {smt} > MST {mst}");
        // In any metric space MST <= 2 SMT (double the tree, shortcut the tour); the 3D ratio
        // is conjectured near 0.784 (Smith & Smith 1995) but not proved, so only the proved
        // bound is asserted.
        assert!(smt >= 0.5 * mst, "SMT {smt}, MST {mst}");
    }
}
