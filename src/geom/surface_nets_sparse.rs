//! Naive surface nets (Gibson 1998, "Constrained elastic surface nets") on a sparse grid: only
//! the blocks of [`BLOCK`]^3 cells the caller lists are sampled, so a thin feature (a 4 mm shell
//! over several square metres) costs samples in proportion to its band, not to its bounding box.
//!
//! The grid is the infinite lattice `origin + (i, j, k) * spacing`; block `[bx, by, bz]` owns the
//! samples and cells whose indices divided (floor) by [`BLOCK`] give its key. The caller fills
//! each listed block's `(BLOCK + 1)^3` samples (its own and the first layer of its +x, +y, +z
//! neighbours, x fastest); a sample is a pure function of its position, so a sample two blocks
//! share gets the same value from both. Samples of unlisted blocks count as outside. The mesh is
//! that of [`super::surface_nets`] on the same samples: one vertex per sheet of each cell whose
//! corners are not all on one side (the mean of the sheet's edge crossings), one quad per
//! crossed grid edge, split along its shorter diagonal, counter-clockwise seen from outside.
//!
//! The caller's guarantee: every cell the level crosses lies in a listed block (list every block
//! within one cell of the level set, e.g. every block within the field's narrow band). Then the
//! mesh is closed and, as for the dense grid, a 2-manifold also where two features come closer
//! than a cell.
//!
//! Blocks are processed in parallel, each on its own; vertices come block by block in the order
//! of the list, then z-major within a block, and triangles likewise, so the output does not
//! depend on the thread count. Memory beyond the output is one block of samples per thread
//! and, per block, its crossed cells and edges.

use super::surface_nets::{Inside, IsoSurface, cell_vertices, push_quad};
use super::surface_nets_sheets::{CellKey, NO_SHEET, cell_key, cell_sheets, edge_id};
use glam::DVec3;
use rayon::prelude::*;
use std::collections::HashMap;

/// Cells along each axis of a block [cells].
pub const BLOCK: usize = 16;
/// Samples along each axis of a block's sample box: its own and one layer of its neighbours'.
pub const BLOCK_SAMPLES: usize = BLOCK + 1;

/// A block's key: its index along X, Y, Z (sample index divided by [`BLOCK`], rounded down).
pub type BlockKey = [i32; 3];

/// The sparse grid: lattice origin and spacing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SparseLattice {
    /// Position of sample (0, 0, 0) (model units).
    pub origin: DVec3,
    /// Distance between neighbouring samples (model units).
    pub spacing: f64,
}

impl SparseLattice {
    /// Position of sample `(i, j, k)`.
    #[inline]
    pub fn point(&self, i: i64, j: i64, k: i64) -> DVec3 {
        self.origin + DVec3::new(i as f64, j as f64, k as f64) * self.spacing
    }
    /// First sample index of block `key` along each axis.
    #[inline]
    pub fn block_start(key: BlockKey) -> [i64; 3] {
        key.map(|b| i64::from(b) * BLOCK as i64)
    }
    /// Key of the block owning sample index `s` along each axis.
    #[inline]
    pub fn block_of(s: [i64; 3]) -> BlockKey {
        s.map(|v| v.div_euclid(BLOCK as i64) as i32)
    }
}

/// Index of sample `(i, j, k)` in a block's sample box (x fastest).
#[inline]
pub fn sample_index(i: usize, j: usize, k: usize) -> usize {
    i + BLOCK_SAMPLES * (j + BLOCK_SAMPLES * k)
}

/// What one block found in its first pass.
#[derive(Default)]
struct BlockCells {
    /// Local indices (`i + BLOCK * (j + BLOCK * k)`) of the crossed cells, ascending.
    cells: Vec<u16>,
    /// Per crossed cell, its first vertex in `positions` (one per sheet follow).
    first: Vec<u32>,
    /// Per crossed cell, its configuration.
    keys: Vec<CellKey>,
    /// Their vertices.
    positions: Vec<DVec3>,
    /// Crossed edges: local sample index (as for cells) << 3 | axis << 1 | inside at the far end.
    edges: Vec<u32>,
}

/// One block: fill its samples with `fill`, then its crossed cells (with vertices) and edges.
fn block_cells(
    lattice: &SparseLattice,
    key: BlockKey,
    values: &[f32],
    is_in: impl Fn(f32) -> bool,
    iso: f32,
) -> BlockCells {
    let start = SparseLattice::block_start(key);
    let mut out = BlockCells::default();
    for k in 0..BLOCK {
        for j in 0..BLOCK {
            for i in 0..BLOCK {
                let mut val = [0f32; 8];
                let mut mask = 0u8;
                for (c, v) in val.iter_mut().enumerate() {
                    *v = values[sample_index(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2))];
                    if is_in(*v) {
                        mask |= 1 << c;
                    }
                }
                let here = mask & 1 != 0;
                // the three edges from this sample along +x, +y, +z
                // corners 1, 2 and 4 are the +x, +y, +z neighbours (mask bits 1 << c)
                for (a, bit) in [1u8 << 1, 1 << 2, 1 << 4].into_iter().enumerate() {
                    let there = mask & bit != 0;
                    if here != there {
                        let local = (i + BLOCK * (j + BLOCK * k)) as u32;
                        out.edges
                            .push(local << 3 | (a as u32) << 1 | u32::from(there));
                    }
                }
                if mask == 0 || mask == 0xFF {
                    continue;
                }
                out.cells.push((i + BLOCK * (j + BLOCK * k)) as u16);
                out.first.push(out.positions.len() as u32);
                let config = cell_key(&val, mask, iso, &is_in);
                out.keys.push(config);
                let p = lattice.point(
                    start[0] + i as i64,
                    start[1] + j as i64,
                    start[2] + k as i64,
                );
                cell_vertices(&val, config, iso, p, lattice.spacing, &mut out.positions);
            }
        }
    }
    out
}

