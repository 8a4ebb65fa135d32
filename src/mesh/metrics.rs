//! Mesh metrics: topology (boundary, manifoldness, components, Euler characteristic, genus),
//! area and the paper's horizontality, with the usual definitions (boundary edges used by one
//! face, non-manifold edges by three or more, chi = V - E + F) so numbers from other tools
//! such as Open3D are comparable.

use super::PolyMesh;
use super::edges::EdgeTable;
use super::vertex_faces::{VertexFaces, fan_count, fans_at};
use crate::geom::UnionFind;
use glam::DVec3;

/// Topology of a polygon mesh.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Topology {
    /// Vertices referenced by a face.
    pub vertices: usize,
    /// Unique undirected edges.
    pub edges: usize,
    /// Faces.
    pub faces: usize,
    /// Edges used by exactly one face (hole rims).
    pub boundary_edges: usize,
    /// Connected components of the boundary-edge graph (about the number of holes).
    pub boundary_loops: usize,
    /// Edges used by three or more faces.
    pub nonmanifold_edges: usize,
    /// Vertices whose faces do not form one fan (disc or half-disc).
    pub nonmanifold_vertices: usize,
    /// Two-face edges both faces traverse in the same direction.
    pub misoriented_edges: usize,
    /// Connected components (vertices joined by face edges).
    pub components: usize,
    /// Euler characteristic V - E + F over referenced vertices.
    pub euler: i64,
    /// Genus (2 - chi) / 2 if the mesh is closed, edge-manifold and connected.
    pub genus: Option<i64>,
}

impl Topology {
    /// No boundary and no non-manifold edge.
    pub fn watertight(&self) -> bool {
        self.boundary_edges == 0 && self.nonmanifold_edges == 0
    }
}

/// Compute the topology of `mesh`.
pub fn topology(mesh: &PolyMesh) -> Topology {
    topology_with(mesh, &EdgeTable::build(mesh.faces()))
}

/// [`topology`] with the mesh's edge table given.
pub fn topology_with(mesh: &PolyMesh, table: &EdgeTable) -> Topology {
    let n = mesh.positions.len();
    let counts = || {
        let mut referenced = vec![false; n];
        for f in mesh.faces() {
            for &v in f {
                referenced[v as usize] = true;
            }
        }
        let mut t = Topology {
            vertices: referenced.iter().filter(|r| **r).count(),
            edges: table.len(),
            faces: mesh.face_count(),
            ..Topology::default()
        };
        let mut boundary = UnionFind::new(n);
        let mut on_boundary = vec![false; n];
        let mut comps = UnionFind::new(n);
        for e in 0..table.len() {
            let [a, b] = table.edges[e];
            comps.union(a, b);
            match table.valence(e) {
                1 => {
                    t.boundary_edges += 1;
                    boundary.union(a, b);
                    on_boundary[a as usize] = true;
                    on_boundary[b as usize] = true;
                }
                2 => {
                    let u = table.uses_of(e);
                    if u[0].forward == u[1].forward {
                        t.misoriented_edges += 1;
                    }
                }
                _ => t.nonmanifold_edges += 1,
            }
        }
        t.boundary_loops = count_roots(&mut boundary, &on_boundary);
        t.components = count_roots(&mut comps, &referenced);
        t
    };
    // the serial union-find passes beside the parallel fan check
    let (mut t, nonmanifold) = rayon::join(counts, || nonmanifold_vertices(mesh, table));
    t.nonmanifold_vertices = nonmanifold;
    t.euler = t.vertices as i64 - t.edges as i64 + t.faces as i64;
    if t.watertight() && t.components == 1 {
        t.genus = Some((2 - t.euler) / 2);
    }
    t
}

fn count_roots(uf: &mut UnionFind, member: &[bool]) -> usize {
    (0..member.len() as u32)
        .filter(|&v| member[v as usize] && uf.find(v) == v)
        .count()
}

/// Vertices whose incident faces, linked through shared edges at the vertex, form more than one
/// group (Open3D `GetNonManifoldVertices`), or that sit on a non-manifold edge. Vertices are
/// examined in parallel (a count: no order reaches the result).
fn nonmanifold_vertices(mesh: &PolyMesh, table: &EdgeTable) -> usize {
    use rayon::prelude::*;
    let n = mesh.positions.len();
    let around = VertexFaces::build(n, || mesh.faces());
    // face f of `faces()`: the triangles, then the quads
    let mut bad = vec![false; n];
    for e in 0..table.len() {
        if table.valence(e) > 2 {
            bad[table.edges[e][0] as usize] = true;
            bad[table.edges[e][1] as usize] = true;
        }
    }
    bad.par_iter()
        .enumerate()
        .with_min_len(4096)
        .map_init(Vec::new, |roots, (v, &on_bad_edge)| {
            let faces = around.of(v);
            on_bad_edge
                || (faces.len() >= 2
                    && match fan_count(v as u32, faces, |f| mesh.face(f as usize)) {
                        Some(fans) => fans > 1,
                        None => fans_at(v, faces, table, roots) > 1,
                    })
        })
        .filter(|b| *b)
        .count()
}

