//! Diffusion fused with evaporation, on 6-, 18- or 26-neighbour stencils.
//!
//! After Repenning's collaborative diffusion (A. Repenning, "Collaborative diffusion:
//! programming antiobjects", OOPSLA 2006): each neighbour n exchanges with the centre in
//! proportion to a per-neighbour coefficient, u' = (1 - e) [u + r sum_n c_n (u_n - u)], with
//! c_n = w_n / (1 + sum_m w_m), so that r = 1 with equal weights is the plain mean over the
//! stencil and its centre (the 3x3x3 mean of Jones 2010 / Physarealm for 26 neighbours).
//! Every exchange is symmetric, so with closed faces and e = 0 the total is conserved, and with
//! evaporation e it is scaled by exactly (1 - e) per step.

use super::grid::{Boundary, VoxelField};
use crate::sim::phase::Phase;
use crate::sim::registry::{SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Which neighbours exchange with a voxel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Stencil {
    /// 6 face neighbours.
    N6,
    /// 6 faces + 12 edges.
    N18,
    /// 6 faces + 12 edges + 8 corners (the 3x3x3 neighbourhood).
    #[default]
    N26,
}

crate::sim_params! {
/// `Diffuse(...)`: one diffusion + evaporation sweep of the voxel field per step.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Diffuse {
    /// Which neighbours exchange: N6, N18 or N26 [-].
    pub stencil: Stencil,
    /// Diffusion rate r in [0, 1]; 1 is the plain stencil mean [1].
    pub rate: f32,
    /// Relative weight of face neighbours [1].
    pub face: f32,
    /// Relative weight of edge neighbours [1].
    pub edge: f32,
    /// Relative weight of corner neighbours [1].
    pub corner: f32,
    /// Fraction evaporated per step, in [0, 1) (Jones 2010 dampT) [1/step].
    pub evaporation: f32,
}
}

impl Default for Diffuse {
    fn default() -> Self {
        Self {
            stencil: Stencil::N26,
            rate: 1.0,
            face: 1.0,
            edge: 1.0,
            corner: 1.0,
            evaporation: 0.1,
        }
    }
}

/// Per-class coefficients of one sweep.
#[derive(Debug, Clone, Copy)]
pub struct Coefficients {
    /// Coefficient of each face neighbour.
    pub face: f32,
    /// Coefficient of each edge neighbour.
    pub edge: f32,
    /// Coefficient of each corner neighbour.
    pub corner: f32,
    /// 1 - evaporation.
    pub keep: f32,
}

impl Diffuse {
    /// The coefficients c_n of the formula in the module docs.
    pub fn coefficients(&self) -> Coefficients {
        let (we, wc) = match self.stencil {
            Stencil::N6 => (0.0, 0.0),
            Stencil::N18 => (self.edge, 0.0),
            Stencil::N26 => (self.edge, self.corner),
        };
        let wf = self.face;
        let norm = 1.0 + 6.0 * wf + 12.0 * we + 8.0 * wc;
        Coefficients {
            face: self.rate * wf / norm,
            edge: self.rate * we / norm,
            corner: self.rate * wc / norm,
            keep: 1.0 - self.evaporation,
        }
    }
}

