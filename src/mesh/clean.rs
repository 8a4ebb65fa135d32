//! Mesh cleaning after reconstruction: degenerate, duplicate and sliver triangles, non-manifold
//! edges and vertices, tiny components, unreferenced vertices. Every change is counted.

use super::TriMesh;
use super::edges::EdgeTable;
use super::quality::element_quality;
use super::vertex_faces::{VertexFaces, fan_count, fans_at};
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
    clean_with_edges(mesh, p).0
}

/// [`clean`], also returning the edge table of the cleaned mesh (in its renumbered vertices),
/// so later passes need not build it again. The table is built once and rebuilt only after a
/// step that changed the triangles.
pub fn clean_with_edges(mesh: &mut TriMesh, p: &CleanParams) -> (CleanReport, EdgeTable) {
    use rayon::prelude::*;
    let mut r = CleanReport::default();
    let build = |m: &TriMesh| EdgeTable::from_triangles(&m.triangles);
    let mut table = build(mesh);
    // degenerate and duplicate triangles: a duplicate has the vertex set of an earlier
    // non-degenerate triangle, and shares every edge with it, so the uses of its first edge
    // hold every candidate
    let face_areas = |m: &TriMesh| -> Vec<f64> {
        (0..m.triangles.len())
            .into_par_iter()
            .map(|t| m.area(t))
            .collect()
    };
    let areas = face_areas(mesh);
    let mean_area = areas.iter().sum::<f64>() / mesh.triangles.len().max(1) as f64;
    let degenerate: Vec<bool> = mesh
        .triangles
        .par_iter()
        .zip(&areas)
        .map(|(t, &a)| {
            t[0] == t[1]
                || t[1] == t[2]
                || t[0] == t[2]
                || a <= p.degenerate_area_fraction * mean_area
        })
        .collect();
    let sorted = |t: [u32; 3]| {
        let mut k = t;
        k.sort_unstable();
        k
    };
    // each triangle's verdict is a pure function of the mesh, so they are found in parallel
    let duplicate: Vec<bool> = (0..mesh.triangles.len())
        .into_par_iter()
        .with_min_len(4096)
        .map(|t| {
            if degenerate[t] {
                return false;
            }
            let key = sorted(mesh.triangles[t]);
            let e = table.face_edges(t)[0] as usize;
            table.uses_of(e).iter().any(|u| {
                let g = u.face as usize;
                g < t && !degenerate[g] && sorted(mesh.triangles[g]) == key
            })
        })
        .collect();
    r.degenerate_removed = degenerate.iter().filter(|d| **d).count();
    r.duplicates_removed = duplicate.iter().filter(|d| **d).count();
    let drop: Vec<bool> = degenerate
        .iter()
        .zip(&duplicate)
        .map(|(a, b)| *a || *b)
        .collect();
    // the faces still those `areas` were measured on
    let mut unchanged = true;
    if retain(mesh, &drop) > 0 {
        table = build(mesh);
        unchanged = false;
    }
    // non-manifold edges: keep the two best-shaped faces of each over-used edge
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
    if r.nonmanifold_edge_faces_removed > 0 {
        table = build(mesh);
        unchanged = false;
    }
    // non-manifold vertices: keep the largest fan at each
    let drop = nonmanifold_vertex_faces(mesh, &table);
    r.nonmanifold_vertex_faces_removed = retain(mesh, &drop);
    if r.nonmanifold_vertex_faces_removed > 0 {
        table = build(mesh);
        unchanged = false;
    }
    // small components by area
    let mut uf = UnionFind::new(mesh.triangles.len());
    for e in 0..table.len() {
        let u = table.uses_of(e);
        for w in u.windows(2) {
            uf.union(w[0].face, w[1].face);
        }
    }
    let areas = if unchanged { areas } else { face_areas(mesh) };
    let total: f64 = areas.iter().sum();
    let roots: Vec<u32> = (0..mesh.triangles.len() as u32)
        .map(|t| uf.find(t))
        .collect();
    let mut comp_area = vec![0.0; mesh.triangles.len()];
    for (&root, a) in roots.iter().zip(&areas) {
        comp_area[root as usize] += a;
    }
    let small = |root: u32| comp_area[root as usize] < p.min_component_area_fraction * total;
    let drop: Vec<bool> = roots.iter().map(|&root| small(root)).collect();
    r.small_components_removed = roots
        .iter()
        .enumerate()
        .filter(|&(t, &root)| root as usize == t && small(root))
        .count();
    r.small_component_faces_removed = retain(mesh, &drop);
    if r.small_component_faces_removed > 0 {
        table = build(mesh);
    }
    r.slivers_flipped = flip_slivers(mesh, &table, p.sliver_angle_deg);
    if r.slivers_flipped > 0 {
        table = build(mesh);
    }
    let before_v = mesh.positions.len();
    let kept = mesh.compact();
    r.unreferenced_removed = before_v - mesh.positions.len();
    // with every vertex kept the numbering is unchanged
    if r.unreferenced_removed > 0 {
        let mut map = vec![u32::MAX; before_v];
        for (new, &old) in kept.iter().enumerate() {
            map[old as usize] = new as u32;
        }
        table.renumber(&map);
    }
    (r, table)
}

