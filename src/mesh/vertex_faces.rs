//! The faces around each vertex of an indexed mesh, in compressed-row form (a counting sort
//! of the face corners by vertex; faces appear in index order within each vertex's list), and
//! the fans of faces around a vertex.

use super::edges::EdgeTable;

/// Faces incident to each vertex.
#[derive(Debug, Clone, Default)]
pub struct VertexFaces {
    /// Start of each vertex's list in `faces` (`n + 1` entries).
    offsets: Vec<u32>,
    /// Face indices, grouped by vertex.
    faces: Vec<u32>,
}

impl VertexFaces {
    /// Build for `n` vertices from faces given as vertex index lists (any polygon size);
    /// `faces` is called twice (count, then fill) and must yield the same faces both times.
    pub fn build<'a, I>(n: usize, faces: impl Fn() -> I) -> Self
    where
        I: Iterator<Item = &'a [u32]>,
    {
        let mut offsets = vec![0u32; n + 1];
        for f in faces() {
            for &v in f {
                offsets[v as usize + 1] += 1;
            }
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut list = vec![0u32; offsets[n] as usize];
        for (fi, f) in faces().enumerate() {
            for &v in f {
                list[fill[v as usize] as usize] = fi as u32;
                fill[v as usize] += 1;
            }
        }
        Self {
            offsets,
            faces: list,
        }
    }

    /// Faces around vertex `v`, in face order.
    pub fn of(&self, v: usize) -> &[u32] {
        &self.faces[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }
}

/// The fans of faces around vertex `v`: `faces` are the faces at `v` ([`VertexFaces::of`]),
/// two of them join when they share an edge incident to `v`. Writes, for each face of
/// `faces`, the smallest local index (into `faces`) of its fan into `roots` (resized), and
/// returns the number of fans. A vertex of a manifold mesh has one fan (a disc or half-disc).
pub fn fans_at(v: usize, faces: &[u32], table: &EdgeTable, roots: &mut Vec<u32>) -> usize {
    roots.clear();
    roots.extend(0..faces.len() as u32);
    // union-find with the smallest member as representative (path halving)
    fn find(p: &mut [u32], mut x: u32) -> u32 {
        while p[x as usize] != x {
            let up = p[p[x as usize] as usize];
            p[x as usize] = up;
            x = up;
        }
        x
    }
    for (i, &f) in faces.iter().enumerate() {
        for &e in table.face_edges(f as usize) {
            let [a, b] = table.edges[e as usize];
            if a as usize != v && b as usize != v {
                continue;
            }
            for u in table.uses_of(e as usize) {
                if u.face == f {
                    continue;
                }
                if let Some(j) = faces.iter().position(|&g| g == u.face) {
                    let (ra, rb) = (find(roots, i as u32), find(roots, j as u32));
                    if ra != rb {
                        roots[ra.max(rb) as usize] = ra.min(rb);
                    }
                }
            }
        }
    }
    let mut fans = 0;
    for i in 0..faces.len() as u32 {
        let r = find(roots, i);
        roots[i as usize] = r;
        fans += usize::from(r == i);
    }
    fans
}
