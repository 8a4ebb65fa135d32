//! Pairing triangles into quads: an approximate maximum-weight matching on the dual graph.
//!
//! Weight of a pair = quality of the quad it forms, 1 - max |corner angle - 90 deg| / 90 deg,
//! times cos of the fold angle; pairs whose quad would be non-convex (a corner >= 180 deg after
//! projection) are not candidates. Greedy by decreasing weight (ties by edge index) gives a
//! 1/2-approximation of the maximum weight matching (Avis 1983); then for each unpaired
//! triangle a depth-limited search for an augmenting alternating path to another unpaired
//! triangle adds pairs (Berge 1957: a matching is maximum iff no augmenting path exists).
//! Blossoms are not shrunk, so a few augmenting paths through odd cycles may be missed.

use crate::mesh::TriMesh;
use crate::mesh::edges::EdgeTable;

/// Result of pairing.
#[derive(Debug, Clone, Default)]
pub struct Pairing {
    /// Quads [a, d, b, c] made of triangle pairs, counter-clockwise.
    pub quads: Vec<[u32; 4]>,
    /// Triangles left unpaired.
    pub single: Vec<u32>,
}

/// Smallest pair weight accepted (a quad with a corner near 0 or 180 deg is worse than a split
/// triangle).
pub const MIN_WEIGHT: f64 = 0.2;

/// The quad from triangles t1 = (a, b, c) and t2 sharing edge b -> a with apex d: [a, d, b, c].
fn quad_of(t1: [u32; 3], t2: [u32; 3], a: u32, b: u32) -> [u32; 4] {
    let c = *t1
        .iter()
        .find(|&&v| v != a && v != b)
        .expect("triangle apex");
    let d = *t2
        .iter()
        .find(|&&v| v != a && v != b)
        .expect("triangle apex");
    [a, d, b, c]
}

fn weight(mesh: &TriMesh, q: [u32; 4]) -> f64 {
    let p = q.map(|v| mesh.positions[v as usize]);
    let normal = (p[2] - p[0]).cross(p[3] - p[1]).normalize_or_zero();
    let mut worst: f64 = 0.0;
    for k in 0..4 {
        let e1 = p[(k + 1) % 4] - p[k];
        let e0 = p[(k + 3) % 4] - p[k];
        // convexity: the turn at each corner must agree with the normal
        if e1.cross(e0).dot(normal) <= 0.0 {
            return 0.0;
        }
        worst = worst.max((e1.angle_between(e0).to_degrees() - 90.0).abs());
    }
    let n1 = (p[2] - p[0]).cross(p[3] - p[0]).normalize_or_zero();
    let n2 = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
    (1.0 - worst / 90.0) * n1.dot(n2).max(0.0)
}

/// Pair the triangles of `mesh` into quads.
pub fn pair_triangles(mesh: &TriMesh, augment_depth: usize) -> Pairing {
    let nt = mesh.triangles.len();
    let table = EdgeTable::build(mesh.triangles.iter().map(|t| t.as_slice()));
    // candidate dual edges: (weight, edge, t1, t2)
    let mut cand: Vec<(f64, u32, u32, u32)> = Vec::new();
    for e in 0..table.len() {
        let u = table.uses_of(e);
        if u.len() != 2 || u[0].forward == u[1].forward {
            continue;
        }
        let [lo, hi] = table.edges[e];
        // the face traversing lo -> hi is t1 with a = lo, b = hi
        let (t1, t2) = if u[0].forward {
            (u[0].face, u[1].face)
        } else {
            (u[1].face, u[0].face)
        };
        let q = quad_of(
            mesh.triangles[t1 as usize],
            mesh.triangles[t2 as usize],
            lo,
            hi,
        );
        let w = weight(mesh, q);
        if w >= MIN_WEIGHT {
            cand.push((w, e as u32, t1, t2));
        }
    }
    cand.sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let mut mate = vec![u32::MAX; nt];
    for &(_, _, t1, t2) in &cand {
        if mate[t1 as usize] == u32::MAX && mate[t2 as usize] == u32::MAX {
            mate[t1 as usize] = t2;
            mate[t2 as usize] = t1;
        }
    }
    // dual adjacency restricted to candidate pairs, sorted by weight (best first)
    let mut adj: Vec<Vec<u32>> = vec![Vec::new(); nt];
    for &(_, _, t1, t2) in &cand {
        adj[t1 as usize].push(t2);
        adj[t2 as usize].push(t1);
    }
    let mut stamp = vec![0u32; nt];
    let mut round = 0u32;
    for start in 0..nt as u32 {
        if mate[start as usize] != u32::MAX || adj[start as usize].is_empty() {
            continue;
        }
        round += 1;
        let mut path = vec![start];
        stamp[start as usize] = round;
        if augment(
            start,
            augment_depth,
            &adj,
            &mate,
            &mut stamp,
            round,
            &mut path,
        ) {
            // path = [free, x1, m(x1), x2, m(x2), ..., free']: re-pair consecutive pairs
            for pair in path.chunks(2) {
                mate[pair[0] as usize] = pair[1];
                mate[pair[1] as usize] = pair[0];
            }
        }
    }
    let mut out = Pairing::default();
    for t in 0..nt as u32 {
        let m = mate[t as usize];
        if m == u32::MAX {
            out.single.push(t);
        } else if t < m {
            let (t1, t2) = (mesh.triangles[t as usize], mesh.triangles[m as usize]);
            // shared edge a -> b in t1
            let (a, b) = (0..3)
                .map(|k| (t1[k], t1[(k + 1) % 3]))
                .find(|&(a, b)| t2.contains(&a) && t2.contains(&b))
                .expect("paired triangles share an edge");
            out.quads.push(quad_of(t1, t2, a, b));
        }
    }
    out
}

/// Depth-limited DFS for an augmenting path from the last vertex of `path` (an even-position,
/// "outer" vertex): step over an unmatched dual edge to y; if y is free, done; otherwise go on
/// from y's mate.
fn augment(
    x: u32,
    depth: usize,
    adj: &[Vec<u32>],
    mate: &[u32],
    stamp: &mut [u32],
    round: u32,
    path: &mut Vec<u32>,
) -> bool {
    if depth == 0 {
        return false;
    }
    for &y in &adj[x as usize] {
        if stamp[y as usize] == round || mate[x as usize] == y {
            continue;
        }
        stamp[y as usize] = round;
        let m = mate[y as usize];
        path.push(y);
        if m == u32::MAX {
            return true;
        }
        if stamp[m as usize] != round {
            stamp[m as usize] = round;
            path.push(m);
            if augment(m, depth - 1, adj, mate, stamp, round, path) {
                return true;
            }
            path.pop();
        }
        path.pop();
    }
    false
}
