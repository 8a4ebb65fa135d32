//! Ranking of the analysed meshes: the Pareto front of the paper's four criteria (area and
//! horizontality maximised, stress and displacement minimised) and a weighted score of min-max
//! normalised criteria.
//!
//! - `a` dominates `b` when it is at least as good in all four criteria and better in one; the
//!   front is every row no other row dominates.
//! - Each criterion is normalised over the valid rows to `(x - min) / (max - min)` when
//!   maximised and `(max - x) / (max - min)` when minimised (1 for every row when all are
//!   equal); the score is the weighted mean `sum w_i n_i / sum w_i`, in [0, 1].
//! - Rank 1 is the highest score; equal scores keep row order.

use super::criteria::Criteria;
use super::spec::Weights;

/// One criterion read from a row.
type Value = fn(&Criteria) -> f64;

/// The ranking of one row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ranked {
    /// Weighted score in [0, 1].
    pub score: f64,
    /// On the Pareto front.
    pub pareto: bool,
    /// 1-based rank by score.
    pub rank: usize,
}

/// The four ranked criteria of a row, each as "larger is better".
fn goals(c: &Criteria) -> [f64; 4] {
    [
        c.area,
        -c.max_von_mises,
        -c.max_displacement,
        c.horizontality,
    ]
}

/// True when `a` dominates `b`.
pub fn dominates(a: &Criteria, b: &Criteria) -> bool {
    let (ga, gb) = (goals(a), goals(b));
    ga.iter().zip(&gb).all(|(x, y)| x >= y) && ga.iter().zip(&gb).any(|(x, y)| x > y)
}

/// Rank the rows; `None` rows (rejected) get no ranking and count for nothing.
pub fn rank(rows: &[Option<Criteria>], w: &Weights) -> Vec<Option<Ranked>> {
    let valid: Vec<(usize, &Criteria)> = rows
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.as_ref().map(|c| (i, c)))
        .collect();
    // (value, weight, maximised) per criterion
    let columns: [(Value, f64, bool); 6] = [
        (|c| c.area, w.area, true),
        (|c| c.max_von_mises, w.max_von_mises, false),
        (|c| c.max_displacement, w.max_displacement, false),
        (|c| c.horizontality, w.horizontality, true),
        (|c| c.mass, w.mass, false),
        (|c| c.doubly_curved, w.doubly_curved, true),
    ];
    let weight_sum: f64 = columns.iter().map(|c| c.1).sum();
    let scores: Vec<f64> = valid
        .iter()
        .map(|(_, c)| {
            let mut s = 0.0;
            for (value, weight, maximised) in &columns {
                if *weight == 0.0 {
                    continue;
                }
                let (lo, hi) = valid
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |m, r| {
                        (m.0.min(value(r.1)), m.1.max(value(r.1)))
                    });
                let n = if hi > lo {
                    let t = (value(c) - lo) / (hi - lo);
                    if *maximised { t } else { 1.0 - t }
                } else {
                    1.0
                };
                s += weight * n;
            }
            s / weight_sum
        })
        .collect();
    let mut order: Vec<usize> = (0..valid.len()).collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]).then(a.cmp(&b)));
    let mut out = vec![None; rows.len()];
    for (place, &k) in order.iter().enumerate() {
        let (i, c) = valid[k];
        let pareto = !valid.iter().any(|(j, o)| *j != i && dominates(o, c));
        out[i] = Some(Ranked {
            score: scores[k],
            pareto,
            rank: place + 1,
        });
    }
    out
}
