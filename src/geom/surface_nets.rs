//! Naive surface nets (Gibson 1998, "Constrained elastic surface nets"): the iso level of a
//! scalar field sampled on a regular grid as an indexed triangle mesh.
//!
//! Every grid cell whose eight corners are not all on one side of the level gets one vertex per
//! sheet of the level within it ([`super::surface_nets_sheets`]: the crossed cube edges joined
//! face by face as marching cubes joins them, an ambiguous face by the asymptotic decider),
//! the mean of the points where the level crosses the sheet's edges (linear interpolation
//! along each edge); most cells hold one sheet, and then this is Gibson's one vertex per cell.
//! Every grid edge the level crosses gets one quad joining the vertices of its sheet in the
//! four cells around it, wound counter-clockwise seen from the outside; each quad is split
//! into two triangles along its shorter diagonal (the same rule as the mesh writers).
//!
//! Guarantees: the mesh is closed (every edge is used by an even number of triangles) when the
//! level set lies inside the grid; pad the grid with an outside layer ([`ScalarGrid::padded`])
//! when it may reach the grid's faces. With one vertex per sheet every vertex is one fan and
//! an edge joins two cells across one face along one sheet, so the mesh is a 2-manifold also
//! where a cell holds two pieces of the surface (two features closer than a cell, a face with
//! its inside corners on one diagonal); the one exception left is a face the level crosses
//! twice whose two crossings belong to one sheet in both cells beside it (e.g. two inside
//! samples on a face diagonal, joined across the face by the decider and nowhere else): the
//! two cells' vertices then share an edge of four triangles. Vertex order is z-major (then
//! y, then x, then sheet) and triangle order follows the grid edges, so the output does not
//! depend on the thread count. The cells are processed in parallel, one z layer per task.
//!
//! Written here rather than taken from the `fast-surface-nets` crate: that crate works on
//! compile-time shaped arrays of f32 positions and leaves the quads' winding to the caller,
//! while the isomesh and the trails picture need any grid size, f64 positions and closed,
//! outward-wound triangles.

use super::surface_nets_sheets::{CellKey, NO_SHEET, cell_sheets, edge_corners, edge_id};
use glam::DVec3;
use rayon::prelude::*;

/// Why a grid could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// The number of values is not the product of the dimensions.
    #[error("grid of {dims:?} samples needs {expected} values, got {got}")]
    Size {
        /// Samples along X, Y, Z.
        dims: [usize; 3],
        /// Product of the dimensions.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// The sample spacing is not a positive finite number.
    #[error("grid spacing must be > 0 and finite, got {0}")]
    Spacing(f64),
    /// A dimension has no sample.
    #[error("grid needs at least 1 sample along each axis, got {0:?}")]
    TooSmall([usize; 3]),
}

/// A scalar field sampled at the points `origin + (i, j, k) * spacing`, stored x fastest:
/// `values[i + nx * (j + ny * k)]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarGrid {
    origin: DVec3,
    spacing: f64,
    dims: [usize; 3],
    values: Vec<f32>,
}