/// Area and normal of face `f`: a triangle exactly, a quad as the two triangles of its 0-2
/// diagonal; the normal is the unit vector area.
fn face_area_normal(mesh: &PolyMesh, f: &[u32]) -> (f64, DVec3) {
    let p = |k: usize| mesh.positions[f[k] as usize];
    let mut va = (p(1) - p(0)).cross(p(2) - p(0));
    if f.len() == 4 {
        va += (p(2) - p(0)).cross(p(3) - p(0));
    }
    let norm = va.length();
    // area of the two triangles (not of the vector area, which is smaller when warped)
    let area = if f.len() == 4 {
        0.5 * ((p(1) - p(0)).cross(p(2) - p(0)).length()
            + (p(2) - p(0)).cross(p(3) - p(0)).length())
    } else {
        0.5 * norm
    };
    (area, va.normalize_or_zero())
}

/// Total face area (summed as [`area_and_horizontality`] sums it).
pub fn area(mesh: &PolyMesh) -> f64 {
    area_and_horizontality(mesh, &HorizontalitySettings::default()).0
}

/// Settings of the horizontality measure.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HorizontalitySettings {
    /// Largest angle between a face normal and vertical for the face to count (degrees;
    /// default 15).
    pub angle_deg: f64,
    /// Lowest centroid elevation counted (model units; default: no limit).
    pub zmin: Option<f64>,
    /// Highest centroid elevation counted (model units; default: no limit).
    pub zmax: Option<f64>,
}

impl Default for HorizontalitySettings {
    fn default() -> Self {
        Self {
            angle_deg: 15.0,
            zmin: None,
            zmax: None,
        }
    }
}

/// Horizontality after the paper (sec. 3.3): the share of faces "parallel to the XY plane
/// within a given angle and elevation thresholds".
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Horizontality {
    /// Angle threshold used (degrees).
    pub angle_deg: f64,
    /// Elevation band used (model units), if any.
    pub zmin: Option<f64>,
    /// Elevation band used (model units), if any.
    pub zmax: Option<f64>,
    /// Percentage of faces facing up (normal within the angle of +Z) inside the band.
    pub faces_up_pct: f64,
    /// Percentage of faces facing up or down (normal within the angle of +Z or -Z).
    pub faces_up_or_down_pct: f64,
    /// Percentage of area of the faces counted in `faces_up_pct`.
    pub area_up_pct: f64,
    /// Percentage of area of the faces counted in `faces_up_or_down_pct`.
    pub area_up_or_down_pct: f64,
}

/// Compute horizontality of `mesh`.
pub fn horizontality(mesh: &PolyMesh, s: &HorizontalitySettings) -> Horizontality {
    area_and_horizontality(mesh, s).1
}

/// Faces per part of the sums of [`area_and_horizontality`]: fixed, so the parts, summed in
/// order, give the same bits at any thread count.
const FACE_CHUNK: usize = 4096;

/// Sums over the faces of one part, for [`area_and_horizontality`].
#[derive(Debug, Clone, Copy, Default)]
struct FaceTally {
    area: f64,
    up: usize,
    up_or_down: usize,
    area_up: f64,
    area_up_or_down: f64,
}

/// [`area`] and [`horizontality`] in one parallel pass over the faces (no per-face array): the
/// faces' sums in fixed parts of [`FACE_CHUNK`], the parts added in order.
pub fn area_and_horizontality(mesh: &PolyMesh, s: &HorizontalitySettings) -> (f64, Horizontality) {
    use rayon::prelude::*;
    let cos_limit = s.angle_deg.to_radians().cos();
    let nf = mesh.face_count();
    let parts: Vec<FaceTally> = (0..nf.div_ceil(FACE_CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut t = FaceTally::default();
            for f in (c * FACE_CHUNK..nf).take(FACE_CHUNK).map(|f| mesh.face(f)) {
                let (a, n) = face_area_normal(mesh, f);
                t.area += a;
                let z =
                    f.iter().map(|&v| mesh.positions[v as usize].z).sum::<f64>() / f.len() as f64;
                if s.zmin.is_some_and(|lo| z < lo) || s.zmax.is_some_and(|hi| z > hi) {
                    continue;
                }
                if n.z >= cos_limit {
                    t.up += 1;
                    t.area_up += a;
                }
                if n.z.abs() >= cos_limit {
                    t.up_or_down += 1;
                    t.area_up_or_down += a;
                }
            }
            t
        })
        .collect();
    let t = parts.iter().fold(FaceTally::default(), |s, p| FaceTally {
        area: s.area + p.area,
        up: s.up + p.up,
        up_or_down: s.up_or_down + p.up_or_down,
        area_up: s.area_up + p.area_up,
        area_up_or_down: s.area_up_or_down + p.area_up_or_down,
    });
    let nf = nf.max(1) as f64;
    // the share first: all of the area gives exactly 100
    let pa = |x: f64| {
        if t.area > 0.0 {
            100.0 * (x / t.area)
        } else {
            0.0
        }
    };
    let h = Horizontality {
        angle_deg: s.angle_deg,
        zmin: s.zmin,
        zmax: s.zmax,
        faces_up_pct: 100.0 * t.up as f64 / nf,
        faces_up_or_down_pct: 100.0 * t.up_or_down as f64 / nf,
        area_up_pct: pa(t.area_up),
        area_up_or_down_pct: pa(t.area_up_or_down),
    };
    (t.area, h)
}
