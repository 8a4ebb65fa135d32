//! Ball pivoting surface reconstruction (Bernardini, Mittleman, Rushmeier, Silva, Taubin,
//! "The Ball-Pivoting Algorithm for Surface Reconstruction", IEEE TVCG 5(4), 1999).
//!
//! What one run does:
//! 1. Index the points in a uniform grid of cell side r_0 ([`grid::Grid`], the paper's
//!    voxel grid): a pivot scans only the cells near its edge, in a fixed order.
//! 2. For each radius r_0 < r_1 < ...: re-activate every boundary edge whose triangle admits an
//!    empty ball of the new radius (true radius query), then repeat { pivot active edges until
//!    none is left; find a new seed triangle among orphan points } until no seed is found.
//!    Unlike Open3D, seeds are searched on every pass, so islands missed by a small radius
//!    are picked up by a larger one.
//! 3. Pivot (see [`pivot::pivot`]): the first point the rotating ball hits becomes triangle
//!    (i, k, j) if k is an orphan or on the front, the new triangle agrees with the normals, and
//!    neither new edge already exists with the same direction (this keeps the output
//!    edge-manifold and consistently oriented); otherwise the edge becomes boundary.
//!
//! Front edges are taken from the active stack in batches of up to [`PIVOT_BATCH`], no two of
//! them neighbours on the front (a join can only glue away its neighbours, see
//! [`front::Front::pop_active_batch`]); their pivots (a pure function of the edge, the radius
//! and the points) are computed in parallel and committed one by one in stack order, skipping
//! edges an earlier commit of the batch changed; the commits start as soon as the first pivots
//! are ready, beside the others. Batches and commit order do not depend on the thread count,
//! so neither does the output.

pub mod ball;
pub mod front;
pub mod grid;
pub mod out_edges;
pub mod pivot;
pub mod seed;

use super::{MeshError, TriMesh};
use ball::{EMPTY_TOL, ball_centre};
use front::Front;
use glam::DVec3;
use grid::Grid;
use out_edges::OutEdges;

/// Front edges pivoted in parallel per batch (fixed, so results do not depend on threads).
pub const PIVOT_BATCH: usize = 256;

/// Consecutive batch edges a thread claims at a time: their hit slots share cache lines, so
/// one thread writes them all, and the shared claim counter moves a quarter as often (a
/// claim per edge bounced both between the cores on every pivot).
const CLAIM: usize = 4;

/// Counts from one ball pivoting run.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct PivotStats {
    /// Radii used, in order.
    pub radii: Vec<f64>,
    /// Seed triangles found.
    pub seeds: usize,
    /// Triangles made by pivoting (seeds excluded).
    pub pivots: usize,
    /// Boundary edges re-activated by larger radii.
    pub reactivated: usize,
    /// Front edges left as boundary at the end.
    pub boundary_edges: usize,
    /// Points no triangle uses.
    pub orphans: usize,
}

/// Reconstruct a triangle mesh from oriented points with the given increasing radii (model
/// units). The mesh keeps every input point as a vertex (unused points stay unreferenced).
pub fn ball_pivot(
    points: &[DVec3],
    normals: &[DVec3],
    radii: &[f64],
) -> Result<(TriMesh, PivotStats), MeshError> {
    if points.len() < 3 {
        return Err(MeshError::TooFewPoints {
            found: points.len(),
            needed: 3,
        });
    }
    if normals.len() != points.len() {
        return Err(MeshError::Normals(format!(
            "ball pivoting needs one normal per point ({} normals for {} points)",
            normals.len(),
            points.len()
        )));
    }
    if radii.is_empty() || radii.iter().any(|r| !(r.is_finite() && *r > 0.0)) {
        return Err(MeshError::Parameter {
            name: "radii",
            message: format!("must be positive and finite, got {radii:?}"),
        });
    }
    if radii.windows(2).any(|w| w[1] <= w[0]) {
        return Err(MeshError::Parameter {
            name: "radii",
            message: format!("must increase, got {radii:?}"),
        });
    }
    let t0 = std::time::Instant::now();
    let grid = Grid::new(points, radii[0]);
    tracing::debug!("grid in {:.3} s", t0.elapsed().as_secs_f64());
    let mut run = Pivoter {
        points,
        normals,
        grid: &grid,
        scratch: Vec::new(),
        used: vec![false; points.len()],
        out: OutEdges::new(points.len()),
        triangles: Vec::with_capacity(2 * points.len()),
        front: Front::new(points.len()),
        stats: PivotStats {
            radii: radii.to_vec(),
            ..PivotStats::default()
        },
    };
    // On a pool thread, each batch's pivots are split from that thread by work stealing; from
    // an outside thread every batch (about 2 000 on 200 000 points) would be handed to the pool
    // and back, a sleep and a wake-up each time.
    rayon::scope(|_| run.passes(radii));
    tracing::debug!(
        "pivoting done at {:.3} s (cpu {:.2} s)",
        t0.elapsed().as_secs_f64(),
        super::stage::cpu_seconds()
    );
    debug_assert!(run.front.check().is_ok(), "{:?}", run.front.check());
    run.stats.boundary_edges = run.front.boundary_edges().len();
    run.stats.orphans = run.used.iter().filter(|u| !**u).count();
    if run.triangles.is_empty() {
        return Err(MeshError::Empty {
            radii: radii.to_vec(),
        });
    }
    let mesh = TriMesh {
        positions: points.to_vec(),
        triangles: run.triangles,
    };
    Ok((mesh, run.stats))
}

