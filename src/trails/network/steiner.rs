//! Euclidean Steiner minimal trees of cue points in 3D: exact for up to 4 points, a documented
//! heuristic above.
//!
//! - 3 points: the Fermat-Torricelli point in closed form, or the two shorter sides when an
//!   angle is >= 120 degrees.
//! - 4 points: the minimum over the three full Steiner topologies (each solved by Smith's
//!   iteration, a convex problem) and every degenerate topology (the spanning trees, and a
//!   3-point Steiner tree with the fourth point hung on its nearest terminal).
//! - 5 to [`EXACT_UP_TO`] points: every full Steiner topology, grown by inserting one terminal
//!   at a time into an edge and relaxed by Smith's iteration, with branch and bound on the
//!   partial trees' lengths (Smith 1992, "How to find Steiner minimal trees in Euclidean
//!   d-space", Algorithmica 7): adding a terminal never shortens a relatively minimal tree, so
//!   a partial tree already longer than the best complete one is not grown further. Degenerate
//!   trees (a Steiner point on a terminal or on another Steiner point) are limits of full
//!   topologies, so the minimum over full topologies is the Steiner minimal tree, up to the
//!   convergence of the iteration: fast for full trees, slow where a Steiner point collapses
//!   onto a terminal (a few 1e-4 of the length after the sweeps allowed here).
//! - More points: minimum spanning tree + iterative Steiner point insertion (Dreyer &
//!   Overton 1998, "Two heuristics for the Euclidean Steiner tree problem"): repeatedly replace
//!   the pair of edges meeting at less than 120 degrees whose replacement by a Fermat point
//!   saves the most, then re-optimise all Steiner points by Smith's iteration. The result is a
//!   valid tree, never longer than the MST, but not guaranteed minimal.

use glam::DVec3;

use super::mst::{minimum_spanning_tree, minimum_spanning_tree_length};

/// Relative change of the Steiner points (per iteration) below which Smith's iteration stops.
const ITERATION_TOLERANCE: f64 = 1e-13;
/// Iteration cap of Smith's iteration.
const MAX_ITERATIONS: usize = 20_000;
/// Most terminals solved exactly by topology enumeration; the insertion heuristic above.
/// 8 terminals have 10395 full topologies (`(2n - 5)!!`), a fraction of a second with
/// branch and bound.
pub const EXACT_UP_TO: usize = 8;
/// Sweeps of Smith's iteration per partial topology of the enumeration.
const ENUMERATION_SWEEPS: usize = 3000;
/// Relative slack on the branch-and-bound cut: a partial tree is cut only when it is longer
/// than the best complete tree by more than this fraction (the iteration stops short of the
/// exact relatively minimal length).
const BOUND_SLACK: f64 = 1e-7;

/// Length of a Steiner minimal tree of `points` (same unit as the points). Exact for
/// `points.len() <= EXACT_UP_TO`, the insertion heuristic (see the module docs) above; 0 for
/// fewer than 2.
pub fn steiner_minimal_tree_length(points: &[DVec3]) -> f64 {
    match points.len() {
        0 | 1 => 0.0,
        2 => points[0].distance(points[1]),
        3 => fermat_torricelli_length(points[0], points[1], points[2]),
        4 => four_point_length([points[0], points[1], points[2], points[3]]),
        _ => steiner_minimal_tree(points).length(),
    }
}

/// A Steiner tree: the terminals (the input points, first) and the Steiner points, joined by
/// `edges` (indices into `points`).
#[derive(Clone, Debug, PartialEq)]
pub struct SteinerTree {
    /// Terminals first, then Steiner points (same unit as the input).
    pub points: Vec<DVec3>,
    /// Number of terminals.
    pub terminals: usize,
    /// Edges between points.
    pub edges: Vec<(usize, usize)>,
}

impl SteinerTree {
    /// Total edge length.
    pub fn length(&self) -> f64 {
        self.edges
            .iter()
            .map(|&(i, j)| self.points[i].distance(self.points[j]))
            .sum()
    }

