//! The skeleton graph: nodes are skeleton voxels whose 26-neighbour count is not 2 (adjacent
//! junction voxels clustered into one node at their centroid), branches are the voxel chains
//! between them. Positions are in voxel coordinates (see [`grid`](super::grid)).

use glam::DVec3;

use super::grid::{Grid, OFFSETS26};
use super::simplify::Measure;

/// A graph node.
#[derive(Clone, Debug)]
pub struct Node {
    /// Position (voxel coordinates): the centroid of `members`, or the cue centre.
    pub pos: DVec3,
    /// Centres of the skeleton voxels this node stands for (empty for a cue node).
    pub members: Vec<DVec3>,
    /// The cue this node sits on.
    pub cue: Option<usize>,
    /// False once merged or pruned away.
    pub alive: bool,
}

/// A branch: a polyline from node `a` to node `b`, both node positions included.
#[derive(Clone, Debug)]
pub struct Branch {
    pub a: usize,
    pub b: usize,
    pub pts: Vec<DVec3>,
    pub alive: bool,
}

impl Branch {
    /// Length (voxels) along the measured (smoothed, simplified) polyline.
    pub fn length(&self, measure: Measure) -> f64 {
        measure.length(&self.pts)
    }

    /// The points ordered from end `a` (`at_a`) or end `b` outward.
    pub fn points_from(&self, at_a: bool) -> Vec<DVec3> {
        let mut p = self.pts.clone();
        if !at_a {
            p.reverse();
        }
        p
    }
}

/// Nodes and branches of a skeleton.
#[derive(Clone, Debug, Default)]
pub struct SkeletonGraph {
    pub nodes: Vec<Node>,
    pub branches: Vec<Branch>,
}

/// Walks chains of degree-2 skeleton voxels between nodes.
struct ChainTracer<'a> {
    neighbours: &'a [Vec<usize>],
    centres: &'a [DVec3],
    visited: Vec<bool>,
}

impl ChainTracer<'_> {
    /// Follow the chain that leaves node voxel `start` through voxel `first` and add it as a
    /// branch (unless it closes on itself without reaching a node).
    fn trace(&mut self, graph: &mut SkeletonGraph, node_of: &[usize], start: usize, first: usize) {
        let from = node_of[start];
        let mut pts = vec![graph.nodes[from].pos];
        let (mut prev, mut cur) = (start, first);
        loop {
            if node_of[cur] != usize::MAX {
                pts.push(graph.nodes[node_of[cur]].pos);
                graph.branches.push(Branch {
                    a: from,
                    b: node_of[cur],
                    pts,
                    alive: true,
                });
                return;
            }
            self.visited[cur] = true;
            pts.push(self.centres[cur]);
            match self.neighbours[cur].iter().copied().find(|&m| m != prev) {
                Some(n) if !(self.visited[n] && node_of[n] == usize::MAX) => {
                    prev = cur;
                    cur = n;
                }
                _ => return,
            }
        }
    }
}

impl SkeletonGraph {
    /// Build the graph of a one-voxel-wide skeleton mask.
    pub fn from_skeleton(skeleton: &[bool], grid: &Grid) -> Self {
        let voxels: Vec<usize> = (0..skeleton.len()).filter(|&i| skeleton[i]).collect();
        let mut id = vec![u32::MAX; skeleton.len()];
        for (k, &i) in voxels.iter().enumerate() {
            id[i] = k as u32;
        }
        let neighbours: Vec<Vec<usize>> = voxels
            .iter()
            .map(|&i| {
                let c = grid.coords(i);
                OFFSETS26
                    .iter()
                    .filter_map(|&o| grid.neighbour(c, o))
                    .filter(|&j| skeleton[j])
                    .map(|j| id[j] as usize)
                    .collect()
            })
            .collect();
        let centre = |k: usize| Grid::centre(grid.coords(voxels[k]));
        let is_node = |k: usize| neighbours[k].len() != 2;

        // Cluster 26-adjacent junction voxels (degree >= 3) into one node each.
        let mut uf = crate::geom::UnionFind::new(voxels.len());
        for k in 0..voxels.len() {
            if neighbours[k].len() >= 3 {
                for &m in &neighbours[k] {
                    if neighbours[m].len() >= 3 {
                        uf.union(k as u32, m as u32);
                    }
                }
            }
        }
        let mut graph = SkeletonGraph::default();
        let mut node_of = vec![usize::MAX; voxels.len()];
        for k in 0..voxels.len() {
            if !is_node(k) || neighbours[k].is_empty() {
                continue; // degree 0: an isolated voxel carries no branch
            }
            let root = uf.find(k as u32) as usize;
            if node_of[root] == usize::MAX {
                node_of[root] = graph.nodes.len();
                graph.nodes.push(Node {
                    pos: DVec3::ZERO,
                    members: Vec::new(),
                    cue: None,
                    alive: true,
                });
            }
            node_of[k] = node_of[root];
            graph.nodes[node_of[k]].members.push(centre(k));
        }
        for node in &mut graph.nodes {
            node.pos = node.members.iter().sum::<DVec3>() / node.members.len() as f64;
        }

        let centres: Vec<DVec3> = (0..voxels.len()).map(centre).collect();
        let mut chains = ChainTracer {
            neighbours: &neighbours,
            centres: &centres,
            visited: vec![false; voxels.len()],
        };
        let mut direct = Vec::new();
        for k in 0..voxels.len() {
            if node_of[k] == usize::MAX {
                continue;
            }
            for &m in &neighbours[k] {
                if node_of[m] != usize::MAX {
                    if node_of[m] != node_of[k] {
                        let pair = (node_of[k].min(node_of[m]), node_of[k].max(node_of[m]));
                        direct.push(pair);
                    }
                } else if !chains.visited[m] {
                    chains.trace(&mut graph, &node_of, k, m);
                }
            }
        }
        // Node-to-node adjacency without a chain between: one short branch per node pair.
        direct.sort_unstable();
        direct.dedup();
        for (a, b) in direct {
            graph.branches.push(Branch {
                a,
                b,
                pts: vec![graph.nodes[a].pos, graph.nodes[b].pos],
                alive: true,
            });
        }
        // Closed loops of degree-2 voxels: make their first voxel a node.
        for k in 0..voxels.len() {
            if chains.visited[k] || is_node(k) {
                continue;
            }
            node_of[k] = graph.nodes.len();
            graph.nodes.push(Node {
                pos: centre(k),
                members: vec![centre(k)],
                cue: None,
                alive: true,
            });
            chains.visited[k] = true;
            let first = neighbours[k][0];
            chains.trace(&mut graph, &node_of, k, first);
        }
        graph
    }

    /// Number of alive branch ends at each node (a loop counts twice).
    pub fn degrees(&self) -> Vec<usize> {
        let mut d = vec![0; self.nodes.len()];
        for b in self.branches.iter().filter(|b| b.alive) {
            d[b.a] += 1;
            d[b.b] += 1;
        }
        d
    }
}
