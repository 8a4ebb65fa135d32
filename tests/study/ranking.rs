//! Ranking maths on a hand-made table: the Pareto front and the weighted score of min-max
//! normalised criteria, computed by hand.

use deep_trails::study::criteria::Criteria;
use deep_trails::study::ranking::{dominates, rank};
use deep_trails::study::spec::Weights;

fn c(area: f64, vm: f64, disp: f64, horiz: f64) -> Option<Criteria> {
    Some(Criteria {
        area,
        max_von_mises: vm,
        max_displacement: disp,
        horizontality: horiz,
        mass: 10.0 * area,
        doubly_curved: 50.0,
    })
}

/// Rows (area m^2, von Mises Pa, displacement m, horizontality %):
/// A (10, 2e6, 0.010, 20), B (8, 1e6, 0.005, 10), C (6, 3e6, 0.020, 5), rejected, D (10, 2e6,
/// 0.010, 30).
/// By hand: C is dominated by A (and B, D); A is dominated by D (equal but horizontality 30 > 20);
/// B is not dominated (best stress and displacement); D is not. Front: {B, D}.
/// Normalised (ranges: area 6..10, vm 1e6..3e6, disp 0.005..0.020, horiz 5..30):
/// A: 1, 0.5, 2/3, 0.6 -> mean 0.691667; B: 0.5, 1, 1, 0.2 -> 0.675; C: 0, 0, 0, 0 -> 0;
/// D: 1, 0.5, 2/3, 1 -> 0.791667. Ranks: D 1, A 2, B 3, C 4.
fn table() -> Vec<Option<Criteria>> {
    vec![
        c(10.0, 2e6, 0.010, 20.0),
        c(8.0, 1e6, 0.005, 10.0),
        c(6.0, 3e6, 0.020, 5.0),
        None,
        c(10.0, 2e6, 0.010, 30.0),
    ]
}

#[test]
fn pareto_front_and_equal_weight_scores_match_the_hand_computation() {
    let t = table();
    let r = rank(&t, &Weights::default());
    assert!(r[3].is_none(), "a rejected row is not ranked");
    let got: Vec<(f64, bool, usize)> = r
        .iter()
        .flatten()
        .map(|k| (k.score, k.pareto, k.rank))
        .collect();
    let want = [
        (0.691_666_666_666_666_7, false, 2),
        (0.675, true, 3),
        (0.0, false, 4),
        (0.791_666_666_666_666_7, true, 1),
    ];
    for ((s, p, k), (ws, wp, wk)) in got.iter().zip(want) {
        assert!((s - ws).abs() < 1e-12, "score {s} vs {ws}");
        assert_eq!((*p, *k), (wp, wk));
    }
    let a = t[0].unwrap();
    let d = t[4].unwrap();
    assert!(dominates(&d, &a) && !dominates(&a, &d) && !dominates(&a, &a));
}

#[test]
fn weights_change_the_order_as_computed_by_hand() {
    // only displacement weighted: B (n = 1) first, then A and D (2/3, A first by row order), C.
    let w = Weights {
        area: 0.0,
        max_von_mises: 0.0,
        max_displacement: 1.0,
        horizontality: 0.0,
        mass: 0.0,
        doubly_curved: 0.0,
    };
    let r = rank(&table(), &w);
    let ranks: Vec<usize> = r.iter().flatten().map(|k| k.rank).collect();
    assert_eq!(ranks, [2, 1, 4, 3]);
    // the front does not depend on the weights
    let front: Vec<bool> = r.iter().flatten().map(|k| k.pareto).collect();
    assert_eq!(front, [false, true, false, true]);
    // mass weighted alone (minimised, mass = 10 area): C (60 kg) first, n = 1; A and D 0.
    let w = Weights {
        max_displacement: 0.0,
        mass: 1.0,
        ..w
    };
    let r = rank(&table(), &w);
    assert_eq!(r[2].unwrap().rank, 1);
    assert!((r[1].unwrap().score - 0.5).abs() < 1e-12);
    // a single valid row gets score 1 (every range is empty), is on the front, rank 1
    let one = rank(&[None, c(1.0, 1.0, 1.0, 1.0)], &Weights::default());
    let k = one[1].unwrap();
    assert_eq!((k.score, k.pareto, k.rank), (1.0, true, 1));
}