impl SimSystem for Diffuse {
    const NAME: &'static str = "Diffuse";
    const PHASE: Phase = Phase::Field;
    const DOC: &'static str =
        "Diffuses and evaporates the voxel field (Repenning's collaborative diffusion).";
    fn validate(&self) -> Result<(), SystemError> {
        if !(0.0..=1.0).contains(&self.rate) {
            return Err(SystemError::invalid("rate", "in [0, 1]", self.rate));
        }
        if !(0.0..1.0).contains(&self.evaporation) {
            return Err(SystemError::invalid(
                "evaporation",
                "in [0, 1)",
                self.evaporation,
            ));
        }
        for (n, w) in [
            ("face", self.face),
            ("edge", self.edge),
            ("corner", self.corner),
        ] {
            if !(w.is_finite() && w >= 0.0) {
                return Err(SystemError::invalid(n, "a weight >= 0", w));
            }
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        let c = self.coefficients();
        Ok(system(move |mut field: ResMut<VoxelField>| {
            field.diffuse(c)
        }))
    }
}

static ZEROS: [f32; 4096] = [0.0; 4096];

thread_local! {
    /// Per-thread scratch: the plane of [`pair_sums`] and the two rows of [`sweep_row`].
    static SCRATCH: std::cell::RefCell<Vec<f32>> = const { std::cell::RefCell::new(Vec::new()) };
}

impl VoxelField {
    /// One fused diffusion + evaporation sweep (see the module docs), then the domain mask.
    /// Parallel over z-planes; each output voxel is computed independently, so the result is
    /// the same for any thread count.
    pub fn diffuse(&mut self, c: Coefficients) {
        let [nx, ny, nz] = self.dims();
        let boundary = self.boundary();
        let plane = nx * ny;
        let src = std::mem::take(&mut self.data);
        let mut dst = std::mem::take(&mut self.back);
        let zeros_owned;
        let zeros: &[f32] = if nx <= ZEROS.len() {
            &ZEROS[..nx]
        } else {
            zeros_owned = vec![0.0; nx];
            &zeros_owned
        };
        let wide = crate::cpu::has_avx2();
        let sweep = PlaneSweep {
            src: &src,
            dims: [nx, ny, nz],
            boundary,
            zeros,
            c,
            wide,
        };
        dst.par_chunks_mut(plane)
            .enumerate()
            .for_each(|(z, out_plane)| {
                crate::cpu::without_subnormals(|| sweep.plane(z, out_plane))
            });
        self.data = dst;
        self.back = src;
        self.apply_mask();
    }
}

/// One sweep's source field and settings, shared by the planes it computes.
struct PlaneSweep<'a> {
    src: &'a [f32],
    dims: [usize; 3],
    boundary: Boundary,
    /// `nx` zeros: the rows outside an absorbing face.
    zeros: &'a [f32],
    c: Coefficients,
    wide: bool,
}

impl PlaneSweep<'_> {
    /// Output plane `z` into `out_plane`: the inner rows in strips ([`Planes::strip`]), the
    /// rows at the faces (or every row of a face plane or a periodic field) one by one.
    fn plane(&self, z: usize, out_plane: &mut [f32]) {
        let [nx, ny, nz] = self.dims;
        let (src, boundary, zeros, c, wide) =
            (self.src, self.boundary, self.zeros, self.c, self.wide);
        let plane = nx * ny;
        let row = |y: usize, dz: i64| -> Option<&[f32]> {
            let zz = wrap(z as i64 + dz, nz, boundary)?;
            let s = (y + ny * zz) * nx;
            Some(&src[s..s + nx])
        };
        SCRATCH.with(|cell| {
            let mut scratch = cell.borrow_mut();
            scratch.resize(plane + 2 * nx * STRIP_ROWS, 0.0);
            let (pz, rows) = scratch.split_at_mut(plane);
            // The pairs (y, z - 1) + (y, z + 1) of every row of the plane, once: each
            // is the two z-faces of row y and half the edges of rows y - 1 and y + 1.
            for y in 0..ny {
                let (lo, hi) = (row(y, -1).unwrap_or(zeros), row(y, 1).unwrap_or(zeros));
                pair_sums(&mut pz[y * nx..(y + 1) * nx], lo, hi, wide);
            }
            let pz = &*pz;
            // One output row with the rows it reads looked up one by one: any row of
            // any plane, under any boundary.
            let any_row = |y: usize, out: &mut [f32], rows: &mut [f32]| {
                let at = |dy: i64| wrap(y as i64 + dy, ny, boundary);
                let row2 = |dy: i64, dz: i64| row(at(dy)?, dz);
                let centre = row2(0, 0).expect("centre row exists");
                let faces = [row2(-1, 0), row2(1, 0), row2(0, -1), row2(0, 1)];
                let edges = [row2(-1, -1), row2(-1, 1), row2(1, -1), row2(1, 1)];
                let pz_row = |y: Option<usize>| y.map_or(zeros, |y| &pz[y * nx..(y + 1) * nx]);
                let pairs = [pz_row(at(-1)), pz_row(Some(y)), pz_row(at(1))];
                let sweep = Sweep {
                    c0: centre,
                    faces: &faces,
                    edges: &edges,
                    pairs,
                    zeros,
                    c,
                    boundary,
                    wide,
                };
                sweep_row(out, &sweep, rows);
            };
            let inner = boundary != Boundary::Periodic && z > 0 && z + 1 < nz && ny >= 3 && nx >= 3;
            if !inner {
                for (y, out) in out_plane.chunks_mut(nx).enumerate() {
                    any_row(y, out, rows);
                }
                return;
            }
            any_row(0, &mut out_plane[..nx], rows);
            any_row(ny - 1, &mut out_plane[(ny - 1) * nx..], rows);
            let planes = Planes {
                below: &src[(z - 1) * plane..z * plane],
                centre: &src[z * plane..(z + 1) * plane],
                above: &src[(z + 1) * plane..(z + 2) * plane],
                pairs: pz,
                nx,
            };
            let mut ya = 1;
            while ya + 1 < ny {
                let yb = (ya + STRIP_ROWS).min(ny - 1);
                planes.strip(
                    &mut out_plane[ya * nx..yb * nx],
                    ya,
                    yb,
                    rows,
                    c,
                    boundary,
                    wide,
                );
                ya = yb;
            }
        });
    }
}

