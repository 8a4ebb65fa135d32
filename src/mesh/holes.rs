//! Hole filling: boundary loops up to a size are closed with a refined, faired patch.
//!
//! Each loop is traced along boundary half-edges (a loop through a vertex with two boundary
//! paths is ambiguous and skipped), triangulated with minimum area, refined to the surrounding
//! edge length and faired with the loop fixed (Liepa 2003; see [`patch`]).

use super::TriMesh;
use super::edges::EdgeTable;
use glam::DVec3;

/// Boundary loops of a triangle mesh as vertex cycles, oriented so that a patch triangle
/// (loop[k+1], loop[k], c) agrees with the mesh (each loop runs opposite to its faces' edges).
pub fn boundary_loops(mesh: &TriMesh) -> Vec<Vec<u32>> {
    boundary_loops_with(
        mesh,
        &EdgeTable::build(mesh.triangles.iter().map(|t| t.as_slice())),
    )
}

/// [`boundary_loops`] with the mesh's edge table given.
pub fn boundary_loops_with(mesh: &TriMesh, table: &EdgeTable) -> Vec<Vec<u32>> {
    let n = mesh.positions.len();
    // boundary half-edge of a face a -> b; the hole runs b -> a
    let mut next = vec![u32::MAX; n];
    let mut ambiguous = vec![false; n];
    for e in 0..table.len() {
        if table.valence(e) != 1 {
            continue;
        }
        let u = table.uses_of(e)[0];
        let [lo, hi] = table.edges[e];
        let (a, b) = if u.forward { (lo, hi) } else { (hi, lo) };
        if next[b as usize] != u32::MAX {
            ambiguous[b as usize] = true;
        }
        next[b as usize] = a;
    }
    let mut done = vec![false; n];
    let mut loops = Vec::new();
    for s in 0..n {
        if next[s] == u32::MAX || done[s] {
            continue;
        }
        let mut lp = vec![s as u32];
        done[s] = true;
        let mut v = next[s];
        let mut ok = !ambiguous[s];
        while v != s as u32 {
            if v == u32::MAX || done[v as usize] || lp.len() > n {
                ok = false;
                break;
            }
            ok &= !ambiguous[v as usize];
            done[v as usize] = true;
            lp.push(v);
            v = next[v as usize];
        }
        if ok {
            loops.push(lp);
        }
    }
    loops
}

/// Fill every hole whose loop has at most `max_edges` edges with a faired patch; returns
/// (holes filled, triangles added). See [`patch`]. A loop is a hole only when its patch would
/// be small beside the surface around it ([`HOLE_SHARE`]): the edge of an open sheet or the
/// rim of a bowl stays open however few edges it has.
pub fn fill_holes(mesh: &mut TriMesh, max_edges: usize) -> (usize, usize) {
    let table = EdgeTable::build(mesh.triangles.iter().map(|t| t.as_slice()));
    fill_holes_with(mesh, max_edges, &table)
}

/// Largest share of the area of a boundary loop's connected piece of surface that the loop's
/// minimum-area patch may have for the loop to be filled as a hole (0.2). A gap in a scanned
/// surface is a small part of the surface around it (a cap of 30 degrees cut from a sphere is
/// 7 % of it); the boundary of an open piece is not: a flat sheet's outer loop spans the whole
/// sheet (share 1, and filling it would lay a second, reversed copy on it), a hemisphere's rim
/// half of the hemisphere.
pub const HOLE_SHARE: f64 = 0.2;

/// [`fill_holes`] with the mesh's edge table given (it is stale afterwards if triangles were
/// added).
pub fn fill_holes_with(mesh: &mut TriMesh, max_edges: usize, table: &EdgeTable) -> (usize, usize) {
    let (mut holes, mut added) = (0, 0);
    let loops: Vec<Vec<u32>> = boundary_loops_with(mesh, table)
        .into_iter()
        .filter(|lp| lp.len() >= 3 && lp.len() <= max_edges)
        .collect();
    if loops.is_empty() {
        return (0, 0);
    }
    let (piece, piece_area) = piece_areas(mesh);
    for lp in loops {
        let p: Vec<DVec3> = lp.iter().map(|&v| mesh.positions[v as usize]).collect();
        let (area, tris) = min_area_triangulation(&p);
        if area > HOLE_SHARE * piece_area[piece[lp[0] as usize] as usize] {
            continue;
        }
        holes += 1;
        let before = mesh.triangles.len();
        patch_triangulated(mesh, &lp, &tris);
        added += mesh.triangles.len() - before;
    }
    (holes, added)
}

