//! The sheets of an iso level within one grid cell, for manifold surface nets.
//!
//! Naive surface nets give every crossed cell one vertex. Where two pieces of the surface pass
//! through one cell (a grid face with its inside corners on one diagonal and its outside
//! corners on the other, or a cell with inside corners only at opposite ends of a diagonal),
//! that one vertex joins both pieces, and the mesh is not a 2-manifold there: an edge of three
//! or four triangles, a vertex of two fans. Here each cell gets one vertex per sheet instead:
//! the crossed cube edges are joined face by face the way marching cubes joins them (Lorensen &
//! Cline 1987), on an ambiguous face the two edges around each inside corner (inside corners
//! kept apart, the rule of the standard marching cubes table), and each connected set of
//! crossed edges is one sheet. Every crossed grid edge then belongs to exactly one sheet in each
//! of its four cells, so its quad joins four well defined vertices, and the crossed edges of one
//! sheet form a single cycle around its vertex: one fan. A face is decided from its own four
//! corners alone, so the two cells sharing it agree (the consistency condition of the manifold
//! dual contouring of Schaefer, Ju & Warren, "Manifold dual contouring", IEEE TVCG 13 (2007)).
//!
//! Cube corners are numbered by their offset bits (bit 0: +x, bit 1: +y, bit 2: +z). A cube edge
//! runs from a corner `start` whose bit `axis` is 0 along `axis`; its id is
//! `4 * axis + (bit b of start) + 2 * (bit c of start)` with `(b, c) = (axis + 1, axis + 2) mod 3`.

use super::union_find::UnionFind;
use std::sync::OnceLock;

/// Marks a cube edge the level does not cross.
pub const NO_SHEET: u8 = u8::MAX;

/// The sheets of one corner configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellSheets {
    /// Number of sheets (0 to 4).
    pub count: u8,
    /// Sheet of each cube edge (by edge id), [`NO_SHEET`] when it is not crossed; sheets are
    /// numbered in the order of their smallest edge id.
    pub sheet_of_edge: [u8; 12],
}

/// Id of the cube edge from corner `start` (bit `axis` clear) along `axis`.
#[inline]
pub fn edge_id(axis: usize, start: usize) -> usize {
    let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
    4 * axis + ((start >> b) & 1) + 2 * ((start >> c) & 1)
}

/// Start corner and axis of cube edge `id`.
#[inline]
pub fn edge_corners(id: usize) -> (usize, usize) {
    let axis = id / 4;
    let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
    let start = ((id & 1) << b) | (((id >> 1) & 1) << c);
    (start, start | 1 << axis)
}

/// A cell's configuration: its inside corners (`mask`, bit per corner) and, per face `2 f +
/// side` (the face normal to axis `f` at offset `side`), a bit set when the face is ambiguous
/// and its inside corners are joined across it: `mask | faces << 8`.
pub type CellKey = u16;

/// The configuration of a cell of corner values `val` (inside corners the bits of `mask`, the
/// level `iso`, `is_in` the inside test), deciding its ambiguous faces by the asymptotic
/// decider.
pub fn cell_key(val: &[f32; 8], mask: u8, iso: f32, is_in: impl Fn(f32) -> bool) -> CellKey {
    let mut faces = 0u16;
    for f in 0..3 {
        let (u, v) = ((f + 1) % 3, (f + 2) % 3);
        for side in 0..2usize {
            let c = |iu: usize, iv: usize| side << f | iu << u | iv << v;
            let (a, b, cc, d) = (c(0, 0), c(1, 0), c(0, 1), c(1, 1));
            let ins = |k: usize| (mask >> k) & 1 != 0;
            // ambiguous: the corners of each diagonal alike, the two diagonals unlike
            if ins(a) != ins(d) || ins(b) != ins(cc) || ins(a) == ins(b) {
                continue;
            }
            let [fa, fb, fc, fd] = [a, b, cc, d].map(|k| f64::from(val[k]) - f64::from(iso));
            let denominator = fa + fd - fb - fc;
            let saddle = if denominator != 0.0 {
                (fa * fd - fb * fc) / denominator
            } else {
                0.0
            };
            if is_in((saddle + f64::from(iso)) as f32) {
                faces |= 1 << (2 * f + side);
            }
        }
    }
    CellKey::from(mask) | faces << 8
}

/// The sheets of the cell of configuration `key` ([`cell_key`]).
pub fn cell_sheets(key: CellKey) -> &'static CellSheets {
    static TABLE: OnceLock<Vec<CellSheets>> = OnceLock::new();
    &TABLE.get_or_init(|| (0..=u16::MAX >> 2).map(sheets_of).collect())[key as usize]
}

/// The table entry of `key`, built from the face rule of the module docs.
fn sheets_of(key: CellKey) -> CellSheets {
    let mask = (key & 0xFF) as u8;
    let inside = |c: usize| (mask >> c) & 1 != 0;
    let crossed = |id: usize| {
        let (a, b) = edge_corners(id);
        inside(a) != inside(b)
    };
    let mut sets = UnionFind::new(12);
    for f in 0..3 {
        let (u, v) = ((f + 1) % 3, (f + 2) % 3);
        for side in 0..2usize {
            let corner = |iu: usize, iv: usize| side << f | iu << u | iv << v;
            // the face's edges: along u at iv = 0, 1; along v at iu = 0, 1
            let along_u = |iv: usize| edge_id(u, corner(0, iv));
            let along_v = |iu: usize| edge_id(v, corner(iu, 0));
            let edges = [along_u(0), along_u(1), along_v(0), along_v(1)];
            let cut: Vec<usize> = edges.into_iter().filter(|&e| crossed(e)).collect();
            match cut.len() {
                2 => sets.union(cut[0] as u32, cut[1] as u32),
                4 => {
                    // inside corners on one diagonal: join the two edges at each inside corner
                    // (kept apart) or at each outside corner (joined across the face)
                    let joined = (key >> (8 + 2 * f + side)) & 1 != 0;
                    for (iu, iv) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        if inside(corner(iu, iv)) != joined {
                            sets.union(along_u(iv) as u32, along_v(iu) as u32);
                        }
                    }
                }
                _ => {}
            }
        }
    }
    let mut out = CellSheets {
        count: 0,
        sheet_of_edge: [NO_SHEET; 12],
    };
    let mut root_sheet = [NO_SHEET; 12];
    for id in (0..12).filter(|&e| crossed(e)) {
        let root = sets.find(id as u32) as usize;
        if root_sheet[root] == NO_SHEET {
            root_sheet[root] = out.count;
            out.count += 1;
        }
        out.sheet_of_edge[id] = root_sheet[root];
    }
    out
}
