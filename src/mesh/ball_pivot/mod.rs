//! Ball pivoting surface reconstruction (Bernardini, Mittleman, Rushmeier, Silva, Taubin,
//! "The Ball-Pivoting Algorithm for Surface Reconstruction", IEEE TVCG 5(4), 1999).
//!
//! What one run does:
//! 1. Index the points (kiddo k-d tree) and collect, in parallel and in point order, every
//!    point's neighbours within 2 r of the first radius (the only points a ball of radius r
//!    touching that point can touch or contain).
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
//! The sweep is sequential in a fixed order, so the output does not depend on thread count.

pub mod ball;
pub mod front;
pub mod pivot;
pub mod seed;

use super::spatial::{Neighbours, PointIndex};
use super::{MeshError, TriMesh};
use ball::{EMPTY_TOL, ball_centre};
use front::Front;
use glam::DVec3;
use std::borrow::Cow;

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
    let index = PointIndex::new(points);
    let pre_radius = 2.0 * radii[0];
    let pre = index.all_within(points, pre_radius);
    tracing::debug!(
        "neighbour lists: {} entries in {:.3} s (cpu {:.2} s)",
        pre.items.len(),
        t0.elapsed().as_secs_f64(),
        super::stage::cpu_seconds()
    );
    let mut run = Pivoter {
        points,
        normals,
        index: &index,
        pre,
        pre_radius,
        used: vec![false; points.len()],
        out: vec![Vec::new(); points.len()],
        triangles: Vec::with_capacity(2 * points.len()),
        front: Front::new(points.len()),
        stats: PivotStats {
            radii: radii.to_vec(),
            ..PivotStats::default()
        },
    };
    for (pass, &r) in radii.iter().enumerate() {
        if pass > 0 {
            run.reactivate(r);
        }
        let mut cursor = 0;
        loop {
            while let Some(e) = run.front.pop_active() {
                run.pivot_edge(e, r);
            }
            match run.next_seed(r, &mut cursor) {
                Some((tri, centre)) => run.add_seed(tri, centre),
                None => break,
            }
        }
    }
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
    index: &'a PointIndex,
    pre: Neighbours,
    pre_radius: f64,
    /// Vertex used by a triangle.
    used: Vec<bool>,
    /// Directed mesh edges leaving each vertex (v -> w for every triangle side).
    out: Vec<Vec<u32>>,
    triangles: Vec<[u32; 3]>,
    front: Front,
    stats: PivotStats,
}

impl Pivoter<'_> {
    /// Points within `radius` of point `i` (i excluded): the precomputed list if it covers
    /// the radius, a fresh radius query otherwise.
    fn near(&self, i: u32, radius: f64) -> Cow<'_, [u32]> {
        if radius <= self.pre_radius {
            Cow::Borrowed(self.pre.of(i as usize))
        } else {
            let mut v = self.index.within(self.points[i as usize], radius);
            v.retain(|&x| x != i);
            Cow::Owned(v)
        }
    }

    fn has_edge(&self, a: u32, b: u32) -> bool {
        self.out[a as usize].contains(&b)
    }

    fn add_triangle(&mut self, t: [u32; 3]) {
        for k in 0..3 {
            self.out[t[k] as usize].push(t[(k + 1) % 3]);
            self.used[t[k] as usize] = true;
        }
        self.triangles.push(t);
    }

    fn add_seed(&mut self, tri: [u32; 3], centre: DVec3) {
        self.add_triangle(tri);
        self.front.seed(tri, centre);
        self.stats.seeds += 1;
    }

    /// Pivot front edge `e` with radius `r`: join (and glue) or mark boundary.
    fn pivot_edge(&mut self, e: front::EdgeId, r: f64) {
        let edge = *self.front.get(e);
        let (i, j) = (edge.a, edge.b);
        let near = self.near(i, 2.0 * r);
        let hit = pivot::pivot(
            self.points[i as usize],
            self.points[j as usize],
            edge.centre,
            r,
            [i, j, edge.opp],
            &near,
            self.points,
        );
        drop(near);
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
    fn next_seed(&self, r: f64, cursor: &mut usize) -> Option<([u32; 3], DVec3)> {
        while *cursor < self.points.len() {
            let v = *cursor as u32;
            *cursor += 1;
            if self.used[v as usize] {
                continue;
            }
            let near = self.near(v, 2.0 * r);
            if let Some(s) = seed::find_seed(v, r, &near, self.points, self.normals, &self.used) {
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
            let inside = self.index.within(c, r * (1.0 - EMPTY_TOL).sqrt());
            if inside
                .iter()
                .all(|&x| x == edge.a || x == edge.b || x == edge.opp)
            {
                self.front.reactivate(e, c);
                self.stats.reactivated += 1;
            }
        }
    }
}
