//! Clean-up of the skeleton graph: join terminals to the cues they reach, attach cues that a
//! trail passes through without ending there, move junctions next to a cue onto it, merge
//! nearby junctions, drop cue-end forks and tiny loops, prune spurs, and dissolve degree-2
//! nodes; repeated until nothing changes.
//!
//! Cue attachment and junction snapping handle the degenerate Steiner trees, where a Steiner
//! point falls on a cue (an angle of 120 degrees or more at that cue, Gilbert & Pollak 1968):
//! the tree then runs *through* the cue, and a thick trail tube smooths the corner, so its
//! skeleton passes the cue a few voxels off, or forks into a short stub toward it.

use glam::DVec3;

use super::NetworkParams;
use super::graph::{Branch, Node, SkeletonGraph};
use super::scale::Thresholds;
use super::simplify::Measure;

/// A cue in voxel coordinates.
#[derive(Clone, Copy, Debug)]
pub struct VoxelCue {
    /// Centre (voxel coordinates).
    pub centre: DVec3,
    /// Radius (voxels).
    pub radius: f64,
}

/// Run every clean-up step until the graph stops changing. Distances in `params` are voxels.
/// `thresholds` are the spur length and junction merge distance in use (given or derived).
pub fn clean(
    graph: &mut SkeletonGraph,
    cues: &[VoxelCue],
    params: &NetworkParams,
    thresholds: &Thresholds,
) {
    let tol = params.measure();
    let mut cue_node: Vec<Option<usize>> = vec![None; cues.len()];
    let spur_length = if params.prune_free_ends && !cues.is_empty() {
        f64::INFINITY
    } else {
        thresholds.spur_length
    };
    // Each pass changes the graph or ends the loop; the cap only guards against a bug.
    for _ in 0..(4 * (graph.branches.len() + graph.nodes.len()) + 8) {
        let changed = join_terminals_to_cues(graph, cues, params.cue_tolerance, &mut cue_node)
            || attach_passed_cues(graph, cues, params.cue_snap, &mut cue_node)
            || snap_junctions_to_cues(graph, params.cue_snap, tol)
            || merge_close_junctions(graph, thresholds.junction_merge_distance, tol)
            || drop_redundant_branches(graph, thresholds.spur_length, tol)
            || prune_shortest_spur(graph, spur_length, tol)
            || dissolve_degree_two(graph);
        if !changed {
            return;
        }
    }
    tracing::warn!("network clean-up did not settle; the graph is left as it is");
}

/// A terminal node (degree 1, not on a cue) within cue radius + `tolerance` of a cue centre is
/// moved onto the cue, and all terminals reaching the same cue share one node there (the
/// nearest cue wins). The branch's points inside that reach are replaced by a straight segment
/// to the cue centre: inside a cue's blob the skeleton ends wherever thinning left it (it stops
/// short of a thick tube's end, or overshoots into the blob), which says nothing about the
/// network.
fn join_terminals_to_cues(
    graph: &mut SkeletonGraph,
    cues: &[VoxelCue],
    tolerance: f64,
    cue_node: &mut [Option<usize>],
) -> bool {
    let deg = graph.degrees();
    let mut changed = false;
    for (n, &d) in deg.iter().enumerate() {
        let node = &graph.nodes[n];
        if !node.alive || node.cue.is_some() || d != 1 {
            continue;
        }
        let reach = cues
            .iter()
            .enumerate()
            .map(|(c, cue)| (c, node.pos.distance(cue.centre), cue))
            .filter(|(_, d, cue)| *d <= cue.radius + tolerance)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let Some((c, _, cue)) = reach else { continue };
        let target = *cue_node[c].get_or_insert_with(|| {
            graph.nodes.push(Node {
                pos: cue.centre,
                members: Vec::new(),
                cue: Some(c),
                alive: true,
            });
            graph.nodes.len() - 1
        });
        let (centre, reach) = (cue.centre, cue.radius + tolerance);
        for b in graph.branches.iter_mut().filter(|b| b.alive) {
            if b.a == n {
                b.a = target;
                b.pts.reverse();
                trim_into(&mut b.pts, centre, reach);
                b.pts.reverse();
            } else if b.b == n {
                b.b = target;
                trim_into(&mut b.pts, centre, reach);
            }
        }
        graph.nodes[n].alive = false;
        changed = true;
    }
    changed
}

