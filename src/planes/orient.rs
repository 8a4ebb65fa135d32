//! Consistent normal orientation over a point cloud by propagation along a minimum spanning
//! tree of the k-nearest-neighbour graph (Hoppe, DeRose, Duchamp, McDonald & Stuetzle,
//! "Surface reconstruction from unorganized points", SIGGRAPH 1992, §3.3).

use crate::spatial::PointIndex;
use glam::Vec3;
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// A heap entry of Prim's algorithm: edge cost, then vertex indices as tie-breakers.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Edge {
    cost: f32,
    to: u32,
    from: u32,
}

impl Eq for Edge {}
impl PartialOrd for Edge {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Edge {
    fn cmp(&self, other: &Self) -> Ordering {
        self.cost
            .total_cmp(&other.cost)
            .then(self.to.cmp(&other.to))
            .then(self.from.cmp(&other.from))
    }
}

/// The symmetric k-nearest-neighbour graph ("Riemannian graph" of Hoppe et al.), adjacency
/// lists sorted by index.
pub fn knn_graph(points: &[Vec3], k: usize) -> Result<Vec<Vec<u32>>, String> {
    let index = PointIndex::build(points).map_err(|e| e.to_string())?;
    let mut adj: Vec<Vec<u32>> = vec![Vec::new(); points.len()];
    for (i, &p) in points.iter().enumerate() {
        for h in index.nearest_n(p, k + 1) {
            if h.index as usize != i {
                adj[i].push(h.index);
                adj[h.index as usize].push(i as u32);
            }
        }
    }
    for a in &mut adj {
        a.sort_unstable();
        a.dedup();
    }
    Ok(adj)
}

/// Flip `normals` so neighbours agree: per connected component, the point with the largest z
/// gets a normal with n_z ≥ 0, then orientation propagates along the minimum spanning tree of
/// the kNN graph with edge cost 1 − |n_i · n_j| (Prim's algorithm), flipping n_j when
/// n_i · n_j < 0 (Hoppe et al. 1992, §3.3). Returns which normals were flipped.
pub fn orient_normals(
    points: &[Vec3],
    normals: &mut [Vec3],
    k: usize,
) -> Result<Vec<bool>, String> {
    let n = points.len();
    let adj = knn_graph(points, k)?;
    let mut flipped = vec![false; n];
    let mut visited = vec![false; n];
    let mut by_height: Vec<u32> = (0..n as u32).collect();
    by_height.sort_by(|&a, &b| {
        points[b as usize]
            .z
            .total_cmp(&points[a as usize].z)
            .then(a.cmp(&b))
    });
    let mut heap: BinaryHeap<Reverse<Edge>> = BinaryHeap::new();
    let cost = |a: Vec3, b: Vec3| 1.0 - a.dot(b).abs();
    for &root in &by_height {
        let r = root as usize;
        if visited[r] {
            continue;
        }
        visited[r] = true;
        if normals[r].z < 0.0 {
            normals[r] = -normals[r];
            flipped[r] = !flipped[r];
        }
        for &j in &adj[r] {
            heap.push(Reverse(Edge {
                cost: cost(normals[r], normals[j as usize]),
                to: j,
                from: root,
            }));
        }
        while let Some(Reverse(e)) = heap.pop() {
            let (to, from) = (e.to as usize, e.from as usize);
            if visited[to] {
                continue;
            }
            visited[to] = true;
            if normals[to].dot(normals[from]) < 0.0 {
                normals[to] = -normals[to];
                flipped[to] = !flipped[to];
            }
            for &j in &adj[to] {
                if !visited[j as usize] {
                    heap.push(Reverse(Edge {
                        cost: cost(normals[to], normals[j as usize]),
                        to: j,
                        from: e.to,
                    }));
                }
            }
        }
    }
    Ok(flipped)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_normals_end_up_all_outward() {
        // Fibonacci sphere with normals randomly flipped; after propagation they are all outward
        // (the top point is forced to +z, and on a sphere outward is the consistent choice).
        let n = 400;
        let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
        let pts: Vec<Vec3> = (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
                let r = (1.0 - z * z).sqrt();
                let a = golden * i as f32;
                Vec3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect();
        let mut normals: Vec<Vec3> = pts
            .iter()
            .enumerate()
            .map(|(i, p)| if (i * 7919) % 3 == 0 { -*p } else { *p })
            .collect();
        let wrong = normals
            .iter()
            .zip(&pts)
            .filter(|(n, p)| n.dot(**p) < 0.0)
            .count();
        let flipped = orient_normals(&pts, &mut normals, 8).unwrap();
        assert!(normals.iter().zip(&pts).all(|(n, p)| n.dot(*p) > 0.0));
        assert_eq!(flipped.iter().filter(|f| **f).count(), wrong);
    }
}
