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
    pub fn build<'a>(faces: impl Iterator<Item = &'a [u32]>) -> Self {
        let mut keyed: Vec<(u64, u32, u8, bool)> = Vec::new();
        let mut face_offsets = vec![0u32];
        for (f, face) in faces.enumerate() {
            let n = face.len();
            face_offsets.push(face_offsets[f] + n as u32);
            for k in 0..n {
                let (a, b) = (face[k], face[(k + 1) % n]);
                let (lo, hi, forward) = if a < b { (a, b, true) } else { (b, a, false) };
                keyed.push((
                    u64::from(lo) << 32 | u64::from(hi),
                    f as u32,
                    k as u8,
                    forward,
                ));
            }
        }
        keyed.sort_unstable();
        let mut edges = Vec::new();
        let mut offsets = vec![0u32];
        let mut uses = Vec::with_capacity(keyed.len());
        let mut face_edge_ids = vec![0u32; keyed.len()];
        let mut i = 0;
        while i < keyed.len() {
            let key = keyed[i].0;
            let e = edges.len() as u32;
            edges.push([(key >> 32) as u32, key as u32]);
            while i < keyed.len() && keyed[i].0 == key {
                let (_, f, k, forward) = keyed[i];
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