/// Remove the triangles marked in `drop`; returns how many.
fn retain(mesh: &mut TriMesh, drop: &[bool]) -> usize {
    // usually nothing is dropped: a scan of the flags is cheaper than a pass that moves faces
    if !drop.contains(&true) {
        return 0;
    }
    let before = mesh.triangles.len();
    let mut i = 0;
    mesh.triangles.retain(|_| {
        i += 1;
        !drop[i - 1]
    });
    before - mesh.triangles.len()
}

/// Faces outside the largest fan of each non-manifold vertex (ties: the fan holding the
/// earliest face). Vertices are examined in parallel; the drops are merged after.
fn nonmanifold_vertex_faces(mesh: &TriMesh, table: &EdgeTable) -> Vec<bool> {
    use rayon::prelude::*;
    let n = mesh.positions.len();
    let around = VertexFaces::build(n, || mesh.triangles.iter().map(|t| t.as_slice()));
    let dropped: Vec<u32> = (0..n)
        .into_par_iter()
        .with_min_len(4096)
        .map_init(
            || (Vec::new(), Vec::new()),
            |(roots, sizes): &mut (Vec<u32>, Vec<(usize, u32)>), v| {
                let faces = around.of(v);
                if faces.len() < 2
                    || fan_count(v as u32, faces, |f| mesh.triangles[f as usize].as_slice())
                        == Some(1)
                    || fans_at(v, faces, table, roots) < 2
                {
                    return Vec::new();
                }
                sizes.clear();
                for &r in roots.iter() {
                    match sizes.iter_mut().find(|s| s.1 == r) {
                        Some(s) => s.0 += 1,
                        None => sizes.push((1, r)),
                    }
                }
                let best = sizes
                    .iter()
                    .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)))
                    .expect("non-empty")
                    .1;
                faces
                    .iter()
                    .zip(roots.iter())
                    .filter(|&(_, &r)| r != best)
                    .map(|(&f, _)| f)
                    .collect()
            },
        )
        .flatten_iter()
        .collect();
    let mut drop = vec![false; mesh.triangles.len()];
    for f in dropped {
        drop[f as usize] = true;
    }
    drop
}

/// Flip the longest edge of slivers when both new triangles have a larger minimum angle
/// (Lawson-style flip, Lawson 1977) and the new edge does not exist yet.
fn flip_slivers(mesh: &mut TriMesh, table: &EdgeTable, limit_deg: f64) -> usize {
    let min_angle = |m: &TriMesh, t: [u32; 3]| {
        element_quality(&t.map(|v| m.positions[v as usize])).min_angle_deg
    };
    // a corner angle below the limit has cos^2 above cos^2 of a slightly larger angle: a test
    // without roots or arc cosines that keeps every sliver (the margin is far above rounding)
    // and leaves the exact test for the few triangles it passes
    let near_limit = (limit_deg + 0.5).to_radians();
    let cos2 = if near_limit < std::f64::consts::FRAC_PI_2 {
        near_limit.cos().powi(2)
    } else {
        -1.0
    };
    let maybe_sliver = |t: [u32; 3]| {
        let p = t.map(|v| mesh.positions[v as usize]);
        cos2 < 0.0
            || (0..3).any(|k| {
                let (a, b) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
                let d = a.dot(b);
                d > 0.0 && d * d > cos2 * a.length_squared() * b.length_squared()
            })
    };
    let slivers: Vec<usize> = {
        use rayon::prelude::*;
        (0..mesh.triangles.len())
            .into_par_iter()
            .filter(|&t| {
                let tri = mesh.triangles[t];
                maybe_sliver(tri) && min_angle(mesh, tri) < limit_deg
            })
            .collect()
    };
    if slivers.is_empty() {
        return 0;
    }
    // edges made by earlier flips (the table holds the others)
    let mut made: HashSet<(u32, u32)> = HashSet::new();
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
        if made.contains(&key) || table.find(c, d).is_some() {
            continue;
        }
        let n1 = [c, a, d];
        let n2 = [c, d, b];
        let old = min_angle(mesh, tri).min(min_angle(mesh, other));
        if min_angle(mesh, n1).min(min_angle(mesh, n2)) <= old {
            continue;
        }
        made.insert(key);
        mesh.triangles[t] = n1;
        mesh.triangles[o] = n2;
        touched[t] = true;
        touched[o] = true;
        flips += 1;
    }
    flips
}