/// Rows of a plane swept as one run of voxels by [`Planes::strip`]: their face and edge sums
/// stay in L1 (2 x 16 rows of 256 voxels are 32 KiB).
const STRIP_ROWS: usize = 16;

/// The three source planes around an inner plane (0 < z < nz - 1) of a field without periodic
/// faces, and the plane's z pair sums.
struct Planes<'a> {
    below: &'a [f32],
    centre: &'a [f32],
    above: &'a [f32],
    pairs: &'a [f32],
    nx: usize,
}

impl Planes<'_> {
    /// The output rows `ya..yb` (all with a row above and below in the plane) into `out`.
    ///
    /// Every voxel away from the x faces has all 26 neighbours, and then its row's
    /// [`interior_body`] formula reads only the rows above and below and the pair sums, at x - 1,
    /// x and x + 1: shifting by whole rows, the strip is one run of voxels through the same
    /// formula, without the per-row set-up (measured: a fifth of the sweep went into the
    /// per-row set-up and the two end voxels of each row). The end voxels, where the run
    /// wrapped to the neighbouring row, are then written by [`end_voxel`], the same
    /// arithmetic [`sweep_row`] does for them. Same bits as [`sweep_row`] row by row.
    #[allow(clippy::too_many_arguments)]
    fn strip(
        &self,
        out: &mut [f32],
        ya: usize,
        yb: usize,
        scratch: &mut [f32],
        c: Coefficients,
        boundary: Boundary,
        wide: bool,
    ) {
        let nx = self.nx;
        let (base, m) = (ya * nx, (yb - ya) * nx);
        let (fs, es) = scratch[..2 * m].split_at_mut(m);
        let z0 = self.centre;
        let c0 = &z0[base..base + m];
        let f = [
            &z0[base - nx..base - nx + m],
            &z0[base + nx..base + nx + m],
            c0,
            c0,
        ];
        let p = self.pairs;
        let pairs = [
            &p[base - nx..base - nx + m],
            &p[base..base + m],
            &p[base + nx..base + nx + m],
        ];
        // All four faces and four edge rows present: 6 faces, 12 edges, 8 corners.
        let k = (6.0, 12.0, 8.0);
        interior(out, c0, f, pairs, fs, es, c, k, wide);
        let closed = boundary == Boundary::Closed;
        for y in ya..yb {
            let (first, last) = (y * nx, y * nx + nx - 1);
            out[first - base] = self.end_voxel(first, first + 1, c, closed);
            out[last - base] = self.end_voxel(last, last - 1, c, closed);
        }
    }

    /// Voxel `i` at an x face of a row with all four face rows (its x neighbour in the row
    /// is `o`, the other one is outside): [`sweep_row`]'s end-voxel sums, term by term in the
    /// same order (faces (y-1), (y+1), (z-1), (z+1), then edges (y-1,z-1), (y-1,z+1),
    /// (y+1,z-1), (y+1,z+1)), so the same bits.
    #[inline]
    fn end_voxel(&self, i: usize, o: usize, c: Coefficients, closed: bool) -> f32 {
        let (z0, zm, zp, nx) = (self.centre, self.below, self.above, self.nx);
        // A row's sum over the x neighbours that exist, as `sweep_row` accumulates it.
        let side = |r: &[f32], j: usize| 0.0 + r[j];
        let (up, dn, oup, odn) = (i - nx, i + nx, o - nx, o + nx);
        let u = z0[i];
        let sf = side(z0, o) + z0[up] + z0[dn] + zm[i] + zp[i];
        let se = 0.0
            + side(z0, oup)
            + side(z0, odn)
            + side(zm, o)
            + side(zp, o)
            + zm[up]
            + zp[up]
            + zm[dn]
            + zp[dn];
        let sc = 0.0 + side(zm, oup) + side(zp, oup) + side(zm, odn) + side(zp, odn);
        // Closed faces count only the neighbours that exist; absorbing ones all 26.
        let (nf, ne, nc) = if closed {
            (5.0, 8.0, 4.0)
        } else {
            (6.0, 12.0, 8.0)
        };
        c.keep * (u + c.face * (sf - nf * u) + c.edge * (se - ne * u) + c.corner * (sc - nc * u))
    }
}

