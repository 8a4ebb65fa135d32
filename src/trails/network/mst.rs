//! Euclidean minimum spanning trees of point sets (any dimension, here 3D).

use glam::DVec3;

/// Edges `(i, j)` of a Euclidean minimum spanning tree of `points`, by Prim's algorithm
/// (Prim 1957; dense O(n^2) form). Ties break toward the lower index, so the result is
/// deterministic. Empty for fewer than 2 points.
pub fn minimum_spanning_tree(points: &[DVec3]) -> Vec<(usize, usize)> {
    let n = points.len();
    if n < 2 {
        return Vec::new();
    }
    let mut in_tree = vec![false; n];
    let mut best = vec![f64::INFINITY; n];
    let mut parent = vec![0usize; n];
    let mut edges = Vec::with_capacity(n - 1);
    let mut current = 0;
    in_tree[0] = true;
    for _ in 1..n {
        for j in 0..n {
            if !in_tree[j] {
                let d = points[current].distance(points[j]);
                if d < best[j] {
                    best[j] = d;
                    parent[j] = current;
                }
            }
        }
        let next = (0..n)
            .filter(|&j| !in_tree[j])
            .fold(None::<usize>, |acc, j| match acc {
                Some(a) if best[a] <= best[j] => Some(a),
                _ => Some(j),
            })
            .expect("a vertex is left while the tree is incomplete");
        in_tree[next] = true;
        edges.push((parent[next], next));
        current = next;
    }
    edges
}

/// Total length of a Euclidean minimum spanning tree of `points` (same unit as the points;
/// 0 for fewer than 2 points).
pub fn minimum_spanning_tree_length(points: &[DVec3]) -> f64 {
    minimum_spanning_tree(points)
        .iter()
        .map(|&(i, j)| points[i].distance(points[j]))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_and_triangle_match_analytic_lengths() {
        let a = 2.5;
        let sq = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(a, 0.0, 0.0),
            DVec3::new(a, a, 0.0),
            DVec3::new(0.0, a, 0.0),
        ];
        assert!((minimum_spanning_tree_length(&sq) - 3.0 * a).abs() < 1e-12);
        let tri = [
            DVec3::ZERO,
            DVec3::new(a, 0.0, 0.0),
            DVec3::new(a / 2.0, a * 3f64.sqrt() / 2.0, 0.0),
        ];
        assert!((minimum_spanning_tree_length(&tri) - 2.0 * a).abs() < 1e-12);
        assert_eq!(minimum_spanning_tree(&tri).len(), 2);
        assert_eq!(minimum_spanning_tree_length(&tri[..1]), 0.0);
    }

    #[test]
    fn collinear_points_span_their_extent() {
        let pts: Vec<DVec3> = [3.0, -1.0, 7.0, 0.5]
            .iter()
            .map(|&x| DVec3::new(x, 2.0 * x, -x))
            .collect();
        let extent = DVec3::new(8.0, 16.0, -8.0).length();
        assert!((minimum_spanning_tree_length(&pts) - extent).abs() < 1e-12);
    }
}
