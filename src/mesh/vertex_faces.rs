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

/// Faces at a vertex up to which [`fan_count`] decides on the stack.
const LINK_FACES: usize = 32;

/// The number of fans around vertex `v` ([`fans_at`]'s count), decided on the link of `v`
/// without the edge table: two faces at `v` share an edge incident to `v` exactly when they
/// share the corner next to `v` along it, so the fans are the connected components of the
/// graph whose nodes are the corners beside `v` and whose arcs are the faces (each face joins
/// its corner before `v` to its corner after). `face(f)` gives the corners of face `f`.
/// `None` when a face holds `v` at other than exactly one corner or more than 32 faces meet at
/// `v` (then use [`fans_at`]).
pub fn fan_count<'a>(v: u32, faces: &[u32], face: impl Fn(u32) -> &'a [u32]) -> Option<usize> {
    let k = faces.len();
    if k > LINK_FACES {
        return None;
    }
    // the corners before and after `v` in each face: the arcs of the link graph
    let mut before = [0u32; LINK_FACES];
    let mut after = [0u32; LINK_FACES];
    for (i, &f) in faces.iter().enumerate() {
        let c = face(f);
        let n = c.len();
        let mut at = None;
        for (j, &w) in c.iter().enumerate() {
            if w == v {
                if at.is_some() {
                    return None;
                }
                at = Some(j);
            }
        }
        let j = at?;
        (before[i], after[i]) = (c[(j + n - 1) % n], c[(j + 1) % n]);
    }
    if k == 0 {
        return Some(0);
    }
    // Usual case first: from face 0, each face's after-corner is the before-corner of a face
    // not yet reached. If that chain reaches every face, the link graph is connected: one fan.
    let mut reached = 1u64;
    let mut at = 0;
    for _ in 1..k {
        let want = after[at];
        match (0..k).find(|&i| before[i] == want && reached & (1 << i) == 0) {
            Some(i) => {
                reached |= 1 << i;
                at = i;
            }
            None => break,
        }
    }
    if reached.count_ones() as usize == k {
        return Some(1);
    }
    // otherwise the components, by union-find over the corners
    let mut label = [0u32; 2 * LINK_FACES];
    let mut parent = [0u8; 2 * LINK_FACES];
    let mut nodes = 0usize;
    let mut merges = 0usize;
    fn find(p: &mut [u8], mut x: u8) -> u8 {
        while p[x as usize] != x {
            let up = p[p[x as usize] as usize];
            p[x as usize] = up;
            x = up;
        }
        x
    }
    for i in 0..k {
        let mut node = |w: u32| {
            if let Some(i) = label[..nodes].iter().position(|&l| l == w) {
                return i as u8;
            }
            label[nodes] = w;
            parent[nodes] = nodes as u8;
            nodes += 1;
            (nodes - 1) as u8
        };
        let (a, b) = (node(before[i]), node(after[i]));
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra != rb {
            parent[ra.max(rb) as usize] = ra.min(rb);
            merges += 1;
        }
    }
    Some(nodes - merges)
}