/// Neighbour index along one axis under the boundary policy; None when it falls outside.
#[inline]
fn wrap(i: i64, n: usize, b: Boundary) -> Option<usize> {
    if (0..n as i64).contains(&i) {
        Some(i as usize)
    } else if b == Boundary::Periodic {
        Some(i.rem_euclid(n as i64) as usize)
    } else {
        None
    }
}

/// `out[i] = a[i] + b[i]`.
#[inline(always)]
fn pair_sums_body(out: &mut [f32], a: &[f32], b: &[f32]) {
    for ((o, &a), &b) in out.iter_mut().zip(a).zip(b) {
        *o = a + b;
    }
}

crate::cpu::avx2_dispatch! {
    /// [`pair_sums_body`], 8 lanes wide where `wide` (AVX2, read once by the sweep).
    fn pair_sums(out: &mut [f32], a: &[f32], b: &[f32]; wide: bool) => pair_sums_body, if wide
}

/// The rows one output row of the sweep reads.
struct Sweep<'a> {
    /// The centre row.
    c0: &'a [f32],
    /// Rows at (dy, dz) = (-1,0), (1,0), (0,-1), (0,1); None = outside the grid.
    faces: &'a [Option<&'a [f32]>; 4],
    /// The four diagonal rows (-1,-1), (-1,1), (1,-1), (1,1).
    edges: &'a [Option<&'a [f32]>; 4],
    /// Pair sums (dz = -1) + (dz = +1) of the rows dy = -1, 0, +1 (zeros where dy is outside).
    pairs: [&'a [f32]; 3],
    zeros: &'a [f32],
    c: Coefficients,
    boundary: Boundary,
    wide: bool,
}

/// One output row; `scratch` holds two rows.
fn sweep_row(out: &mut [f32], s: &Sweep<'_>, scratch: &mut [f32]) {
    let nx = out.len();
    let (faces, edges, c, boundary) = (s.faces, s.edges, s.c, s.boundary);
    // Neighbours outside the grid: closed faces exchange nothing with them (they count as the
    // centre's own value), absorbing faces see zero. Missing rows are replaced by zeros and the
    // centre coefficient is corrected for the neighbours that really exchange.
    let present = |rows: &[Option<&[f32]>; 4]| rows.iter().filter(|r| r.is_some()).count() as f32;
    let (pf, pe) = (present(faces), present(edges));
    let (nf, ne, nc) = match boundary {
        Boundary::Closed => (2.0 + pf, 2.0 * pf + pe, 2.0 * pe),
        _ => (6.0, 12.0, 8.0),
    };
    let f: [&[f32]; 4] = faces.map(|r| &r.unwrap_or(s.zeros)[..nx]);
    let e: [&[f32]; 4] = edges.map(|r| &r.unwrap_or(s.zeros)[..nx]);
    let c0 = &s.c0[..nx];
    if nx >= 3 {
        let (fs, es) = scratch[..2 * nx].split_at_mut(nx);
        let k = (nf, ne, nc);
        interior(out, c0, f, s.pairs, fs, es, c, k, s.wide);
    }
    // The two end voxels of the row: x - 1 or x + 1 may fall outside.
    let ends: &[usize] = if nx == 1 { &[0] } else { &[0, nx - 1] };
    for &x in ends {
        let xm = wrap(x as i64 - 1, nx, boundary);
        let xp = wrap(x as i64 + 1, nx, boundary);
        let u = c0[x];
        // (value, exists) of row r at x-1 / x+1.
        let side = |r: &[f32], present: bool| -> (f32, f32) {
            let mut s = 0.0;
            let mut n = 0.0;
            for xi in [xm, xp].into_iter().flatten() {
                s += r[xi];
                n += 1.0;
            }
            if present { (s, n) } else { (0.0, 0.0) }
        };
        let (s0, n0) = side(c0, true);
        let mut sf = s0;
        let mut nfx = n0;
        let mut se = 0.0;
        let mut nex = 0.0;
        let mut sc = 0.0;
        let mut ncx = 0.0;
        for (r, p) in f.iter().zip(faces.iter().map(Option::is_some)) {
            if p {
                sf += r[x];
                nfx += 1.0;
                let (s, n) = side(r, true);
                se += s;
                nex += n;
            }
        }
        for (r, p) in e.iter().zip(edges.iter().map(Option::is_some)) {
            if p {
                se += r[x];
                nex += 1.0;
                let (s, n) = side(r, true);
                sc += s;
                ncx += n;
            }
        }
        let (nf, ne, nc) = match boundary {
            Boundary::Closed => (nfx, nex, ncx),
            _ => (6.0, 12.0, 8.0),
        };
        out[x] = c.keep
            * (u + c.face * (sf - nf * u) + c.edge * (se - ne * u) + c.corner * (sc - nc * u));
    }
}

