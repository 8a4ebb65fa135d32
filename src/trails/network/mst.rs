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