    /// Number of junctions (points where three or more edges meet) once points closer than
    /// `tolerance` are taken as one: a Steiner point on a terminal is no junction of its own.
    pub fn junctions(&self, tolerance: f64) -> usize {
        let n = self.points.len();
        let mut group: Vec<usize> = (0..n).collect();
        fn root(g: &mut [usize], mut i: usize) -> usize {
            while g[i] != i {
                g[i] = g[g[i]];
                i = g[i];
            }
            i
        }
        for &(i, j) in &self.edges {
            if self.points[i].distance(self.points[j]) < tolerance {
                let (a, b) = (root(&mut group, i), root(&mut group, j));
                group[a.max(b)] = a.min(b);
            }
        }
        let mut degree = vec![0usize; n];
        for &(i, j) in &self.edges {
            let (a, b) = (root(&mut group, i), root(&mut group, j));
            if a != b {
                degree[a] += 1;
                degree[b] += 1;
            }
        }
        degree.iter().filter(|&&d| d >= 3).count()
    }
}

/// A Steiner minimal tree of `points`: exact for up to 4 points (the shortest of every full
/// and degenerate topology, Gilbert & Pollak 1968), the insertion heuristic above (see the
/// module docs). Its [`length`](SteinerTree::length) equals [`steiner_minimal_tree_length`]
/// to rounding.
pub fn steiner_minimal_tree(points: &[DVec3]) -> SteinerTree {
    let mut candidates = vec![spanning_tree(points)];
    match points.len() {
        3 => candidates.push(three_point_tree(points, [0, 1, 2])),
        4 => {
            for left_out in 0..4 {
                let t: Vec<usize> = (0..4).filter(|&i| i != left_out).collect();
                let mut tree = three_point_tree(points, [t[0], t[1], t[2]]);
                let near = t
                    .iter()
                    .copied()
                    .min_by(|&a, &b| {
                        let (da, db) = (points[a], points[b]);
                        da.distance(points[left_out])
                            .total_cmp(&db.distance(points[left_out]))
                    })
                    .expect("three terminals");
                tree.edges.push((near, left_out));
                candidates.push(tree);
            }
            for [a, b, c, d] in [[0, 1, 2, 3], [0, 2, 1, 3], [0, 3, 1, 2]] {
                let (s1, s2) = full_topology_points(points[a], points[b], points[c], points[d]);
                let mut pts = points.to_vec();
                pts.extend([s1, s2]);
                candidates.push(SteinerTree {
                    points: pts,
                    terminals: 4,
                    edges: vec![(a, 4), (b, 4), (4, 5), (c, 5), (d, 5)],
                });
            }
        }
        n if n >= 5 => {
            let heuristic = insertion_heuristic(points).into_tree();
            if n <= EXACT_UP_TO {
                candidates.extend(enumerate_full_topologies(points, heuristic.length()));
            }
            candidates.push(heuristic);
        }
        _ => {}
    }
    candidates
        .into_iter()
        .min_by(|a, b| a.length().total_cmp(&b.length()))
        .expect("the spanning tree is a candidate")
}

/// The minimum spanning tree as a Steiner tree without Steiner points.
fn spanning_tree(points: &[DVec3]) -> SteinerTree {
    SteinerTree {
        points: points.to_vec(),
        terminals: points.len(),
        edges: minimum_spanning_tree(points),
    }
}

/// The Steiner tree of the three terminals `t` of `points`: the two sides at a vertex of 120
/// degrees or more, or three edges to the Fermat point.
fn three_point_tree(points: &[DVec3], t: [usize; 3]) -> SteinerTree {
    let mut tree = SteinerTree {
        points: points.to_vec(),
        terminals: points.len(),
        edges: Vec::new(),
    };
    for k in 0..3 {
        let (v, u, w) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        let (du, dw) = (points[u] - points[v], points[w] - points[v]);
        if du.dot(dw) <= -0.5 * du.length() * dw.length() {
            tree.edges = vec![(v, u), (v, w)];
            return tree;
        }
    }
    tree.points
        .push(fermat_point([points[t[0]], points[t[1]], points[t[2]]]));
    let s = tree.points.len() - 1;
    tree.edges = t.iter().map(|&i| (i, s)).collect();
    tree
}

