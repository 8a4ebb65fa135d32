//! Tangential smoothing of a quad mesh on a reference triangle surface.
//!
//! Each iteration moves every interior vertex towards the area-weighted mean of its faces'
//! centroids (centroidal smoothing, e.g. Botsch et al., "Polygon Mesh Processing", 2010,
//! sec. 6.4), keeps only the tangential part of the move (vertex normal removed) and projects the
//! result onto the closest point of the reference surface (closest point on a triangle:
//! Ericson, "Real-Time Collision Detection", 2005, sec. 5.1.5). All vertices are updated from
//! the previous positions (Jacobi order), so the result is independent of threads.

use crate::geom::PointIndex;
use crate::mesh::edges::EdgeTable;
use crate::mesh::vertex_faces::VertexFaces;
use crate::mesh::{QuadMesh, TriMesh};
use glam::DVec3;
use rayon::prelude::*;

/// Closest point to `p` on triangle (a, b, c) (Ericson 2005, sec. 5.1.5).
pub fn closest_point_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    closest_point_and_region(p, a, b, c).0
}

/// Closest point to `p` on triangle (a, b, c) and whether it lies inside the face (not on an
/// edge or a corner) (Ericson 2005, sec. 5.1.5: the Voronoi region tests).
pub fn closest_point_and_region(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> (DVec3, bool) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, false);
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, false);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + ab * (d1 / (d1 - d3)), false);
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, false);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + ac * (d2 / (d2 - d6)), false);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), false);
    }
    let denom = 1.0 / (va + vb + vc);
    (a + ab * (vb * denom) + ac * (vc * denom), true)
}

/// A triangle surface prepared for closest-point projection.
pub struct Surface<'a> {
    mesh: &'a TriMesh,
    index: PointIndex<DVec3>,
    around: VertexFaces,
}

impl<'a> Surface<'a> {
    /// Index `mesh` (its vertices and the triangles around each).
    pub fn new(mesh: &'a TriMesh) -> Self {
        Self {
            mesh,
            // Mesh positions come from a validated cloud: finite, so the index builds.
            index: PointIndex::build(&mesh.positions).unwrap_or_default(),
            around: VertexFaces::build(mesh.positions.len(), || {
                mesh.triangles.iter().map(|t| t.as_slice())
            }),
        }
    }

    /// Closest point on the triangles around the few reference vertices nearest to `p`, and
    /// the triangle it lies on.
    pub fn project(&self, p: DVec3) -> (DVec3, u32) {
        let mut best = (p, 0, f64::INFINITY);
        for h in self.index.nearest_n(p, 3) {
            let v = h.index as usize;
            for &t in self.around.of(v) {
                let [a, b, c] = self.mesh.corners(t as usize);
                let q = closest_point_on_triangle(p, a, b, c);
                let d = q.distance_squared(p);
                if d < best.2 {
                    best = (q, t, d);
                }
            }
        }
        (best.0, best.1)
    }

    /// Closest point to `p` found by walking from triangle `home` (a point moved a little from
    /// a projection on `home`): if the closest point on the current triangle is inside its face
    /// it is taken; otherwise the triangles sharing a vertex with it are tried and the walk
    /// moves to the closest, for at most WALK_STEPS steps. Returns the point and its triangle.
    pub fn project_from(&self, p: DVec3, home: u32) -> (DVec3, u32) {
        let mut t = home;
        let [a, b, c] = self.mesh.corners(t as usize);
        let (mut q, inside) = closest_point_and_region(p, a, b, c);
        if inside {
            return (q, t);
        }
        let mut d = q.distance_squared(p);
        for _ in 0..WALK_STEPS {
            let mut next = (t, q, d, false);
            for &v in &self.mesh.triangles[t as usize] {
                let v = v as usize;
                for &u in self.around.of(v) {
                    let [a, b, c] = self.mesh.corners(u as usize);
                    let (qu, inside) = closest_point_and_region(p, a, b, c);
                    let du = qu.distance_squared(p);
                    if du < next.2 || (du == next.2 && u < next.0) {
                        next = (u, qu, du, inside);
                    }
                }
            }
            if next.0 == t {
                break;
            }
            (t, q, d) = (next.0, next.1, next.2);
            if next.3 {
                break;
            }
        }
        (q, t)
    }
}

/// Steps of the local walk in [`Surface::project_from`].
const WALK_STEPS: usize = 8;

/// Smooth `quads` on the surface of `reference` for `iterations` steps; boundary vertices stay.
pub fn smooth_on_surface(quads: &mut QuadMesh, reference: &TriMesh, iterations: usize) {
    if iterations == 0 || quads.quads.is_empty() {
        return;
    }
    let surface = Surface::new(reference);
    let n = quads.positions.len();
    let table = EdgeTable::build(quads.quads.iter().map(|q| q.as_slice()));
    let mut fixed = vec![false; n];
    for e in 0..table.len() {
        if table.valence(e) != 2 {
            fixed[table.edges[e][0] as usize] = true;
            fixed[table.edges[e][1] as usize] = true;
        }
    }
    let around = VertexFaces::build(n, || quads.quads.iter().map(|q| q.as_slice()));
    // the initial positions of face centres are off the surface: project them first. The
    // walk starts at a reference triangle around the first corner of the vertex's first quad
    // (split quads keep a reference vertex there); the k-d tree is the fallback
    let start = |v: usize| {
        let q = *around.of(v).first()?;
        let r = quads.quads[q as usize][0] as usize;
        (r < reference.positions.len()).then_some(())?;
        surface.around.of(r).first().copied()
    };
    let (first, mut home): (Vec<DVec3>, Vec<u32>) = quads
        .positions
        .par_iter()
        .enumerate()
        .map(|(v, &p)| {
            if fixed[v] {
                (p, u32::MAX)
            } else if let Some(h) = start(v) {
                surface.project_from(p, h)
            } else {
                surface.project(p)
            }
        })
        .unzip();
    quads.positions = first;
    for _ in 0..iterations {
        let old = &quads.positions;
        let (new, next_home): (Vec<DVec3>, Vec<u32>) = (0..n)
            .into_par_iter()
            .map(|v| {
                let p = old[v];
                let faces = around.of(v);
                if fixed[v] || faces.is_empty() {
                    return (p, home[v]);
                }
                let (mut sum, mut wsum, mut normal) = (DVec3::ZERO, 0.0, DVec3::ZERO);
                for &f in faces {
                    let c = quads.quads[f as usize].map(|k| old[k as usize]);
                    let va = 0.5 * (c[2] - c[0]).cross(c[3] - c[1]);
                    let a = va.length();
                    sum += a * 0.25 * (c[0] + c[1] + c[2] + c[3]);
                    wsum += a;
                    normal += va;
                }
                if wsum <= 0.0 {
                    return (p, home[v]);
                }
                let nrm = normal.normalize_or_zero();
                let mut d = sum / wsum - p;
                d -= nrm * d.dot(nrm);
                surface.project_from(p + d, home[v])
            })
            .unzip();
        quads.positions = new;
        home = next_home;
    }
}