/// Per vertex, the representative of its connected piece of surface (vertices linked by
/// triangles), and per representative the piece's area (m^2; 0 for other indices).
fn piece_areas(mesh: &TriMesh) -> (Vec<u32>, Vec<f64>) {
    let n = mesh.positions.len();
    let mut uf = crate::geom::union_find::UnionFind::new(n);
    for t in &mesh.triangles {
        uf.union(t[0], t[1]);
        uf.union(t[1], t[2]);
    }
    let piece: Vec<u32> = (0..n as u32).map(|v| uf.find(v)).collect();
    let mut area = vec![0.0; n];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
        area[piece[t[0] as usize] as usize] += 0.5 * (b - a).cross(c - a).length();
    }
    (piece, area)
}

/// Ratio of a new vertex's distance to the triangle corners over the local edge length above
/// which a patch triangle is split (Liepa 2003, sec. 3.2: sqrt 2).
const DENSITY: f64 = std::f64::consts::SQRT_2;
/// Refinement rounds (split, then relax by flips).
const REFINE_ROUNDS: usize = 12;
/// Gauss-Seidel sweeps of the umbrella fairing.
const FAIR_SWEEPS: usize = 200;

/// Close one boundary loop (oriented as [`boundary_loops`] gives it) in three steps after
/// P. Liepa, "Filling holes in meshes", Eurographics SGP 2003:
/// 1. minimum-area triangulation of the loop by dynamic programming (Barequet & Sharir 1995,
///    W(i, k) = min over m of W(i, m) + W(m, k) + area(i, m, k));
/// 2. refinement to the surrounding edge length: a triangle is split at its centroid c when
///    sqrt 2 |c - v| exceeds both the local edge length at c and at every corner v (Liepa
///    sec. 3.2; the boundary vertices take the mean length of the loop edges around them,
///    new vertices the mean of the triangle's corners), each round followed by Delaunay edge
///    flips inside the patch (flip when the two opposite angles sum to more than pi);
/// 3. umbrella fairing of the new vertices with the loop fixed, p <- mean of its neighbours
///    (the discrete membrane energy minimiser, Kobbelt et al. 1998), Gauss-Seidel in vertex
///    order.
pub fn patch(mesh: &mut TriMesh, lp: &[u32]) {
    if lp.len() < 3 {
        return;
    }
    let p: Vec<DVec3> = lp.iter().map(|&v| mesh.positions[v as usize]).collect();
    let (_, tris) = min_area_triangulation(&p);
    patch_triangulated(mesh, lp, &tris);
}

/// The minimum-area triangulation of the closed polygon `p` (Barequet & Sharir 1995, by
/// dynamic programming: W(i, k) = min over m of W(i, m) + W(m, k) + area(i, m, k)): its area
/// (m^2) and its triangles as corner indices into `p`, in the loop's orientation.
fn min_area_triangulation(p: &[DVec3]) -> (f64, Vec<[usize; 3]>) {
    let k = p.len();
    if k < 3 {
        return (0.0, Vec::new());
    }
    let area = |i: usize, m: usize, j: usize| 0.5 * (p[m] - p[i]).cross(p[j] - p[i]).length();
    let mut w = vec![0.0f64; k * k];
    let mut arg = vec![0usize; k * k];
    for span in 2..k {
        for i in 0..k - span {
            let j = i + span;
            let mut best = (f64::INFINITY, i + 1);
            for m in i + 1..j {
                let c = w[i * k + m] + w[m * k + j] + area(i, m, j);
                if c < best.0 {
                    best = (c, m);
                }
            }
            w[i * k + j] = best.0;
            arg[i * k + j] = best.1;
        }
    }
    let mut tris = Vec::with_capacity(k - 2);
    let mut stack = vec![(0usize, k - 1)];
    while let Some((i, j)) = stack.pop() {
        if j < i + 2 {
            continue;
        }
        let m = arg[i * k + j];
        tris.push([i, m, j]);
        stack.push((i, m));
        stack.push((m, j));
    }
    (w[k - 1], tris)
}