/// A cue that no node sits on yet, but that a branch passes within cue radius + `snap`
/// (voxels) of, is put on the network: the branch point nearest the cue is moved onto the cue
/// centre and becomes the cue's node (splitting the branch there, or taking over the node when
/// the nearest point is a branch end). One cue per call, in cue order.
fn attach_passed_cues(
    graph: &mut SkeletonGraph,
    cues: &[VoxelCue],
    snap: f64,
    cue_node: &mut [Option<usize>],
) -> bool {
    for (c, cue) in cues.iter().enumerate() {
        if cue_node[c].is_some() {
            continue;
        }
        let mut best: Option<(f64, usize, usize)> = None;
        for (i, b) in graph.branches.iter().enumerate().filter(|(_, b)| b.alive) {
            for (k, p) in b.pts.iter().enumerate() {
                let d = p.distance(cue.centre);
                if d <= cue.radius + snap && best.is_none_or(|(bd, _, _)| d < bd) {
                    best = Some((d, i, k));
                }
            }
        }
        let Some((_, i, k)) = best else { continue };
        let last = graph.branches[i].pts.len() - 1;
        let end = match k {
            0 => Some(graph.branches[i].a),
            k if k == last => Some(graph.branches[i].b),
            _ => None,
        };
        let node = match end {
            // The nearest point is another cue's node: leave this cue unattached.
            Some(n) if graph.nodes[n].cue.is_some() => continue,
            Some(n) => {
                let node = &mut graph.nodes[n];
                node.pos = cue.centre;
                node.members.clear();
                node.cue = Some(c);
                for b in graph.branches.iter_mut().filter(|b| b.alive) {
                    let last = b.pts.len() - 1;
                    if b.a == n {
                        b.pts[0] = cue.centre;
                    }
                    if b.b == n {
                        b.pts[last] = cue.centre;
                    }
                }
                n
            }
            None => {
                graph.nodes.push(Node {
                    pos: cue.centre,
                    members: Vec::new(),
                    cue: Some(c),
                    alive: true,
                });
                let m = graph.nodes.len() - 1;
                let b = &mut graph.branches[i];
                let mut tail = vec![cue.centre];
                tail.extend_from_slice(&b.pts[k + 1..]);
                b.pts.truncate(k);
                b.pts.push(cue.centre);
                let second = Branch {
                    a: m,
                    b: b.b,
                    pts: tail,
                    alive: true,
                };
                b.b = m;
                graph.branches.push(second);
                m
            }
        };
        cue_node[c] = Some(node);
        return true;
    }
    false
}

/// Move the junction at the end of the shortest branch shorter than `snap` (voxels) that joins
/// a junction to a cue node onto the cue: the junction's other branches then end at the cue.
/// A trail through a cue at an angle of 120 degrees or more forks into a short stub toward the
/// cue; after the move the cue lies on the through path, as in the Steiner tree.
fn snap_junctions_to_cues(graph: &mut SkeletonGraph, snap: f64, tol: Measure) -> bool {
    let deg = graph.degrees();
    let shortest = graph
        .branches
        .iter()
        .enumerate()
        .filter(|(_, b)| b.alive && b.a != b.b)
        .filter_map(|(i, b)| {
            let (cue, junction) = if graph.nodes[b.a].cue.is_some() {
                (b.a, b.b)
            } else {
                (b.b, b.a)
            };
            (graph.nodes[cue].cue.is_some() && is_junction(graph, &deg, junction))
                .then(|| (i, cue, junction, b.length(tol)))
        })
        .filter(|&(_, _, _, len)| len < snap)
        .min_by(|a, b| a.3.total_cmp(&b.3));
    let Some((i, cue, gone, _)) = shortest else {
        return false;
    };
    graph.branches[i].alive = false;
    graph.nodes[gone].alive = false;
    let pos = graph.nodes[cue].pos;
    for b in graph.branches.iter_mut().filter(|b| b.alive) {
        let last = b.pts.len() - 1;
        if b.a == gone {
            b.a = cue;
            b.pts[0] = pos;
        }
        if b.b == gone {
            b.b = cue;
            b.pts[last] = pos;
        }
    }
    true
}

/// Drop the trailing points of `pts` within `reach` of `centre` (keeping the first point),
/// then end the polyline at `centre`.
fn trim_into(pts: &mut Vec<DVec3>, centre: DVec3, reach: f64) {
    while pts.len() > 1 && pts.last().is_some_and(|p| p.distance(centre) <= reach) {
        pts.pop();
    }
    pts.push(centre);
}

fn is_junction(graph: &SkeletonGraph, deg: &[usize], n: usize) -> bool {
    graph.nodes[n].cue.is_none() && deg[n] >= 3
}