/// Length of the Steiner minimal tree of three points. If an angle of the triangle is >= 120
/// degrees the tree is the two sides at that vertex; otherwise the distances to the Fermat point
/// sum to `sqrt((a^2 + b^2 + c^2) / 2 + 2 sqrt(3) area)` (classical Fermat-Torricelli identity,
/// e.g. Kimberling, Encyclopedia of Triangle Centers, X(13)).
pub fn fermat_torricelli_length(p0: DVec3, p1: DVec3, p2: DVec3) -> f64 {
    let a = p1.distance(p2);
    let b = p0.distance(p2);
    let c = p0.distance(p1);
    let mst = a + b + c - a.max(b).max(c);
    if a.min(b).min(c) <= f64::EPSILON * (a + b + c) {
        return mst;
    }
    // Law of cosines at each vertex: cos >= 120 deg <=> cos <= -1/2.
    for (s1, s2, opposite) in [(b, c, a), (a, c, b), (a, b, c)] {
        if (s1 * s1 + s2 * s2 - opposite * opposite) / (2.0 * s1 * s2) <= -0.5 {
            return s1 + s2;
        }
    }
    let area = 0.5 * (p1 - p0).cross(p2 - p0).length();
    ((a * a + b * b + c * c) / 2.0 + 2.0 * 3f64.sqrt() * area).sqrt()
}

/// Exact Steiner minimal tree length of four points: the minimum over all full and degenerate
/// topologies (Gilbert & Pollak 1968: a Steiner minimal tree of 4 points is one of these).
pub fn four_point_length(p: [DVec3; 4]) -> f64 {
    let mut best = minimum_spanning_tree_length(&p);
    for left_out in 0..4 {
        let t: Vec<DVec3> = (0..4).filter(|&i| i != left_out).map(|i| p[i]).collect();
        let hang = t
            .iter()
            .map(|q| q.distance(p[left_out]))
            .fold(f64::INFINITY, f64::min);
        best = best.min(fermat_torricelli_length(t[0], t[1], t[2]) + hang);
    }
    for [a, b, c, d] in [[0, 1, 2, 3], [0, 2, 1, 3], [0, 3, 1, 2]] {
        best = best.min(full_topology_length(p[a], p[b], p[c], p[d]));
    }
    best
}

/// Shortest tree of the full topology `a, b - s1 - s2 - c, d`, by Smith's iteration (Smith 1992,
/// "How to find Steiner minimal trees in Euclidean d-space", Algorithmica 7): with weights
/// `1 / |edge|` frozen, the Steiner points solve a linear system; repeat. This is a
/// majorise-minimise step of the (convex) tree length, so it decreases it monotonically.
fn full_topology_length(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    let (s1, s2) = full_topology_points(a, b, c, d);
    s1.distance(a) + s1.distance(b) + s1.distance(s2) + s2.distance(c) + s2.distance(d)
}

