//! Tests of `trails::network::steiner` (euclidean Steiner minimal trees of cue points in 3D).

use deep_trails::trails::network::mst::minimum_spanning_tree_length;
use glam::DVec3;

use deep_trails::trails::network::steiner::*;

#[test]
fn obtuse_triangle_is_its_two_short_sides() {
    let p = [
        DVec3::ZERO,
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(-1.0, 0.1, 0.0),
    ];
    let expected = 2.0 + DVec3::new(-1.0, 0.1, 0.0).length();
    assert!((fermat_torricelli_length(p[0], p[1], p[2]) - expected).abs() < 1e-12);
}

#[test]
fn enumeration_matches_the_closed_forms_on_three_and_four_points() {
    // SplitMix64-style scrambling for reproducible points without a generator crate.
    let mut state = 7u64;
    let mut unit = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..40 {
        let p: Vec<DVec3> = (0..4)
            .map(|_| DVec3::new(unit(), unit(), 0.5 * unit()) * 10.0)
            .collect();
        let exact = four_point_length([p[0], p[1], p[2], p[3]]);
        let mst = minimum_spanning_tree_length(&p);
        let t = enumerate_full_topologies(&p, mst * (1.0 + 1e-6)).expect("a tree");
        // Never below the exact length; above it by the slow convergence of Smith's
        // iteration on degenerate trees (2e-4 seen), far below the study's 10 %.
        assert!(
            t.length() >= exact * (1.0 - 1e-9) && t.length() <= exact * 1.01,
            "{} vs {exact}",
            t.length()
        );
        let t = enumerate_full_topologies(&p[..3], mst).expect("a tree");
        let f = fermat_torricelli_length(p[0], p[1], p[2]);
        assert!(
            t.length() >= f * (1.0 - 1e-9) && t.length() <= f * 1.01,
            "{} vs {f}",
            t.length()
        );
    }
}

#[test]
fn fermat_point_sees_the_sides_at_120_degrees() {
    let p = [
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(3.0, 0.5, 0.0),
        DVec3::new(1.0, 2.5, -1.0),
    ];
    let f = fermat_point(p);
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        let cos = (p[i] - f).normalize().dot((p[j] - f).normalize());
        assert!((cos + 0.5).abs() < 1e-9, "cos {cos}");
    }
    let len: f64 = p.iter().map(|q| q.distance(f)).sum();
    assert!((len - fermat_torricelli_length(p[0], p[1], p[2])).abs() < 1e-9);
}