/// Merge the two ends of the shortest branch shorter than `distance` (voxels) that joins two
/// distinct junctions: one node at the centroid of both junctions' voxels.
fn merge_close_junctions(graph: &mut SkeletonGraph, distance: f64, tol: Measure) -> bool {
    let deg = graph.degrees();
    let shortest = graph
        .branches
        .iter()
        .enumerate()
        .filter(|(_, b)| b.alive && b.a != b.b)
        .filter(|(_, b)| is_junction(graph, &deg, b.a) && is_junction(graph, &deg, b.b))
        .map(|(i, b)| (i, b.length(tol)))
        .filter(|&(_, len)| len < distance)
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let Some((i, _)) = shortest else { return false };
    let (keep, gone) = (graph.branches[i].a, graph.branches[i].b);
    graph.branches[i].alive = false;
    let moved = std::mem::take(&mut graph.nodes[gone].members);
    graph.nodes[gone].alive = false;
    let node = &mut graph.nodes[keep];
    node.members.extend(moved);
    node.pos = node.members.iter().sum::<DVec3>() / node.members.len() as f64;
    let pos = node.pos;
    for b in graph.branches.iter_mut().filter(|b| b.alive) {
        let last = b.pts.len() - 1;
        if b.a == keep || b.a == gone {
            b.a = keep;
            b.pts[0] = pos;
        }
        if b.b == keep || b.b == gone {
            b.b = keep;
            b.pts[last] = pos;
        }
    }
    true
}

/// Drop branches that add no connection: loops (both ends on one node) shorter than
/// `spur_length`, and all but the shortest of parallel branches between a node and a cue node
/// (the fork a thick tube's skeleton makes where it ends in a cue).
fn drop_redundant_branches(graph: &mut SkeletonGraph, spur_length: f64, tol: Measure) -> bool {
    let mut changed = false;
    for i in 0..graph.branches.len() {
        let b = &graph.branches[i];
        if b.alive && b.a == b.b && b.length(tol) < spur_length {
            graph.branches[i].alive = false;
            changed = true;
        }
    }
    let alive: Vec<usize> = (0..graph.branches.len())
        .filter(|&i| graph.branches[i].alive)
        .collect();
    let key = |b: &Branch| (b.a.min(b.b), b.a.max(b.b));
    for (x, &i) in alive.iter().enumerate() {
        for &j in &alive[x + 1..] {
            let (bi, bj) = (&graph.branches[i], &graph.branches[j]);
            if !bi.alive || !bj.alive || key(bi) != key(bj) {
                continue;
            }
            let (a, b) = key(bi);
            if graph.nodes[a].cue.is_none() && graph.nodes[b].cue.is_none() {
                continue;
            }
            let longer = if bj.length(tol) < bi.length(tol) {
                i
            } else {
                j
            };
            graph.branches[longer].alive = false;
            changed = true;
        }
    }
    changed
}

/// Remove the shortest spur: a branch shorter than `spur_length` (voxels) with a degree-1 end
/// that is on no cue. Its other end is removed too if that leaves it with no branch.
fn prune_shortest_spur(graph: &mut SkeletonGraph, spur_length: f64, tol: Measure) -> bool {
    let deg = graph.degrees();
    let free_end = |n: usize| deg[n] == 1 && graph.nodes[n].cue.is_none();
    let shortest = graph
        .branches
        .iter()
        .enumerate()
        .filter(|(_, b)| b.alive && b.a != b.b && (free_end(b.a) || free_end(b.b)))
        .map(|(i, b)| (i, b.length(tol)))
        .filter(|&(_, len)| len < spur_length)
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let Some((i, _)) = shortest else { return false };
    let (a, b) = (graph.branches[i].a, graph.branches[i].b);
    graph.branches[i].alive = false;
    for n in [a, b] {
        if deg[n] == 1 && graph.nodes[n].cue.is_none() {
            graph.nodes[n].alive = false;
        }
    }
    true
}

/// Replace every non-cue node with exactly two branch ends (from two different branches) by
/// the concatenation of those branches.
fn dissolve_degree_two(graph: &mut SkeletonGraph) -> bool {
    let mut changed = false;
    for n in 0..graph.nodes.len() {
        if !graph.nodes[n].alive || graph.nodes[n].cue.is_some() {
            continue;
        }
        let ends: Vec<usize> = (0..graph.branches.len())
            .filter(|&i| {
                let b = &graph.branches[i];
                b.alive && (b.a == n || b.b == n)
            })
            .collect();
        let count: usize = ends
            .iter()
            .map(|&i| (graph.branches[i].a == n) as usize + (graph.branches[i].b == n) as usize)
            .sum();
        if count == 0 {
            graph.nodes[n].alive = false;
            continue;
        }
        if count != 2 || ends.len() != 2 {
            continue;
        }
        let (first, second) = (&graph.branches[ends[0]], &graph.branches[ends[1]]);
        // First runs into n, second runs out of n.
        let mut pts = first.points_from(first.b == n);
        let start = if first.a == n { first.b } else { first.a };
        let end = if second.a == n { second.b } else { second.a };
        pts.extend(second.points_from(second.a == n).into_iter().skip(1));
        graph.branches[ends[0]] = Branch {
            a: start,
            b: end,
            pts,
            alive: true,
        };
        graph.branches[ends[1]].alive = false;
        graph.nodes[n].alive = false;
        changed = true;
    }
    changed
}
