//! Edge table of a polygon mesh: unique undirected edges and the faces using each, built by
//! sorting (no hash-map order reaches results).

use std::sync::atomic::{AtomicU32, Ordering};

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
    /// counting sort, and only each vertex's few sides are sorted by (higher vertex, side
    /// number), the side number growing with (face, side). The order is that of one global
    /// sort by (low, high, face, side), without its n log n. The buckets are sorted and the
    /// table filled in parallel over fixed ranges of vertices, each range writing its own
    /// slices (and the edge ids of its sides, each side held by exactly one range), so the
    /// table does not depend on the thread count.
    pub fn build<'a>(faces: impl Iterator<Item = &'a [u32]>) -> Self {
        // the corners of all faces in one array; side j runs from corner j to the next corner
        // of its face
        let mut corners: Vec<u32> = Vec::new();
        let mut face_offsets = vec![0u32];
        let mut side_face: Vec<u32> = Vec::new();
        for (f, face) in faces.enumerate() {
            corners.extend_from_slice(face);
            side_face.extend(std::iter::repeat_n(f as u32, face.len()));
            face_offsets.push(corners.len() as u32);
        }
        let end_of = |j: usize| {
            let f = side_face[j] as usize;
            let (lo, hi) = (face_offsets[f] as usize, face_offsets[f + 1] as usize);
            corners[if j + 1 == hi { lo } else { j + 1 }]
        };
        Self::from_sides(&corners, face_offsets.clone(), |j| side_face[j], end_of)
    }

    /// [`EdgeTable::build`] for triangles (the same table, without gathering the corners).
    pub fn from_triangles(triangles: &[[u32; 3]]) -> Self {
        let corners = triangles.as_flattened();
        let face_offsets: Vec<u32> = (0..=triangles.len() as u32).map(|f| 3 * f).collect();
        let end_of = |j: usize| corners[if j % 3 == 2 { j - 2 } else { j + 1 }];
        Self::from_sides(corners, face_offsets, |j| (j / 3) as u32, end_of)
    }

    /// The table of the sides `j` of `corners`, each running from `corners[j]` to
    /// `end_of(j)` on face `face_of(j)` (faces in order, `face_offsets` their first sides).
    fn from_sides(
        corners: &[u32],
        face_offsets: Vec<u32>,
        face_of: impl Fn(usize) -> u32 + Sync,
        end_of: impl Fn(usize) -> u32 + Sync,
    ) -> Self {
        use rayon::prelude::*;
        let ns = corners.len();
        let nv = corners.iter().map(|&v| v as usize + 1).max().unwrap_or(0);
        let mut start = vec![0u32; nv + 1];
        for j in 0..ns {
            start[corners[j].min(end_of(j)) as usize + 1] += 1;
        }
        for v in 0..nv {
            start[v + 1] += start[v];
        }
        // each bucket's sides as (high << 32 | side)
        let mut fill = start.clone();
        let mut sorted = vec![0u64; ns];
        for (j, &a) in corners.iter().enumerate() {
            let b = end_of(j);
            let at = &mut fill[a.min(b) as usize];
            sorted[*at as usize] = (u64::from(a.max(b)) << 32) | j as u64;
            *at += 1;
        }
        drop(fill);
        // vertex ranges, each its slice of `sorted`; per range, sort the buckets and count
        // the distinct edges
        let ranges: Vec<(usize, usize)> = (0..nv.div_ceil(VERTEX_CHUNK))
            .map(|c| (c * VERTEX_CHUNK, ((c + 1) * VERTEX_CHUNK).min(nv)))
            .collect();
        let counts: Vec<usize> = split_by(&mut sorted, &ranges, &start)
            .into_par_iter()
            .zip(&ranges)
            .map(|(part, &(v0, v1))| {
                let base = start[v0] as usize;
                let mut edges = 0;
                for v in v0..v1 {
                    let bucket = &mut part[start[v] as usize - base..start[v + 1] as usize - base];
                    bucket.sort_unstable();
                    edges += distinct_highs(bucket);
                }
                edges
            })
            .collect();
        let mut first_edge = Vec::with_capacity(ranges.len() + 1);
        first_edge.push(0usize);
        for c in &counts {
            first_edge.push(first_edge.last().copied().unwrap_or(0) + c);
        }
        let ne = first_edge.last().copied().unwrap_or(0);
        let mut edges = vec![[0u32; 2]; ne];
        let mut offsets = vec![0u32; ne + 1];
        let mut uses = vec![
            EdgeUse {
                face: 0,
                forward: false
            };
            ns
        ];
        // each side's edge, set where the side is filled in (each side by one range)
        let face_edge_ids: Vec<AtomicU32> = (0..ns).map(|_| AtomicU32::new(0)).collect();
        let edge_ranges: Vec<(usize, usize)> =
            first_edge.windows(2).map(|w| (w[0], w[1])).collect();
        let slot_ranges: Vec<(usize, usize)> = ranges
            .iter()
            .map(|&(v0, v1)| (start[v0] as usize, start[v1] as usize))
            .collect();
        let edge_parts = split_at_ranges(&mut edges, &edge_ranges);
        let offset_parts = split_at_ranges(&mut offsets[1..], &edge_ranges);
        let use_parts = split_at_ranges(&mut uses, &slot_ranges);
        edge_parts
            .into_par_iter()
            .zip(offset_parts)
            .zip(use_parts)
            .zip(&ranges)
            .enumerate()
            .for_each(|(c, (((es, os), us), &(v0, v1)))| {
                let (s0, e0) = (start[v0] as usize, first_edge[c]);
                let mut e = 0;
                for v in v0..v1 {
                    let (a, b) = (start[v] as usize, start[v + 1] as usize);
                    for i in a..b {
                        let key = sorted[i];
                        let (hi, j) = ((key >> 32) as u32, key as u32 as usize);
                        if i == a || (sorted[i - 1] >> 32) as u32 != hi {
                            es[e] = [v as u32, hi];
                            e += 1;
                        }
                        // the edge runs forward when its side starts at the lower vertex
                        us[i - s0] = EdgeUse {
                            face: face_of(j),
                            forward: corners[j] < hi,
                        };
                        face_edge_ids[j].store((e0 + e - 1) as u32, Ordering::Relaxed);
                        os[e - 1] = (i + 1) as u32;
                    }
                }
            });
        // every side is written once, by the range holding its lower vertex
        let face_edge_ids: Vec<u32> = face_edge_ids
            .into_iter()
            .map(AtomicU32::into_inner)
            .collect();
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

/// Vertices per parallel range of [`EdgeTable::build`] (fixed, so the split never depends on
/// the thread count).
const VERTEX_CHUNK: usize = 16_384;

/// Distinct high vertices in a sorted bucket of (high << 32 | side) keys.
fn distinct_highs(bucket: &[u64]) -> usize {
    let mut n = 0;
    let mut last = u64::MAX;
    for &k in bucket {
        if k >> 32 != last {
            n += 1;
            last = k >> 32;
        }
    }
    n
}

/// The slices of `sorted` holding the buckets of each vertex range.
fn split_by<'a>(
    sorted: &'a mut [u64],
    ranges: &[(usize, usize)],
    start: &[u32],
) -> Vec<&'a mut [u64]> {
    let slots: Vec<(usize, usize)> = ranges
        .iter()
        .map(|&(v0, v1)| (start[v0] as usize, start[v1] as usize))
        .collect();
    split_at_ranges(sorted, &slots)
}

/// `v` cut into the consecutive ranges `[a, b)` (which must tile a prefix of it, in order).
fn split_at_ranges<'a, T>(mut v: &'a mut [T], ranges: &[(usize, usize)]) -> Vec<&'a mut [T]> {
    let mut parts = Vec::with_capacity(ranges.len());
    let mut at = 0;
    for &(a, b) in ranges {
        debug_assert_eq!(a, at);
        let (head, tail) = std::mem::take(&mut v).split_at_mut(b - a);
        parts.push(head);
        v = tail;
        at = b;
    }
    parts
}