/// Steps 2 and 3 of [`patch`] on the loop `lp` triangulated by `tris` (corner indices into
/// `lp`, from [`min_area_triangulation`]).
fn patch_triangulated(mesh: &mut TriMesh, lp: &[u32], tris: &[[usize; 3]]) {
    let k = lp.len();
    let pos = |v: u32, m: &TriMesh| m.positions[v as usize];
    let p: Vec<DVec3> = lp.iter().map(|&v| pos(v, mesh)).collect();
    let mut tris: Vec<[u32; 3]> = tris.iter().map(|t| t.map(|i| lp[i])).collect();
    // 2. refinement: local edge length sigma per vertex
    let first_new = mesh.positions.len() as u32;
    let mut sigma: std::collections::BTreeMap<u32, f64> = std::collections::BTreeMap::new();
    for i in 0..k {
        let (a, b, c) = (p[(i + k - 1) % k], p[i], p[(i + 1) % k]);
        sigma.insert(lp[i], 0.5 * (a.distance(b) + b.distance(c)));
    }
    for _ in 0..REFINE_ROUNDS {
        let mut split = false;
        let mut next = Vec::with_capacity(tris.len());
        for t in tris {
            let c = t.iter().map(|&v| pos(v, mesh)).sum::<DVec3>() / 3.0;
            let sc = t.iter().map(|v| sigma[v]).sum::<f64>() / 3.0;
            let far = t.iter().all(|v| {
                let d = DENSITY * c.distance(pos(*v, mesh));
                d > sc && d > sigma[v]
            });
            if far {
                let ci = mesh.positions.len() as u32;
                mesh.positions.push(c);
                sigma.insert(ci, sc);
                let [a, b, d] = t;
                next.extend([[a, b, ci], [b, d, ci], [d, a, ci]]);
                split = true;
            } else {
                next.push(t);
            }
        }
        tris = next;
        relax_by_flips(mesh, &mut tris, first_new);
        if !split {
            break;
        }
    }
    // 3. umbrella fairing of the new vertices, loop fixed
    let new = mesh.positions.len() as u32 - first_new;
    if new > 0 {
        let mut nb: Vec<Vec<u32>> = vec![Vec::new(); new as usize];
        for t in &tris {
            for e in 0..3 {
                let (a, b) = (t[e], t[(e + 1) % 3]);
                for (x, y) in [(a, b), (b, a)] {
                    if x >= first_new && !nb[(x - first_new) as usize].contains(&y) {
                        nb[(x - first_new) as usize].push(y);
                    }
                }
            }
        }
        for _ in 0..FAIR_SWEEPS {
            for (i, list) in nb.iter().enumerate() {
                if list.is_empty() {
                    continue;
                }
                let mean = list.iter().map(|&v| pos(v, mesh)).sum::<DVec3>() / list.len() as f64;
                mesh.positions[first_new as usize + i] = mean;
            }
        }
    }
    mesh.triangles.extend(tris);
}

/// Delaunay edge flips inside a patch (Lawson's algorithm, e.g. de Berg et al.,
/// "Computational Geometry", 2008, sec. 9.1): an edge shared by two patch triangles is flipped
/// when its two opposite angles sum to more than pi, the flipped pair keeps the orientation,
/// and the new edge does not join two loop vertices (it could exist outside the patch).
fn relax_by_flips(mesh: &TriMesh, tris: &mut [[u32; 3]], first_new: u32) {
    let pos = |v: u32| mesh.positions[v as usize];
    let angle = |at: u32, a: u32, b: u32| (pos(a) - pos(at)).angle_between(pos(b) - pos(at));
    for _ in 0..4 * tris.len().max(1) {
        let mut owner: std::collections::BTreeMap<(u32, u32), usize> = Default::default();
        for (ti, t) in tris.iter().enumerate() {
            for e in 0..3 {
                owner.insert((t[e], t[(e + 1) % 3]), ti);
            }
        }
        let mut flipped = false;
        'search: for t1 in 0..tris.len() {
            for e in 0..3 {
                let [a, b, c] = [tris[t1][e], tris[t1][(e + 1) % 3], tris[t1][(e + 2) % 3]];
                let Some(&t2) = owner.get(&(b, a)) else {
                    continue;
                };
                let d = *tris[t2]
                    .iter()
                    .find(|&&v| v != a && v != b)
                    .expect("3 vertices");
                if (c < first_new && d < first_new)
                    || owner.contains_key(&(c, d))
                    || owner.contains_key(&(d, c))
                {
                    continue;
                }
                if angle(c, a, b) + angle(d, b, a) <= std::f64::consts::PI + 1e-12 {
                    continue;
                }
                let n_old = (pos(b) - pos(a)).cross(pos(c) - pos(a))
                    + (pos(a) - pos(b)).cross(pos(d) - pos(b));
                let (n1, n2) = (
                    (pos(d) - pos(a)).cross(pos(c) - pos(a)),
                    (pos(b) - pos(d)).cross(pos(c) - pos(d)),
                );
                if n1.dot(n_old) <= 0.0 || n2.dot(n_old) <= 0.0 {
                    continue;
                }
                tris[t1] = [a, d, c];
                tris[t2] = [d, b, c];
                flipped = true;
                break 'search;
            }
        }
        if !flipped {
            break;
        }
    }
}
