//! Edge table of a polygon mesh: unique undirected edges and the faces using each, built by
//! sorting (no hash-map order reaches results).

/// One use of an undirected edge by a face.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EdgeUse {
    /// The face.
    pub face: u32,
    /// True if the face traverses the edge from the lower to the higher vertex index.
    pub forward: bool,
}

/// Undirected edges of a polygon mesh with their incident faces.
#[derive(Debug, Clone, Default)]
pub struct EdgeTable {
    /// Edges as `[low, high]` vertex indices, sorted.
    pub edges: Vec<[u32; 2]>,
    /// CSR offsets into `uses` per edge (`edges.len() + 1` entries).
    pub offsets: Vec<u32>,
    /// Face uses of each edge, in face order.
    pub uses: Vec<EdgeUse>,
    /// CSR offsets into `face_edge_ids` per face (`faces + 1` entries).
    pub face_offsets: Vec<u32>,
    /// For each face, the edge index of its side `k` (from corner `k` to corner `k + 1`).
    pub face_edge_ids: Vec<u32>,
}

impl EdgeTable {
    /// Build the table for faces given as vertex-index slices.
    ///
    /// Linear in the number of face sides: the sides are bucketed by their lower vertex with a
    /// counting sort (stable, so face order is kept), and only each vertex's few sides are
    /// sorted by (higher vertex, face, side). The order is that of one global sort by
    /// (low, high, face, side), without its n log n.
    pub fn build<'a>(faces: impl Iterator<Item = &'a [u32]>) -> Self {
        // (low, high, face, side, forward) of every face side
        let mut sides: Vec<(u32, u32, u32, u8, bool)> = Vec::new();
        let mut face_offsets = vec![0u32];
        let mut nv = 0usize;
        for (f, face) in faces.enumerate() {
            let n = face.len();
            face_offsets.push(face_offsets[f] + n as u32);
            for k in 0..n {
                let (a, b) = (face[k], face[(k + 1) % n]);
                let (lo, hi, forward) = if a < b { (a, b, true) } else { (b, a, false) };
                nv = nv.max(hi as usize + 1);
                sides.push((lo, hi, f as u32, k as u8, forward));
            }
        }
        let mut start = vec![0u32; nv + 1];
        for s in &sides {
            start[s.0 as usize + 1] += 1;
        }
        for v in 0..nv {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut sorted = vec![(0u32, 0u32, 0u32, 0u8, false); sides.len()];
        for s in &sides {
            let at = &mut fill[s.0 as usize];
            sorted[*at as usize] = *s;
            *at += 1;
        }
        drop(sides);
        for v in 0..nv {
            let bucket = &mut sorted[start[v] as usize..start[v + 1] as usize];
            if bucket.len() > 1 {
                bucket.sort_unstable_by_key(|s| (s.1, s.2, s.3));
            }
        }
        let mut edges = Vec::with_capacity(sorted.len() / 2 + 1);
        let mut offsets = Vec::with_capacity(sorted.len() / 2 + 2);
        offsets.push(0u32);
        let mut uses = Vec::with_capacity(sorted.len());
        let mut face_edge_ids = vec![0u32; sorted.len()];
        let mut i = 0;
        while i < sorted.len() {
            let (lo, hi) = (sorted[i].0, sorted[i].1);
            let e = edges.len() as u32;
            edges.push([lo, hi]);
            while i < sorted.len() && (sorted[i].0, sorted[i].1) == (lo, hi) {
                let (_, _, f, k, forward) = sorted[i];
                uses.push(EdgeUse { face: f, forward });
                face_edge_ids[(face_offsets[f as usize] + u32::from(k)) as usize] = e;
                i += 1;
            }
            offsets.push(uses.len() as u32);
        }
        Self {
            edges,
            offsets,
            uses,
            face_offsets,
            face_edge_ids,
        }
    }

    /// The edge `[low, high]` (low < high), if present (binary search of the sorted edges).
    pub fn find(&self, a: u32, b: u32) -> Option<usize> {
        let key = [a.min(b), a.max(b)];
        self.edges.binary_search(&key).ok()
    }

    /// Renumber the vertices by `map` (old -> new index), which must be increasing on every
    /// vertex an edge uses (as [`super::TriMesh::compact`]'s is), so the edges stay sorted.
    pub fn renumber(&mut self, map: &[u32]) {
        for e in &mut self.edges {
            *e = e.map(|v| map[v as usize]);
        }
        debug_assert!(self.edges.windows(2).all(|w| w[0] < w[1]));
    }

    /// Edge indices of the sides of face `f`, side `k` running from corner `k` to `k + 1`.
    pub fn face_edges(&self, f: usize) -> &[u32] {
        &self.face_edge_ids[self.face_offsets[f] as usize..self.face_offsets[f + 1] as usize]
    }

    /// Faces using edge `e`.
    pub fn uses_of(&self, e: usize) -> &[EdgeUse] {
        &self.uses[self.offsets[e] as usize..self.offsets[e + 1] as usize]
    }

    /// Number of faces using edge `e`.
    pub fn valence(&self, e: usize) -> usize {
        (self.offsets[e + 1] - self.offsets[e]) as usize
    }

    /// Number of edges.
    pub fn len(&self) -> usize {
        self.edges.len()
    }

    /// True if there are no edges.
    pub fn is_empty(&self) -> bool {
        self.edges.is_empty()
    }
}