impl ScalarGrid {
    /// A grid of `dims` samples `spacing` apart (model units), the first at `origin`.
    pub fn new(
        origin: DVec3,
        spacing: f64,
        dims: [usize; 3],
        values: Vec<f32>,
    ) -> Result<Self, GridError> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(GridError::Spacing(spacing));
        }
        if dims.contains(&0) {
            return Err(GridError::TooSmall(dims));
        }
        let expected = dims[0] * dims[1] * dims[2];
        if values.len() != expected {
            return Err(GridError::Size {
                dims,
                expected,
                got: values.len(),
            });
        }
        Ok(Self {
            origin,
            spacing,
            dims,
            values,
        })
    }
    /// Samples along X, Y, Z.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }
    /// Position of the first sample (model units).
    pub fn origin(&self) -> DVec3 {
        self.origin
    }
    /// Distance between neighbouring samples (model units).
    pub fn spacing(&self) -> f64 {
        self.spacing
    }
    /// The samples, x fastest.
    pub fn values(&self) -> &[f32] {
        &self.values
    }
    /// Linear index of sample `(i, j, k)`.
    #[inline]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }
    /// Position of sample `(i, j, k)`.
    #[inline]
    pub fn point(&self, i: usize, j: usize, k: usize) -> DVec3 {
        self.origin + DVec3::new(i as f64, j as f64, k as f64) * self.spacing
    }
    /// The same grid with one more layer of samples of `value` on every face (origin moved
    /// back by one spacing), so a level set reaching the faces closes on the new layer.
    pub fn padded(&self, value: f32) -> Self {
        Self::with_padding(self.origin, self.spacing, self.dims, &self.values, value)
            .expect("a valid grid pads to a valid grid")
    }
    /// The grid of [`ScalarGrid::new`] with one more layer of samples of `pad` on every face,
    /// copied once from `values` (origin moved back by one spacing).
    pub fn with_padding(
        origin: DVec3,
        spacing: f64,
        dims: [usize; 3],
        values: &[f32],
        pad: f32,
    ) -> Result<Self, GridError> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(GridError::Spacing(spacing));
        }
        if dims.contains(&0) {
            return Err(GridError::TooSmall(dims));
        }
        let [nx, ny, nz] = dims;
        if values.len() != nx * ny * nz {
            return Err(GridError::Size {
                dims,
                expected: nx * ny * nz,
                got: values.len(),
            });
        }
        let d = [nx + 2, ny + 2, nz + 2];
        let mut out = vec![pad; d[0] * d[1] * d[2]];
        for k in 0..nz {
            for j in 0..ny {
                let src = nx * (j + ny * k);
                let dst = 1 + d[0] * (j + 1 + d[1] * (k + 1));
                out[dst..dst + nx].copy_from_slice(&values[src..src + nx]);
            }
        }
        Ok(Self {
            origin: origin - DVec3::splat(spacing),
            spacing,
            dims: d,
            values: out,
        })
    }
}

/// Which side of the level is inside the surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inside {
    /// Values below the level are inside (signed distance fields).
    Below,
    /// Values above the level are inside (densities, attractant fields).
    Above,
}

/// An indexed triangle mesh of an iso level: positions in the grid's units, triangles
/// counter-clockwise seen from outside (`(b - a) x (c - a)` points out).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IsoSurface {
    /// Vertex positions (model units).
    pub positions: Vec<DVec3>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

impl IsoSurface {
    /// Enclosed volume by the divergence theorem (sum of signed tetrahedra from the origin);
    /// positive for a closed, outward-wound mesh.
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| self.positions[v as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }
    /// Sum of the triangle areas.
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| self.positions[v as usize]);
                0.5 * (b - a).cross(c - a).length()
            })
            .sum()
    }
}

/// No vertex in this cell.
const NONE: u32 = u32::MAX;

