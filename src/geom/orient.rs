//! Consistent normal orientation over a point cloud (Hoppe, DeRose, Duchamp, McDonald &
//! Stuetzle, "Surface reconstruction from unorganized points", SIGGRAPH 1992, §3.3).
//!
//! The symmetric k-nearest-neighbour graph (their "Riemannian graph") gets edge costs
//! 1 − |n_i · n_j|; orientation propagates along its minimum spanning tree (Prim's algorithm),
//! flipping n_j when n_i · n_j < 0, so it crosses nearly parallel neighbours first. Each
//! connected component is rooted at its highest point (largest z, ties by index), whose normal
//! is made to point up (n_z ≥ 0): the top of a closed surface faces outward.

use super::point_index::Hit;
use glam::DVec3;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The symmetric neighbour graph in compressed rows: the neighbours of `i` are
/// `targets[start[i]..start[i + 1]]`, sorted by index, without `i` itself.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct NeighbourGraph {
    /// Row starts, `n + 1` entries.
    pub start: Vec<usize>,
    /// Neighbour indices.
    pub targets: Vec<u32>,
}

impl NeighbourGraph {
    /// Neighbours of point `i`, sorted by index.
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.targets[self.start[i]..self.start[i + 1]]
    }
}

/// The symmetric graph of the first `k` hits of each point's neighbour list (`knn[i]`, as
/// [`PointIndex::all_nearest`](super::PointIndex::all_nearest) gives it): i and j are joined when
/// either lists the other (Hoppe et al. 1992, §3.3).
pub fn riemannian_graph<F>(knn: &[Vec<Hit<F>>], k: usize) -> NeighbourGraph {
    let n = knn.len();
    let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(2 * n * k);
    for (i, list) in knn.iter().enumerate() {
        for h in &list[..list.len().min(k)] {
            if h.index as usize != i {
                pairs.push((i as u32, h.index));
                pairs.push((h.index, i as u32));
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    let mut start = vec![0usize; n + 1];
    for &(a, _) in &pairs {
        start[a as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    NeighbourGraph {
        start,
        targets: pairs.into_iter().map(|(_, b)| b).collect(),
    }
}

/// Flip `normals` in place so neighbours agree, by minimum-spanning-tree propagation over the
/// graph of the first `k` neighbours of each point (Hoppe et al. 1992, §3.3; see the module
/// docs). Returns which normals were flipped.
pub fn orient_normals<F>(
    points: &[DVec3],
    normals: &mut [DVec3],
    knn: &[Vec<Hit<F>>],
    k: usize,
) -> Vec<bool> {
    let n = points.len();
    let graph = riemannian_graph(knn, k);
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.sort_unstable_by(|&a, &b| {
        points[b as usize]
            .z
            .total_cmp(&points[a as usize].z)
            .then(a.cmp(&b))
    });
    let mut done = vec![false; n];
    let mut flipped = vec![false; n];
    // Heap entries: (edge cost as ordered bits, vertex reached, vertex it is reached from).
    let mut heap: BinaryHeap<Reverse<(u64, u32, u32)>> = BinaryHeap::new();
    let push = |heap: &mut BinaryHeap<_>, normals: &[DVec3], done: &[bool], i: u32| {
        for &j in graph.neighbours(i as usize) {
            if !done[j as usize] {
                let w = 1.0 - normals[i as usize].dot(normals[j as usize]).abs();
                heap.push(Reverse((w.max(0.0).to_bits(), j, i)));
            }
        }
    };
    for &root in &order {
        let r = root as usize;
        if done[r] {
            continue;
        }
        done[r] = true;
        if normals[r].z < 0.0 {
            normals[r] = -normals[r];
            flipped[r] = true;
        }
        push(&mut heap, normals, &done, root);
        while let Some(Reverse((_, j, parent))) = heap.pop() {
            let j = j as usize;
            if done[j] {
                continue;
            }
            done[j] = true;
            if normals[j].dot(normals[parent as usize]) < 0.0 {
                normals[j] = -normals[j];
                flipped[j] = true;
            }
            push(&mut heap, normals, &done, j as u32);
        }
    }
    flipped
}