/// The Steiner points of the full topology `a, b - s1 - s2 - c, d` by Smith's iteration.
fn full_topology_points(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> (DVec3, DVec3) {
    let scale = a.distance(b) + b.distance(c) + c.distance(d) + d.distance(a);
    let eps = 1e-12 * scale.max(f64::MIN_POSITIVE);
    let centroid = (a + b + c + d) / 4.0;
    let mut s1 = (a + b + centroid) / 3.0;
    let mut s2 = (c + d + centroid) / 3.0;
    let w = |p: DVec3, q: DVec3| 1.0 / p.distance(q).max(eps);
    for _ in 0..MAX_ITERATIONS {
        let (wa, wb, w12, wc, wd) = (w(s1, a), w(s1, b), w(s1, s2), w(s2, c), w(s2, d));
        let alpha = wa + wb + w12;
        let beta = wc + wd + w12;
        let r1 = a * wa + b * wb;
        let r2 = c * wc + d * wd;
        let det = alpha * beta - w12 * w12;
        let n1 = (r1 * beta + r2 * w12) / det;
        let n2 = (r1 * w12 + r2 * alpha) / det;
        let moved = n1.distance(s1).max(n2.distance(s2));
        s1 = n1;
        s2 = n2;
        if moved <= ITERATION_TOLERANCE * scale {
            break;
        }
    }
    (s1, s2)
}

/// Fermat point of three points by Weiszfeld's iteration (Weiszfeld 1937), for triangles whose
/// angles are all below 120 degrees (then the point is interior and the iteration converges).
pub fn fermat_point(p: [DVec3; 3]) -> DVec3 {
    let scale = p[0].distance(p[1]) + p[1].distance(p[2]) + p[2].distance(p[0]);
    let eps = 1e-12 * scale.max(f64::MIN_POSITIVE);
    let mut x = (p[0] + p[1] + p[2]) / 3.0;
    for _ in 0..MAX_ITERATIONS {
        let (mut num, mut den) = (DVec3::ZERO, 0.0);
        for q in p {
            let wq = 1.0 / x.distance(q).max(eps);
            num += q * wq;
            den += wq;
        }
        let next = num / den;
        let moved = next.distance(x);
        x = next;
        if moved <= ITERATION_TOLERANCE * scale {
            break;
        }
    }
    x
}

/// A tree over terminals (the first `terminals` points) and Steiner points (the rest).
#[derive(Clone)]
struct Growing {
    points: Vec<DVec3>,
    terminals: usize,
    adjacency: Vec<Vec<usize>>,
}

impl Growing {
    fn into_tree(self) -> SteinerTree {
        let mut edges = Vec::new();
        for (i, nbrs) in self.adjacency.iter().enumerate() {
            edges.extend(nbrs.iter().filter(|&&j| j > i).map(|&j| (i, j)));
        }
        SteinerTree {
            points: self.points,
            terminals: self.terminals,
            edges,
        }
    }

    fn length(&self) -> f64 {
        let mut total = 0.0;
        for (i, nbrs) in self.adjacency.iter().enumerate() {
            for &j in nbrs.iter().filter(|&&j| j > i) {
                total += self.points[i].distance(self.points[j]);
            }
        }
        total
    }

    fn remove_edge(&mut self, i: usize, j: usize) {
        self.adjacency[i].retain(|&k| k != j);
        self.adjacency[j].retain(|&k| k != i);
    }

    fn add_edge(&mut self, i: usize, j: usize) {
        self.adjacency[i].push(j);
        self.adjacency[j].push(i);
    }

    /// Gauss-Seidel sweeps of Smith's iteration: each Steiner point moves to the
    /// `1 / distance`-weighted mean of its neighbours (a Weiszfeld step, which never lengthens
    /// the tree).
    fn relax_steiner_points(&mut self, scale: f64) {
        self.relax_sweeps(scale, MAX_ITERATIONS);
    }

    /// At most `sweeps` sweeps of [`relax_steiner_points`](Self::relax_steiner_points).
    fn relax_sweeps(&mut self, scale: f64, sweeps: usize) {
        let eps = 1e-12 * scale.max(f64::MIN_POSITIVE);
        for _ in 0..sweeps {
            let mut moved: f64 = 0.0;
            for s in self.terminals..self.points.len() {
                let (mut num, mut den) = (DVec3::ZERO, 0.0);
                for &j in &self.adjacency[s] {
                    let wj = 1.0 / self.points[s].distance(self.points[j]).max(eps);
                    num += self.points[j] * wj;
                    den += wj;
                }
                if den > 0.0 {
                    let next = num / den;
                    moved = moved.max(next.distance(self.points[s]));
                    self.points[s] = next;
                }
            }
            if moved <= ITERATION_TOLERANCE * scale * 1e3 {
                break;
            }
        }
    }
}

/// MST + iterative Steiner point insertion (Dreyer & Overton 1998); see the module docs.
/// The shortest full Steiner topology of `points` (3 or more) by Smith's enumeration with
/// branch and bound (see the module docs); `bound` is the length of a known tree (the cut
/// starts from it). Terminals are inserted in the order of a farthest-first sweep, so that
/// the partial trees are long early and the cut bites. `None` when no full topology is
/// shorter than `bound`.
pub fn enumerate_full_topologies(points: &[DVec3], bound: f64) -> Option<SteinerTree> {
    let n = points.len();
    let order = farthest_first(points);
    let scale = bound.max(f64::MIN_POSITIVE);
    let [a, b, c] = [order[0], order[1], order[2]];
    let mut start = Growing {
        points: points.to_vec(),
        terminals: n,
        adjacency: vec![Vec::new(); n],
    };
    start.points.push((points[a] + points[b] + points[c]) / 3.0);
    start.adjacency.push(Vec::new());
    for t in [a, b, c] {
        start.add_edge(n, t);
    }
    start.relax_sweeps(scale, ENUMERATION_SWEEPS);
    let mut best: Option<(f64, Growing)> = None;
    let mut cut = bound;
    grow(&start, &order, 3, scale, &mut cut, &mut best);
    best.map(|(_, tree)| tree.into_tree())
}

/// Depth-first growth of the topologies of `tree` with `order[k..]` still to insert.
fn grow(
    tree: &Growing,
    order: &[usize],
    k: usize,
    scale: f64,
    cut: &mut f64,
    best: &mut Option<(f64, Growing)>,
) {
    let length = tree.length();
    if length > *cut * (1.0 + BOUND_SLACK) {
        return;
    }
    if k == order.len() {
        if best.as_ref().is_none_or(|(l, _)| length < *l) {
            *cut = cut.min(length);
            *best = Some((length, tree.clone()));
        }
        return;
    }
    let t = order[k];
    let mut edges = Vec::new();
    for (i, nbrs) in tree.adjacency.iter().enumerate() {
        edges.extend(nbrs.iter().filter(|&&j| j > i).map(|&j| (i, j)));
    }
    for (u, v) in edges {
        let mut next = tree.clone();
        next.remove_edge(u, v);
        next.points
            .push((tree.points[u] + tree.points[v] + tree.points[t]) / 3.0);
        next.adjacency.push(Vec::new());
        let s = next.points.len() - 1;
        for w in [u, v, t] {
            next.add_edge(s, w);
        }
        next.relax_sweeps(scale, ENUMERATION_SWEEPS);
        grow(&next, order, k + 1, scale, cut, best);
    }
}

/// Point indices in farthest-first order: the two farthest apart, then each time the point
/// farthest from those taken (first index on ties).
fn farthest_first(points: &[DVec3]) -> Vec<usize> {
    let n = points.len();
    let mut pair = (0, 1);
    for i in 0..n {
        for j in i + 1..n {
            if points[i].distance(points[j]) > points[pair.0].distance(points[pair.1]) {
                pair = (i, j);
            }
        }
    }
    let mut order = vec![pair.0, pair.1];
    while order.len() < n {
        let next = (0..n)
            .filter(|i| !order.contains(i))
            .max_by(|&i, &j| {
                let d = |p: usize| {
                    order
                        .iter()
                        .map(|&o| points[o].distance(points[p]))
                        .fold(f64::INFINITY, f64::min)
                };
                d(i).total_cmp(&d(j)).then(j.cmp(&i))
            })
            .expect("a point left");
        order.push(next);
    }
    order
}

/// The tree grown by the insertion heuristic.
fn insertion_heuristic(points: &[DVec3]) -> Growing {
    let n = points.len();
    let mut tree = Growing {
        points: points.to_vec(),
        terminals: n,
        adjacency: vec![Vec::new(); n],
    };
    for (i, j) in minimum_spanning_tree(points) {
        tree.add_edge(i, j);
    }
    let scale = tree.length();
    for _ in 0..(2 * n) {
        let mut best: Option<(f64, usize, usize, usize, DVec3)> = None;
        for v in 0..tree.points.len() {
            let nbrs = &tree.adjacency[v];
            for (x, &u) in nbrs.iter().enumerate() {
                for &w in &nbrs[x + 1..] {
                    let (pv, pu, pw) = (tree.points[v], tree.points[u], tree.points[w]);
                    let (du, dw) = (pu - pv, pw - pv);
                    if du.length() == 0.0 || dw.length() == 0.0 {
                        continue;
                    }
                    // Only an angle below 120 degrees can be shortened by a Steiner point.
                    if du.dot(dw) / (du.length() * dw.length()) <= -0.5 {
                        continue;
                    }
                    let s = fermat_point([pv, pu, pw]);
                    let gain = du.length() + dw.length()
                        - s.distance(pv)
                        - s.distance(pu)
                        - s.distance(pw);
                    if best.is_none_or(|b| gain > b.0) {
                        best = Some((gain, v, u, w, s));
                    }
                }
            }
        }
        let Some((gain, v, u, w, s)) = best else {
            break;
        };
        if gain <= 1e-12 * scale {
            break;
        }
        tree.remove_edge(v, u);
        tree.remove_edge(v, w);
        tree.points.push(s);
        tree.adjacency.push(Vec::new());
        let si = tree.points.len() - 1;
        for k in [v, u, w] {
            tree.add_edge(si, k);
        }
        tree.relax_steiner_points(scale);
    }
    tree
}
