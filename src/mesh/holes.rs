//! Hole filling: boundary loops up to a size are closed with a faired fan patch.
//!
//! Each loop is traced along boundary half-edges (a loop through a vertex with two boundary
//! paths is ambiguous and skipped). Loops of 3 edges get one triangle; longer ones a fan around
//! one new vertex placed at the loop centroid, which is where the umbrella (membrane) fairing
//! energy sum |p - mean of neighbours|^2 of the patch is minimal (Kobbelt et al. 1998,
//! "Interactive multi-resolution modeling on arbitrary meshes").

use super::TriMesh;
use super::edges::EdgeTable;
use glam::DVec3;

/// Boundary loops of a triangle mesh as vertex cycles, oriented so that a patch triangle
/// (loop[k+1], loop[k], c) agrees with the mesh (each loop runs opposite to its faces' edges).
pub fn boundary_loops(mesh: &TriMesh) -> Vec<Vec<u32>> {
    let table = EdgeTable::build(mesh.triangles.iter().map(|t| t.as_slice()));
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

/// Fill every hole whose loop has at most `max_edges` edges; returns (holes filled, triangles
/// added).
pub fn fill_holes(mesh: &mut TriMesh, max_edges: usize) -> (usize, usize) {
    let (mut holes, mut added) = (0, 0);
    for lp in boundary_loops(mesh) {
        if lp.len() < 3 || lp.len() > max_edges {
            continue;
        }
        holes += 1;
        let k = lp.len();
        // loop runs b -> a for face edges a -> b, so (lp[i+1], lp[i]) is a face edge direction
        // reversed: the patch triangle traverses lp[i] -> lp[i+1].
        if k == 3 {
            mesh.triangles.push([lp[0], lp[1], lp[2]]);
            added += 1;
            continue;
        }
        let c = lp
            .iter()
            .map(|&v| mesh.positions[v as usize])
            .sum::<DVec3>()
            / k as f64;
        let ci = mesh.positions.len() as u32;
        mesh.positions.push(c);
        for i in 0..k {
            mesh.triangles.push([lp[i], lp[(i + 1) % k], ci]);
            added += 1;
        }
    }
    (holes, added)
}