crate::cpu::avx2_dispatch! {
    /// [`interior_body`], 8 lanes wide where `wide` (AVX2, read once by the sweep).
    fn interior(
        out: &mut [f32],
        c0: &[f32],
        f: [&[f32]; 4],
        pairs: [&[f32]; 3],
        fs: &mut [f32],
        es: &mut [f32],
        c: Coefficients,
        k: (f32, f32, f32);
        wide: bool
    ) => interior_body, if wide
}

/// The voxels 1 ..= nx - 2 of a row, whose x - 1 and x + 1 are in the row.
///
/// Sums of the four face rows (F) and four edge rows (E) at each x, then
///   faces   = c0[x-1] + c0[x+1] + F[x]
///   edges   = F[x-1] + F[x+1] + E[x]
///   corners = E[x-1] + E[x+1]
/// with F = (face y-1 + face y+1) + pair(y) and E = pair(y-1) + pair(y+1), the pairs being
/// the (z-1) + (z+1) sums shared by three rows (the same additions in the same order as summing
/// the eight rows per row, so the same bits). All loops run over equal-length slices, so they
/// vectorise without bounds checks (measured 3x faster than indexing the nine rows directly).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn interior_body(
    out: &mut [f32],
    c0: &[f32],
    f: [&[f32]; 4],
    pairs: [&[f32]; 3],
    fs: &mut [f32],
    es: &mut [f32],
    c: Coefficients,
    (nf, ne, nc): (f32, f32, f32),
) {
    let nx = out.len();
    let (f0, f1, pm, p0, pp) = (f[0], f[1], pairs[0], pairs[1], pairs[2]);
    let (f0, f1, pm, p0, pp) = (&f0[..nx], &f1[..nx], &pm[..nx], &p0[..nx], &pp[..nx]);
    for i in 0..nx {
        fs[i] = (f0[i] + f1[i]) + p0[i];
        es[i] = pm[i] + pp[i];
    }
    let n = nx - 2;
    let (cl, cm, cr) = (&c0[..n], &c0[1..n + 1], &c0[2..n + 2]);
    let (fl, fm, fr) = (&fs[..n], &fs[1..n + 1], &fs[2..n + 2]);
    let (el, em, er) = (&es[..n], &es[1..n + 1], &es[2..n + 2]);
    let o = &mut out[1..n + 1];
    for i in 0..n {
        let u = cm[i];
        let sf = cl[i] + cr[i] + fm[i];
        let se = fl[i] + fr[i] + em[i];
        let sc = el[i] + er[i];
        // Difference form u + c (s - n u): rounding errors do not bias the total the way
        // a precomputed centre weight 1 - sum(c n) would (measured: 1e-6 drift in 50 steps).
        o[i] = c.keep
            * (u + c.face * (sf - nf * u) + c.edge * (se - ne * u) + c.corner * (sc - nc * u));
    }
}
