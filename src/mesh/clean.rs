//! Mesh cleaning after reconstruction: degenerate, duplicate and sliver triangles, non-manifold
//! edges and vertices, tiny components, unreferenced vertices. Every change is counted.

use super::TriMesh;
use super::edges::EdgeTable;
use super::quality::element_quality;
use super::vertex_faces::VertexFaces;
use crate::geom::UnionFind;
use std::collections::HashSet;

/// Cleaning thresholds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CleanParams {
    /// Components with less than this fraction of the total area are removed (default 0.01).
    pub min_component_area_fraction: f64,
    /// Triangles with a smaller minimum angle are slivers and get their longest edge flipped
    /// when that improves both triangles (degrees, default 5).
    pub sliver_angle_deg: f64,
    /// Triangles with area below this fraction of the mean area are degenerate and removed
    /// (default 1e-9).
    pub degenerate_area_fraction: f64,
}

impl Default for CleanParams {
    fn default() -> Self {
        Self {
            min_component_area_fraction: 0.01,
            sliver_angle_deg: 5.0,
            degenerate_area_fraction: 1e-9,
        }
    }
}

/// What cleaning changed.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct CleanReport {
    /// Degenerate triangles removed.
    pub degenerate_removed: usize,
    /// Duplicate triangles removed.
    pub duplicates_removed: usize,
    /// Triangles removed to make every edge used at most twice.
    pub nonmanifold_edge_faces_removed: usize,
    /// Triangles removed to make every vertex a single fan.
    pub nonmanifold_vertex_faces_removed: usize,
    /// Components removed as too small.
    pub small_components_removed: usize,
    /// Triangles in those components.
    pub small_component_faces_removed: usize,
    /// Sliver edges flipped.
    pub slivers_flipped: usize,
    /// Vertices no triangle used (removed).
    pub unreferenced_removed: usize,
}

/// Clean `mesh` in place.
pub fn clean(mesh: &mut TriMesh, p: &CleanParams) -> CleanReport {
    let mut r = CleanReport::default();
    // degenerate and duplicate triangles
    let mean_area = mesh.total_area() / mesh.triangles.len().max(1) as f64;
    let before = mesh.triangles.len();
    let mut seen = HashSet::new();
    let mut keep = Vec::with_capacity(before);
    for t in 0..before {
        let tri = mesh.triangles[t];
        if tri[0] == tri[1]
            || tri[1] == tri[2]
            || tri[0] == tri[2]
            || mesh.area(t) <= p.degenerate_area_fraction * mean_area
        {
            r.degenerate_removed += 1;
            continue;
        }
        let mut key = tri;
        key.sort_unstable();
        if !seen.insert(key) {
            r.duplicates_removed += 1;
            continue;
        }
        keep.push(tri);
    }
    mesh.triangles = keep;
    // non-manifold edges: keep the two best-shaped faces of each over-used edge
    let table = EdgeTable::build(mesh.triangles.iter().map(|t| t.as_slice()));
    let mut drop = vec![false; mesh.triangles.len()];
    for e in 0..table.len() {
        let uses = table.uses_of(e);
        if uses.len() > 2 {
            let mut fs: Vec<(f64, u32)> = uses
                .iter()
                .map(|u| {
                    (
                        element_quality(&mesh.corners(u.face as usize)).min_angle_deg,
                        u.face,
                    )
                })
                .collect();
            fs.sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            for &(_, f) in &fs[2..] {
                drop[f as usize] = true;
            }
        }
    }
    r.nonmanifold_edge_faces_removed = retain(mesh, &drop);
    let table = if r.nonmanifold_edge_faces_removed > 0 {
        EdgeTable::build(mesh.triangles.iter().map(|t| t.as_slice()))
    } else {
        table
    };
    // non-manifold vertices: keep the largest fan at each
    let drop = nonmanifold_vertex_faces(mesh, &table);
    r.nonmanifold_vertex_faces_removed = retain(mesh, &drop);
    let table = if r.nonmanifold_vertex_faces_removed > 0 {
        EdgeTable::build(mesh.triangles.iter().map(|t| t.as_slice()))
    } else {
        table
    };
    // small components by area
    let total = mesh.total_area();
    let mut uf = UnionFind::new(mesh.triangles.len());
    for e in 0..table.len() {
        let u = table.uses_of(e);
        for w in u.windows(2) {
            uf.union(w[0].face, w[1].face);
        }
    }
    let mut comp_area = vec![0.0; mesh.triangles.len()];
    for t in 0..mesh.triangles.len() {
        let root = uf.find(t as u32) as usize;
        comp_area[root] += mesh.area(t);
    }
    let drop: Vec<bool> = (0..mesh.triangles.len())
        .map(|t| comp_area[uf.find(t as u32) as usize] < p.min_component_area_fraction * total)
        .collect();
    r.small_components_removed = (0..mesh.triangles.len())
        .filter(|&t| {
            uf.find(t as u32) as usize == t && comp_area[t] < p.min_component_area_fraction * total
        })
        .count();
    r.small_component_faces_removed = retain(mesh, &drop);
    let table = if r.small_component_faces_removed > 0 {
        EdgeTable::build(mesh.triangles.iter().map(|t| t.as_slice()))
    } else {
        table
    };
    r.slivers_flipped = flip_slivers(mesh, &table, p.sliver_angle_deg);
    let before_v = mesh.positions.len();
    mesh.compact();
    r.unreferenced_removed = before_v - mesh.positions.len();
    r
}