/// The triangulated iso level `iso` of the field `fill` gives on the listed `blocks` (sparse
/// naive surface nets, see the module docs). `fill(n, key, values)` writes block `n`'s
/// `(BLOCK + 1)^3` samples ([`sample_index`] order, `values` arrives filled with garbage).
/// Samples equal to the level, and NaN samples, count as outside; duplicate keys are ignored
/// after the first.
pub fn sparse_surface_nets(
    lattice: &SparseLattice,
    blocks: &[BlockKey],
    fill: impl Fn(usize, BlockKey, &mut [f32]) + Sync,
    iso: f32,
    inside: Inside,
) -> IsoSurface {
    let is_in = move |v: f32| match inside {
        Inside::Below => v < iso,
        Inside::Above => v > iso,
    };
    let mut slot: HashMap<BlockKey, usize> = HashMap::with_capacity(blocks.len());
    for (n, &key) in blocks.iter().enumerate() {
        slot.entry(key).or_insert(n);
    }
    let first = |n: usize| slot.get(&blocks[n]) == Some(&n);
    let found: Vec<BlockCells> = (0..blocks.len())
        .into_par_iter()
        .map_init(
            || vec![0f32; BLOCK_SAMPLES.pow(3)],
            |values, n| {
                if !first(n) {
                    return BlockCells::default();
                }
                fill(n, blocks[n], values);
                block_cells(lattice, blocks[n], values, is_in, iso)
            },
        )
        .collect();
    let mut offsets = Vec::with_capacity(found.len());
    let mut total = 0u32;
    for b in &found {
        offsets.push(total);
        total += b.positions.len() as u32;
    }
    let positions: Vec<DVec3> = found
        .iter()
        .flat_map(|b| b.positions.iter().copied())
        .collect();
    // the vertex of the sheet holding cube edge `edge` of the cell at global cell index `c`,
    // if its block found the cell
    let vertex = |c: [i64; 3], edge: usize| -> Option<u32> {
        let key = SparseLattice::block_of(c);
        let n = *slot.get(&key)?;
        let s = SparseLattice::block_start(key);
        let local =
            ((c[0] - s[0]) + BLOCK as i64 * ((c[1] - s[1]) + BLOCK as i64 * (c[2] - s[2]))) as u16;
        let b = &found[n];
        let at = b.cells.binary_search(&local).ok()?;
        let sheet = cell_sheets(b.keys[at]).sheet_of_edge[edge];
        (sheet != NO_SHEET).then(|| offsets[n] + b.first[at] + u32::from(sheet))
    };
    let tris: Vec<Vec<[u32; 3]>> = (0..found.len())
        .into_par_iter()
        .map(|n| {
            let s = SparseLattice::block_start(blocks[n]);
            let mut out = Vec::with_capacity(2 * found[n].edges.len());
            for &e in &found[n].edges {
                let local = (e >> 3) as usize;
                let a = ((e >> 1) & 3) as usize;
                let there = e & 1 != 0;
                let p = [
                    s[0] + (local % BLOCK) as i64,
                    s[1] + ((local / BLOCK) % BLOCK) as i64,
                    s[2] + (local / (BLOCK * BLOCK)) as i64,
                ];
                let (b, c) = ((a + 1) % 3, (a + 2) % 3);
                // cells at (b, c) offsets (-1,-1), (0,-1), (0,0), (-1,0): counter-clockwise seen
                // from +a, since b x c = a for cyclic (a, b, c)
                let at = |db: i64, dc: i64| {
                    let mut m = p;
                    m[b] -= db;
                    m[c] -= dc;
                    vertex(m, edge_id(a, (db as usize) << b | (dc as usize) << c))
                };
                let (Some(q0), Some(q1), Some(q2), Some(q3)) =
                    (at(1, 1), at(0, 1), at(0, 0), at(1, 0))
                else {
                    // a cell outside the listed blocks: the caller's guarantee is broken
                    debug_assert!(false, "crossed edge next to an unlisted block");
                    continue;
                };
                push_quad(&positions, [q0, q1, q2, q3], there, &mut out);
            }
            out
        })
        .collect();
    IsoSurface {
        positions,
        triangles: tris.into_iter().flatten().collect(),
    }
}