/// The triangulated iso level `iso` of `grid` (naive surface nets, see the module docs).
/// Samples equal to the level, and NaN samples, count as outside. A grid one sample thin along
/// an axis has no cell and gives an empty mesh.
pub fn surface_nets(grid: &ScalarGrid, iso: f32, inside: Inside) -> IsoSurface {
    let [nx, ny, nz] = grid.dims;
    if grid.dims.contains(&1) {
        return IsoSurface::default();
    }
    let (cx, cy, cz) = (nx - 1, ny - 1, nz - 1);
    let is_in = |v: f32| match inside {
        Inside::Below => v < iso,
        Inside::Above => v > iso,
    };
    let values = &grid.values;
    // cell vertices, one z layer of cells per task; local indices first
    let layer = cx * cy;
    let mut cell_vertex = vec![NONE; layer * cz];
    let mut cell_key = vec![0 as CellKey; layer * cz];
    let layers: Vec<Vec<DVec3>> = cell_vertex
        .par_chunks_mut(layer)
        .zip(cell_key.par_chunks_mut(layer))
        .enumerate()
        .map(|(k, (slots, keys))| {
            let mut out = Vec::new();
            for j in 0..cy {
                for i in 0..cx {
                    let mut val = [0f32; 8];
                    let mut mask = 0u8;
                    for (c, v) in val.iter_mut().enumerate() {
                        *v = values[grid.index(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2))];
                        if is_in(*v) {
                            mask |= 1 << c;
                        }
                    }
                    if mask == 0 || mask == 0xFF {
                        continue;
                    }
                    slots[i + cx * j] = out.len() as u32;
                    let key = super::surface_nets_sheets::cell_key(&val, mask, iso, is_in);
                    keys[i + cx * j] = key;
                    cell_vertices(&val, key, iso, grid.point(i, j, k), grid.spacing, &mut out);
                }
            }
            out
        })
        .collect();
    let mut offsets = Vec::with_capacity(layers.len());
    let mut total = 0u32;
    for l in &layers {
        offsets.push(total);
        total += l.len() as u32;
    }
    cell_vertex
        .par_chunks_mut(layer)
        .zip(offsets.par_iter())
        .for_each(|(slots, &off)| {
            for s in slots.iter_mut().filter(|s| **s != NONE) {
                *s += off;
            }
        });
    let positions: Vec<DVec3> = layers.into_iter().flatten().collect();
    // the vertex of the sheet of cell m holding its cube edge `edge`
    let cell = |m: [usize; 3], edge: usize| {
        let c = m[0] + cx * (m[1] + cy * m[2]);
        cell_vertex[c] + u32::from(cell_sheets(cell_key[c]).sheet_of_edge[edge])
    };
    // one quad per crossed grid edge, one z layer of grid points per task
    let tris: Vec<Vec<[u32; 3]>> = (0..nz)
        .into_par_iter()
        .map(|k| {
            let mut out = Vec::new();
            for j in 0..ny {
                for i in 0..nx {
                    let p = [i, j, k];
                    let here = is_in(values[grid.index(i, j, k)]);
                    for a in 0..3 {
                        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
                        // the edge from p along a, with the four cells around it
                        if p[a] + 1 >= grid.dims[a] || p[b] == 0 || p[c] == 0 {
                            continue;
                        }
                        if p[b] >= grid.dims[b] - 1 || p[c] >= grid.dims[c] - 1 {
                            continue;
                        }
                        let mut q = p;
                        q[a] += 1;
                        let there = is_in(values[grid.index(q[0], q[1], q[2])]);
                        if here == there {
                            continue;
                        }
                        // cells at (b, c) offsets (-1,-1), (0,-1), (0,0), (-1,0): counter-
                        // clockwise seen from +a, since b x c = a for cyclic (a, b, c)
                        let at = |db: usize, dc: usize| {
                            let mut m = p;
                            m[b] -= db;
                            m[c] -= dc;
                            cell(m, edge_id(a, db << b | dc << c))
                        };
                        let quad = [at(1, 1), at(0, 1), at(0, 0), at(1, 0)];
                        push_quad(&positions, quad, there, &mut out);
                    }
                }
            }
            out
        })
        .collect();
    IsoSurface {
        positions,
        triangles: tris.into_iter().flatten().collect(),
    }
}

/// The two triangles of the quad of cell vertices `quad` around one crossed edge, split along
/// its shorter diagonal; `reversed` (inside at the edge's far end: the outward normal points
/// back along the edge) flips the winding.
pub(super) fn push_quad(
    positions: &[DVec3],
    mut quad: [u32; 4],
    reversed: bool,
    out: &mut Vec<[u32; 3]>,
) {
    if reversed {
        quad.reverse();
    }
    let [q0, q1, q2, q3] = quad;
    let d02 = positions[q0 as usize].distance_squared(positions[q2 as usize]);
    let d13 = positions[q1 as usize].distance_squared(positions[q3 as usize]);
    if d02 <= d13 {
        out.push([q0, q1, q2]);
        out.push([q0, q2, q3]);
    } else {
        out.push([q0, q1, q3]);
        out.push([q1, q2, q3]);
    }
}

/// Offset of cell corner `c` (bit 0: +x, bit 1: +y, bit 2: +z) in cell units.
#[inline]
fn corner(c: usize) -> DVec3 {
    DVec3::new((c & 1) as f64, ((c >> 1) & 1) as f64, (c >> 2) as f64)
}

/// Pushes onto `out` the vertices of a crossed cell whose first corner lies at `base` (corner
/// values `val`, configuration `key`): one per sheet ([`cell_sheets`], in sheet order), the
/// mean of the points where the level crosses the sheet's edges (linear interpolation along
/// each edge).
pub(super) fn cell_vertices(
    val: &[f32; 8],
    key: CellKey,
    iso: f32,
    base: DVec3,
    spacing: f64,
    out: &mut Vec<DVec3>,
) {
    let sheets = cell_sheets(key);
    let mut sum = [DVec3::ZERO; 4];
    let mut n = [0u32; 4];
    for (id, &sheet) in sheets.sheet_of_edge.iter().enumerate() {
        if sheet == NO_SHEET {
            continue;
        }
        let (a, b) = edge_corners(id);
        let t = f64::from((iso - val[a]) / (val[b] - val[a]));
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.5
        };
        let pa = corner(a);
        sum[sheet as usize] += pa + (corner(b) - pa) * t;
        n[sheet as usize] += 1;
    }
    for s in 0..sheets.count as usize {
        out.push(base + sum[s] / f64::from(n[s]) * spacing);
    }
}