fn retain(mesh: &mut TriMesh, drop: &[bool]) -> usize {
    let before = mesh.triangles.len();
    let mut i = 0;
    mesh.triangles.retain(|_| {
        i += 1;
        !drop[i - 1]
    });
    before - mesh.triangles.len()
}

/// Faces outside the largest fan of each non-manifold vertex.
fn nonmanifold_vertex_faces(mesh: &TriMesh, table: &EdgeTable) -> Vec<bool> {
    let mut drop = vec![false; mesh.triangles.len()];
    let n = mesh.positions.len();
    let around = VertexFaces::build(n, || mesh.triangles.iter().map(|t| t.as_slice()));
    for v in 0..n {
        let faces = around.of(v);
        if faces.len() < 2 {
            continue;
        }
        let mut uf = UnionFind::new(faces.len());
        for (i, &f) in faces.iter().enumerate() {
            for &e in table.face_edges(f as usize) {
                let [a, b] = table.edges[e as usize];
                if a as usize != v && b as usize != v {
                    continue;
                }
                for u in table.uses_of(e as usize) {
                    if let Some(j) = faces.iter().position(|&g| g == u.face) {
                        uf.union(i as u32, j as u32);
                    }
                }
            }
        }
        let roots: Vec<u32> = (0..faces.len() as u32).map(|i| uf.find(i)).collect();
        let mut sizes: Vec<(usize, u32)> = Vec::new();
        for &r in &roots {
            match sizes.iter_mut().find(|s| s.1 == r) {
                Some(s) => s.0 += 1,
                None => sizes.push((1, r)),
            }
        }
        if sizes.len() > 1 {
            let best = sizes
                .iter()
                .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)))
                .expect("non-empty")
                .1;
            for (i, &f) in faces.iter().enumerate() {
                if roots[i] != best {
                    drop[f as usize] = true;
                }
            }
        }
    }
    drop
}

/// Flip the longest edge of slivers when both new triangles have a larger minimum angle
/// (Lawson-style flip, Lawson 1977) and the new edge does not exist yet.
fn flip_slivers(mesh: &mut TriMesh, table: &EdgeTable, limit_deg: f64) -> usize {
    let min_angle = |m: &TriMesh, t: [u32; 3]| {
        element_quality(&t.map(|v| m.positions[v as usize])).min_angle_deg
    };
    let slivers: Vec<usize> = (0..mesh.triangles.len())
        .filter(|&t| min_angle(mesh, mesh.triangles[t]) < limit_deg)
        .collect();
    if slivers.is_empty() {
        return 0;
    }
    let mut existing: HashSet<(u32, u32)> = table.edges.iter().map(|e| (e[0], e[1])).collect();
    let mut touched = vec![false; mesh.triangles.len()];
    let mut flips = 0;
    for t in slivers {
        let tri = mesh.triangles[t];
        if touched[t] {
            continue;
        }
        // longest edge k: tri[k] -> tri[k+1]
        let k = (0..3)
            .max_by(|&i, &j| {
                let l = |s: usize| {
                    mesh.positions[tri[s] as usize]
                        .distance_squared(mesh.positions[tri[(s + 1) % 3] as usize])
                };
                l(i).total_cmp(&l(j))
            })
            .expect("three edges");
        let e = table.face_edges(t)[k] as usize;
        let uses = table.uses_of(e);
        if uses.len() != 2 {
            continue;
        }
        let o = if uses[0].face as usize == t {
            uses[1].face
        } else {
            uses[0].face
        } as usize;
        if touched[o] {
            continue;
        }
        let (a, b, c) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
        let other = mesh.triangles[o];
        let Some(&d) = other.iter().find(|&&v| v != a && v != b) else {
            continue;
        };
        let key = (c.min(d), c.max(d));
        if existing.contains(&key) {
            continue;
        }
        let n1 = [c, a, d];
        let n2 = [c, d, b];
        let old = min_angle(mesh, tri).min(min_angle(mesh, other));
        if min_angle(mesh, n1).min(min_angle(mesh, n2)) <= old {
            continue;
        }
        existing.insert(key);
        mesh.triangles[t] = n1;
        mesh.triangles[o] = n2;
        touched[t] = true;
        touched[o] = true;
        flips += 1;
    }
    flips
}
