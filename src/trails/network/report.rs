//! The result of a network analysis: the summary numbers and the graph in world coordinates.

use glam::DVec3;
use serde::Serialize;

use super::angles::{branch_direction, junction_angles};
use super::graph::SkeletonGraph;
use super::grid::Grid;
use super::prune::VoxelCue;
use super::scale::{NetworkScale, Thresholds};
use super::simplify::{Measure, polyline_length, smooth};
use crate::geom::UnionFind;

/// A node of the analysed network.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NetworkNode {
    /// Position in world coordinates (metres).
    pub position: DVec3,
    /// Number of branch ends at the node (a loop counts twice); >= 3 is a junction.
    pub degree: usize,
    /// The cue (index into the cue list) the node sits on.
    pub cue: Option<usize>,
}

/// A branch of the analysed network.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NetworkBranch {
    /// Index of the start node.
    pub from: usize,
    /// Index of the end node.
    pub to: usize,
    /// Length along `polyline` (metres).
    pub length: f64,
    /// Simplified polyline from `from` to `to` (world coordinates, metres), both node
    /// positions included.
    pub polyline: Vec<DVec3>,
}

/// Nodes and branch polylines of the network (for OBJ and PNG writers).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct NetworkGraph {
    /// Nodes: junctions, ends and cue nodes.
    pub nodes: Vec<NetworkNode>,
    /// Branches between nodes.
    pub branches: Vec<NetworkBranch>,
}

/// What [`analyse`](super::analyse) measured. Serialises to the `network` object of
/// `summary.json`: `length`, `junctions`, `junction_angles_deg`, `cues_connected`,
/// `steiner_length`, `mst_length`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NetworkReport {
    /// Total branch length (metres), measured along the simplified polylines.
    pub length: f64,
    /// Number of junctions (nodes of degree >= 3).
    pub junctions: usize,
    /// Per junction (in node order), the angles (degrees) between its cyclically adjacent
    /// branches; for a degree-3 junction, its three pairwise angles.
    pub junction_angles_deg: Vec<Vec<f64>>,
    /// All cues lie in one connected component of the network (vacuously true without cues).
    pub cues_connected: bool,
    /// Steiner minimal tree length of the cue centres (metres; exact up to 4 cues, a heuristic
    /// above); `None` with fewer than 2 cues.
    pub steiner_length: Option<f64>,
    /// Minimum spanning tree length of the cue centres (metres); `None` with fewer than 2 cues.
    pub mst_length: Option<f64>,
    /// The network graph (not serialised into the summary).
    #[serde(skip)]
    pub graph: NetworkGraph,
    /// The field level the mask was cut at (field units; not serialised).
    #[serde(skip)]
    pub threshold: f32,
    /// The tube radius and cue spacing of the field (voxels; not serialised).
    #[serde(skip)]
    pub scale: NetworkScale,
    /// The spur length, junction merge distance and angle window used (voxels; not
    /// serialised).
    #[serde(skip)]
    pub thresholds: Thresholds,
}

/// The graph measurements of a cleaned skeleton graph, in world units.
pub struct Measured {
    pub graph: NetworkGraph,
    pub length: f64,
    pub junction_angles_deg: Vec<Vec<f64>>,
    pub cues_connected: bool,
}

/// The direction-fit window on a branch of points `pts` (from the junction outward), kept as
/// clear of the far end's node as of this one: it ends at most `window[0]` before the branch
/// does, where the blob of the node there (a junction or a cue) bends the skeleton as this
/// junction's does near it. A branch shorter than `2 window[0] + 1` voxels is all blob, and
/// its whole chain (about its chord) gives the direction.
fn clear_of_far_end(pts: &[DVec3], window: [f64; 2]) -> [f64; 2] {
    let length: f64 = pts.windows(2).map(|w| w[0].distance(w[1])).sum();
    let end = window[1].min(length - window[0]);
    if end >= window[0] + 1.0 {
        [window[0], end]
    } else {
        [0.0, length]
    }
}

/// Compact the cleaned graph (alive nodes with a branch), measure lengths (along
/// `measure`'s polylines), junction angles (branch directions fitted over `angle_window`,
/// voxels, ended clear of the branch's far node) and cue connectivity. `reach` is the cue
/// tolerance (voxels).
pub fn measure(
    g: &SkeletonGraph,
    grid: &Grid,
    cues: &[VoxelCue],
    reach: f64,
    measure: Measure,
    angle_window: [f64; 2],
) -> Measured {
    let deg = g.degrees();
    let mut index = vec![usize::MAX; g.nodes.len()];
    let mut graph = NetworkGraph::default();
    for (n, node) in g.nodes.iter().enumerate() {
        if node.alive && deg[n] > 0 {
            index[n] = graph.nodes.len();
            graph.nodes.push(NetworkNode {
                position: grid.to_world(node.pos),
                degree: deg[n],
                cue: node.cue,
            });
        }
    }
    let alive: Vec<_> = g.branches.iter().filter(|b| b.alive).collect();
    let mut length_vox = 0.0;
    for b in &alive {
        let simplified = measure.polyline(&b.pts);
        let len = polyline_length(&simplified);
        length_vox += len;
        graph.branches.push(NetworkBranch {
            from: index[b.a],
            to: index[b.b],
            length: len * grid.voxel_size,
            polyline: simplified.iter().map(|p| grid.to_world(*p)).collect(),
        });
    }

    let mut junction_angles_deg = Vec::new();
    for n in (0..g.nodes.len()).filter(|&n| index[n] != usize::MAX && deg[n] >= 3) {
        let mut dirs = Vec::new();
        for b in &alive {
            if b.a == n {
                let pts = smooth(&b.points_from(true), measure.smoothing);
                dirs.push(branch_direction(&pts, clear_of_far_end(&pts, angle_window)));
            }
            if b.b == n {
                let pts = smooth(&b.points_from(false), measure.smoothing);
                dirs.push(branch_direction(&pts, clear_of_far_end(&pts, angle_window)));
            }
        }
        junction_angles_deg.push(junction_angles(&dirs));
    }

    // Components of the network; a cue belongs to the components of its node, or failing
    // that of any node or branch point within its reach.
    let mut uf = UnionFind::new(g.nodes.len());
    for b in &alive {
        uf.union(b.a as u32, b.b as u32);
    }
    let mut cue_component = Vec::with_capacity(cues.len());
    for (c, cue) in cues.iter().enumerate() {
        let r = cue.radius + reach;
        let mut touching: Vec<usize> = (0..g.nodes.len())
            .filter(|&n| index[n] != usize::MAX)
            .filter(|&n| g.nodes[n].cue == Some(c) || g.nodes[n].pos.distance(cue.centre) <= r)
            .collect();
        for b in &alive {
            if b.pts.iter().any(|p| p.distance(cue.centre) <= r) {
                touching.push(b.a);
            }
        }
        for w in touching.windows(2) {
            uf.union(w[0] as u32, w[1] as u32);
        }
        cue_component.push(touching.first().copied());
    }
    let roots: Vec<Option<usize>> = cue_component
        .iter()
        .map(|c| c.map(|n| uf.find(n as u32) as usize))
        .collect();
    let cues_connected = roots.iter().all(|r| r.is_some() && *r == roots[0]);

    Measured {
        graph,
        length: length_vox * grid.voxel_size,
        junction_angles_deg,
        cues_connected,
    }
}