/// State of one run.
struct Pivoter<'a> {
    points: &'a [DVec3],
    normals: &'a [DVec3],
    grid: &'a Grid,
    /// Reused neighbour list for seeds and re-activation.
    scratch: Vec<u32>,
    /// Vertex used by a triangle.
    used: Vec<bool>,
    /// Directed mesh edges leaving each vertex (v -> w for every triangle side).
    out: OutEdges,
    triangles: Vec<[u32; 3]>,
    front: Front,
    stats: PivotStats,
}

impl Pivoter<'_> {
    /// For each radius: re-activate (after the first), then pivot and seed until no seed is left.
    fn passes(&mut self, radii: &[f64]) {
        let mut batch = Vec::with_capacity(PIVOT_BATCH);
        for (pass, &r) in radii.iter().enumerate() {
            if pass > 0 {
                self.reactivate(r);
            }
            let mut cursor = 0;
            loop {
                loop {
                    self.front.pop_active_batch(PIVOT_BATCH, &mut batch);
                    if batch.is_empty() {
                        break;
                    }
                    self.pivot_batch(&batch, r);
                }
                match self.next_seed(r, &mut cursor) {
                    Some((tri, centre)) => self.add_seed(tri, centre),
                    None => break,
                }
            }
        }
    }

    fn has_edge(&self, a: u32, b: u32) -> bool {
        self.out.contains(a, b)
    }

    fn add_triangle(&mut self, t: [u32; 3]) {
        for k in 0..3 {
            self.out.insert(t[k], t[(k + 1) % 3]);
            self.used[t[k] as usize] = true;
        }
        self.triangles.push(t);
    }

    fn add_seed(&mut self, tri: [u32; 3], centre: DVec3) {
        self.add_triangle(tri);
        self.front.seed(tri, centre);
        self.stats.seeds += 1;
    }

    /// Pivot a batch of front edges (snapshots taken when popped) with radius `r` and commit
    /// the hits in batch order. An edge whose slot no longer holds the same active edge (glued
    /// away, or freed and reused, by an earlier commit) is skipped; a reused slot was pushed
    /// onto the active stack again.
    ///
    /// The hits are claimed in batch order, [`CLAIM`] at a time, from a shared counter by this
    /// thread and by one helper task per other pool thread; this thread commits hit `i` as soon
    /// as it is ready and computes hits itself only while hit `i` is not. The commits (serial,
    /// about a fifth of the pivoting work) thus overlap the pivots of the same batch instead of
    /// following them with the other threads idle. A hit is a pure function of its snapshot,
    /// the radius and the points, and the commits run in batch order, so nothing depends on
    /// which thread computed what.
    fn pivot_batch(&mut self, batch: &[(front::EdgeId, front::FrontEdge)], r: f64) {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let (points, grid) = (self.points, self.grid);
        let hits: Vec<pivot::HitSlot> = batch.iter().map(|_| pivot::HitSlot::default()).collect();
        let next = AtomicUsize::new(0);
        // claim the next CLAIM unclaimed edges and compute their hits; false once all are
        // claimed
        let compute_next = || {
            let first = CLAIM * next.fetch_add(1, Ordering::Relaxed);
            if first >= batch.len() {
                return false;
            }
            for (i, (_, edge)) in batch.iter().enumerate().skip(first).take(CLAIM) {
                let hit = pivot::pivot(
                    points[edge.a as usize],
                    points[edge.b as usize],
                    edge.centre,
                    r,
                    [edge.a, edge.b, edge.opp],
                    grid,
                );
                hits[i].set(hit);
            }
            true
        };
        rayon::scope(|s| {
            for _ in 1..rayon::current_num_threads().min(batch.len().div_ceil(CLAIM)) {
                s.spawn(|_| while compute_next() {});
            }
            for (&(e, snap), hit) in batch.iter().zip(&hits) {
                let mut spins = 0u32;
                let hit = loop {
                    if let Some(h) = hit.get() {
                        break h;
                    }
                    // another thread holds this edge: help with later ones, else wait for it
                    if !compute_next() {
                        spins += 1;
                        if spins < 1 << 10 {
                            std::hint::spin_loop();
                        } else {
                            std::thread::yield_now();
                        }
                    }
                };
                let now = self.front.get(e);
                if now.status != front::EdgeStatus::Active
                    || (now.a, now.b, now.opp) != (snap.a, snap.b, snap.opp)
                    || now.centre != snap.centre
                {
                    continue;
                }
                self.commit(e, hit);
            }
        });
    }

    /// Commit the pivot `hit` of active front edge `e`: join (and glue) or mark boundary.
    fn commit(&mut self, e: front::EdgeId, hit: Option<pivot::Hit>) {
        let edge = *self.front.get(e);
        let (i, j) = (edge.a, edge.b);
        let Some(hit) = hit else {
            self.front.set_boundary(e);
            return;
        };
        let k = hit.vertex;
        let inner = self.used[k as usize] && !self.front.on_front(k);
        if inner
            || self.has_edge(i, k)
            || self.has_edge(k, j)
            || !self.compatible(i, k, j, hit.centre)
        {
            self.front.set_boundary(e);
            return;
        }
        self.add_triangle([i, k, j]);
        self.front.join(e, k, hit.centre);
        self.stats.pivots += 1;
    }

    /// Triangle (a, b, c) agrees with its vertex normals and its ball lies on its outer side.
    fn compatible(&self, a: u32, b: u32, c: u32, centre: DVec3) -> bool {
        let (pa, pb, pc) = (
            self.points[a as usize],
            self.points[b as usize],
            self.points[c as usize],
        );
        let n = (pb - pa).cross(pc - pa);
        [a, b, c]
            .iter()
            .all(|&v| n.dot(self.normals[v as usize]) >= 0.0)
            && n.dot(centre - pa) > 0.0
    }

    /// Next orphan point (from `cursor`, in index order) that admits a seed triangle.
    fn next_seed(&mut self, r: f64, cursor: &mut usize) -> Option<([u32; 3], DVec3)> {
        while *cursor < self.points.len() {
            let v = *cursor as u32;
            *cursor += 1;
            if self.used[v as usize] {
                continue;
            }
            let mut near = std::mem::take(&mut self.scratch);
            self.grid
                .within_into(self.points[v as usize], 2.0 * r, &mut near);
            near.retain(|&x| x != v);
            let found = seed::find_seed(v, r, &near, self.points, self.normals, &self.used);
            self.scratch = near;
            if let Some(s) = found {
                return Some(s);
            }
        }
        None
    }

    /// Re-activate boundary edges whose triangle admits an empty ball of radius `r`.
    fn reactivate(&mut self, r: f64) {
        for e in self.front.boundary_edges() {
            let edge = *self.front.get(e);
            let [pa, pb, po] = [edge.a, edge.b, edge.opp].map(|v| self.points[v as usize]);
            let Some(c) = ball_centre(pa, pb, po, r) else {
                continue;
            };
            let mut empty = true;
            self.grid
                .for_each_within(c, r * (1.0 - EMPTY_TOL).sqrt(), |x| {
                    empty &= x == edge.a || x == edge.b || x == edge.opp;
                });
            if empty {
                self.front.reactivate(e, c);
                self.stats.reactivated += 1;
            }
        }
    }
}
