//! `Isomesh(...)`: shell and ribs fused into one closed mesh for fabrication and rendering.
//!
//! One signed-distance field on a regular grid: the shell as its unsigned distance minus half
//! its thickness (a slab of that thickness with rounded rims), the ribs as capsules (distance
//! to each segment minus the rib radius), joined by the polynomial smooth minimum of Quilez
//! ("Smooth minimum", iquilezles.org, 2013), and polygonised by naive surface nets
//! ([`crate::geom::surface_nets`]) at level 0.
//!
//! The grid is sparse ([`crate::geom::surface_nets_sparse`]): only blocks of 16^3 cells whose
//! centre lies within a primitive's band (the largest offset plus the blend radius plus two
//! samples) plus the block's half diagonal are listed, found by rasterising every triangle's
//! and segment's grown box into block keys; each block's samples take the smallest distance of
//! the primitives that reach it, a triangle visiting only the samples within the band of its
//! plane. Distances are clamped to the bands, so a sample is a function of its position alone
//! and the field and the mesh are identical on any thread count. A 4 mm shell over square
//! metres costs samples in proportion to its area; memory is that of the mesh plus one block of
//! samples per thread. A band above `max_samples` samples is refused with a spacing that fits.
//!
//! The rib lines are the [`OrnamentNetwork`] of the bodies stage when one ran; without it the
//! isomesh is the thickened shell alone.

use super::PolyMesh;
use super::metrics::{area, topology};
use super::quad::smooth::closest_point_on_triangle;
use crate::bodies::OrnamentNetwork;
use crate::geom::surface_nets_sparse::{
    BLOCK, BLOCK_SAMPLES, BlockKey, SparseLattice, sample_index, sparse_surface_nets,
};
use crate::geom::{GridError, Inside};
use crate::io::face_mesh::FaceMesh;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Fault, Phase, Progress};
use bevy_ecs::prelude::*;
use glam::DVec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;

crate::sim_params! {
/// Parameters of `Isomesh`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Isomesh {
    /// Shell thickness; the surface is offset by half of it to each side (the default is the
    /// structure stage's fibreglass shell) [m].
    pub thickness: f64,
    /// Grid sample spacing; 0 picks a third of the thinnest feature, min(thickness, 2 x rib
    /// radius) / 3 [m].
    pub spacing: f64,
    /// Blend radius of the smooth union of shell and ribs, as a multiple of the rib radius;
    /// 0 gives the sharp union [x rib radius].
    pub blend: f64,
    /// Largest narrow band (sampled blocks x 16^3 samples, about 10 ns each); a larger one is
    /// refused with a spacing that fits [samples].
    pub max_samples: u64,
    /// Also write `isomesh.stl` (binary, 50 bytes a triangle) beside `isomesh.glb` (indexed,
    /// about 20 bytes a triangle) [-].
    pub stl: bool,
}
}

impl Default for Isomesh {
    fn default() -> Self {
        Self {
            thickness: 0.004,
            spacing: 0.0,
            blend: 0.5,
            max_samples: 2_000_000_000,
            stl: true,
        }
    }
}

/// Why no isomesh could be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IsomeshError {
    /// The shell mesh has no face.
    #[error("the shell mesh has no face")]
    EmptyShell,
    /// The grid would exceed the sample budget.
    #[error(
        "isomesh band of about {samples} samples at spacing {spacing} m exceeds max_samples = {max}; \
         use spacing >= {fits:.3e} m or raise max_samples"
    )]
    Budget {
        /// Samples of the narrow band (blocks x 16^3, or the band's volume over spacing^3).
        samples: u64,
        /// Spacing asked for [m].
        spacing: f64,
        /// The budget [samples].
        max: u64,
        /// A spacing whose band about fits the budget [m].
        fits: f64,
    },
    /// The grid could not be built.
    #[error(transparent)]
    Grid(#[from] GridError),
}

/// What the isomesh measured (the `isomesh` section of summary.json).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct IsomeshReport {
    /// Grid sample spacing [m].
    pub spacing: f64,
    /// Samples along X, Y, Z of the lattice's bounding box (most of it is never sampled).
    pub grid: [usize; 3],
    /// Blocks of 16^3 cells sampled (those within the narrow band).
    pub blocks: usize,
    /// Samples computed: (16 + 1)^3 per block.
    pub samples: u64,
    /// Rib segments fused with the shell.
    pub rib_segments: usize,
    /// Rib radius [m].
    pub rib_radius: f64,
    /// Vertices of the mesh.
    pub vertices: usize,
    /// Triangles of the mesh.
    pub triangles: usize,
    /// Surface area [m^2].
    pub area: f64,
    /// Enclosed volume [m^3].
    pub volume: f64,
    /// Connected pieces.
    pub components: usize,
    /// Edges used by one triangle (0 when watertight).
    pub boundary_edges: usize,
    /// Edges used by three or more triangles.
    pub nonmanifold_edges: usize,
    /// Vertices whose triangles do not form one fan.
    pub nonmanifold_vertices: usize,
    /// Euler characteristic V - E + F.
    pub euler: i64,
    /// Closed, manifold and in one piece.
    pub one_closed_piece: bool,
    /// Time taken [s].
    pub seconds: f64,
}

/// The fused mesh of the last `Isomesh` stage, with its report.
#[derive(Resource, Debug, Clone)]
pub struct ShellIsomesh {
    /// Triangles, counter-clockwise outside [m].
    pub mesh: PolyMesh,
    /// What was measured.
    pub report: IsomeshReport,
    /// Whether `isomesh.stl` is written too.
    pub stl: bool,
}

/// Capsules of one radius around straight segments [m].
#[derive(Debug, Clone, Copy)]
pub struct Ribs<'a> {
    /// Segment end points [m].
    pub segments: &'a [[DVec3; 2]],
    /// Capsule radius [m].
    pub radius: f64,
}

impl Ribs<'_> {
    /// No ribs.
    pub const NONE: Ribs<'static> = Ribs {
        segments: &[],
        radius: 0.0,
    };
}

/// Polynomial smooth minimum of `a` and `b` with blend radius `k` (Quilez, "Smooth minimum",
/// 2013): `min(a, b) - h^2 k / 4` with `h = max(k - |a - b|, 0) / k`; the plain minimum for
/// `k <= 0` or `|a - b| >= k`.
pub fn smooth_min(a: f32, b: f32, k: f32) -> f32 {
    if k <= 0.0 {
        return a.min(b);
    }
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// Distance from `p` to the segment `a b`.
fn segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// One primitive's samples in a block: the smallest distance so far, per sample.
/// `start` is the block's first sample index, `lo`/`hi` the primitive's box grown by its band.
fn sample_range(
    lattice: &SparseLattice,
    start: [i64; 3],
    lo: DVec3,
    hi: DVec3,
) -> [std::ops::Range<usize>; 3] {
    std::array::from_fn(|a| {
        let o = lattice.origin[a] + start[a] as f64 * lattice.spacing;
        let first = ((lo[a] - o) / lattice.spacing).ceil().max(0.0) as usize;
        let last = (((hi[a] - o) / lattice.spacing).floor() + 1.0).clamp(0.0, BLOCK_SAMPLES as f64)
            as usize;
        first..last.max(first)
    })
}

/// Lowers `values` (a block's samples) to the distance to triangle `t` wherever it is smaller,
/// visiting only the samples within `band` of the triangle's plane inside its grown box: per
/// column along the axis the normal is steepest on, the interval where |n . (q - a)| <= band.
fn visit_triangle(
    lattice: &SparseLattice,
    start: [i64; 3],
    t: &[DVec3; 3],
    band: f64,
    values: &mut [f32],
) {
    let [a, b, c] = *t;
    let grow = DVec3::splat(band);
    let range = sample_range(
        lattice,
        start,
        a.min(b).min(c) - grow,
        a.max(b).max(c) + grow,
    );
    if range.iter().any(|r| r.is_empty()) {
        return;
    }
    let n = (b - a).cross(c - a);
    let h = lattice.spacing;
    let at = |i: [usize; 3]| {
        lattice.point(
            start[0] + i[0] as i64,
            start[1] + i[1] as i64,
            start[2] + i[2] as i64,
        )
    };
    let mut visit = |i: [usize; 3]| {
        let q = at(i);
        let d = q.distance(closest_point_on_triangle(q, a, b, c)) as f32;
        let s = &mut values[sample_index(i[0], i[1], i[2])];
        if d < *s {
            *s = d;
        }
    };
    if n.length() <= 1e-300 || n.length().is_nan() {
        for k in range[2].clone() {
            for j in range[1].clone() {
                for i in range[0].clone() {
                    visit([i, j, k]);
                }
            }
        }
        return;
    }
    let n = n.normalize();
    let m = (0..3)
        .max_by(|&x, &y| n[x].abs().total_cmp(&n[y].abs()))
        .unwrap_or(2);
    let (u, v) = ((m + 1) % 3, (m + 2) % 3);
    let om = lattice.origin[m] + start[m] as f64 * h;
    for iu in range[u].clone() {
        for iv in range[v].clone() {
            let mut idx = [0usize; 3];
            idx[u] = iu;
            idx[v] = iv;
            let q = at(idx);
            let s0 = n[u] * (q[u] - a[u]) + n[v] * (q[v] - a[v]);
            let z0 = a[m] + (-band - s0) / n[m];
            let z1 = a[m] + (band - s0) / n[m];
            let (z0, z1) = (z0.min(z1), z0.max(z1));
            let first = ((z0 - om) / h).ceil().max(range[m].start as f64) as usize;
            let last = (((z1 - om) / h).floor() + 1.0).clamp(0.0, range[m].end as f64) as usize;
            for im in first..last {
                idx[m] = im;
                visit(idx);
            }
        }
    }
}

/// Lowers `values` to the distance to the segment `s` within its box grown by `band`.
fn visit_segment(
    lattice: &SparseLattice,
    start: [i64; 3],
    s: &[DVec3; 2],
    band: f64,
    values: &mut [f32],
) {
    let grow = DVec3::splat(band);
    let range = sample_range(lattice, start, s[0].min(s[1]) - grow, s[0].max(s[1]) + grow);
    for k in range[2].clone() {
        for j in range[1].clone() {
            for i in range[0].clone() {
                let q = lattice.point(
                    start[0] + i as i64,
                    start[1] + j as i64,
                    start[2] + k as i64,
                );
                let d = segment_distance(q, s[0], s[1]) as f32;
                let v = &mut values[sample_index(i, j, k)];
                if d < *v {
                    *v = d;
                }
            }
        }
    }
}

/// Every block whose sample box may come within `band` of a primitive (its centre within
/// `band` plus the box's half diagonal), with the primitives that reach it: the blocks in
/// z-major key order and, per block, its primitives ascending (`starts[n]..starts[n + 1]`).
fn blocks_of(
    lattice: &SparseLattice,
    count: usize,
    bounds: impl Fn(usize) -> (DVec3, DVec3, f64) + Sync,
    dist: impl Fn(usize, DVec3) -> f64 + Sync,
) -> (Vec<BlockKey>, Vec<u32>, Vec<u32>) {
    let h = lattice.spacing;
    let reach = 0.5 * 3f64.sqrt() * BLOCK as f64 * h;
    let mut pairs: Vec<(BlockKey, u32)> = (0..count)
        .into_par_iter()
        .flat_map_iter(|n| {
            let (lo, hi, band) = bounds(n);
            let key = |p: DVec3, round: fn(f64) -> f64| {
                let s: [i64; 3] =
                    std::array::from_fn(|a| round((p[a] - lattice.origin[a]) / h) as i64);
                SparseLattice::block_of(s)
            };
            let (k0, k1) = (
                key(lo - DVec3::splat(band), f64::floor),
                key(hi + DVec3::splat(band), f64::ceil),
            );
            let mut out = Vec::new();
            for bz in k0[2]..=k1[2] {
                for by in k0[1]..=k1[1] {
                    for bx in k0[0]..=k1[0] {
                        let s = SparseLattice::block_start([bx, by, bz]);
                        let half = 0.5 * BLOCK as f64;
                        let centre = lattice.point(s[0], s[1], s[2]) + DVec3::splat(half * h);
                        if dist(n, centre) <= band + reach {
                            out.push(([bx, by, bz], n as u32));
                        }
                    }
                }
            }
            out
        })
        .collect();
    pairs.par_sort_unstable_by_key(|&(k, n)| (k[2], k[1], k[0], n));
    pairs.dedup();
    let mut keys = Vec::new();
    let mut starts = Vec::new();
    let mut prims = Vec::with_capacity(pairs.len());
    for (i, &(k, n)) in pairs.iter().enumerate() {
        if i == 0 || pairs[i - 1].0 != k {
            keys.push(k);
            starts.push(prims.len() as u32);
        }
        prims.push(n);
    }
    starts.push(prims.len() as u32);
    (keys, starts, prims)
}

/// The spacing `p` asks for (resolving 0 to a third of the thinnest feature) [m].
pub fn spacing(p: &Isomesh, rib_radius: f64) -> f64 {
    if p.spacing > 0.0 {
        return p.spacing;
    }
    let thinnest = if rib_radius > 0.0 {
        p.thickness.min(2.0 * rib_radius)
    } else {
        p.thickness
    };
    thinnest / 3.0
}

/// The spacing at which a band of `samples` samples at spacing `h` would hold `max`: the band's
/// samples go as 1 / h^2 (blocks along a surface), so h sqrt(samples / max), 5 % over.
fn spacing_that_fits(h: f64, samples: f64, max: u64) -> f64 {
    1.05 * h * (samples / max as f64).sqrt()
}

/// Fuse `shell` (offset by half of `p.thickness`) and `ribs` into one closed mesh.
pub fn isomesh(
    shell: &PolyMesh,
    ribs: Ribs<'_>,
    p: &Isomesh,
    progress: &Progress,
) -> Result<(PolyMesh, IsomeshReport), IsomeshError> {
    let start = Instant::now();
    let tris = shell.split_triangles();
    if tris.is_empty() {
        return Err(IsomeshError::EmptyShell);
    }
    let ribs = if ribs.radius > 0.0 { ribs } else { Ribs::NONE };
    let half = 0.5 * p.thickness;
    let r = ribs.radius;
    let h = spacing(p, r);
    let k = p.blend.max(0.0) * r;
    let pad = half.max(r) + k + 2.0 * h;
    let used = tris.iter().flatten().map(|&v| shell.positions[v as usize]);
    let ends = ribs.segments.iter().flatten().copied();
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for q in used.chain(ends) {
        lo = lo.min(q);
        hi = hi.max(q);
    }
    lo -= DVec3::splat(pad);
    hi += DVec3::splat(pad);
    let bounding = ((hi - lo) / h).ceil().as_u64vec3() + glam::U64Vec3::ONE;
    // samples closer to a primitive than its band get their distance; the band reaches two
    // samples past the blend, so every cell the level crosses lies in a sampled block
    let (band_s, band_r) = (half + k + 2.0 * h, r + k + 2.0 * h);
    let corners: Vec<[DVec3; 3]> = tris
        .iter()
        .map(|t| t.map(|v| shell.positions[v as usize]))
        .collect();
    let seg = ribs.segments;
    let budget = |samples: f64| IsomeshError::Budget {
        samples: samples as u64,
        spacing: h,
        max: p.max_samples,
        fits: spacing_that_fits(h, samples, p.max_samples),
    };
    // the band's own volume, before any block is listed: refuses hopeless spacings cheaply
    let band_volume: f64 = corners
        .iter()
        .map(|[a, b, c]| (b - a).cross(c - a).length() * band_s)
        .chain(
            seg.iter()
                .map(|[a, b]| std::f64::consts::PI * band_r * band_r * a.distance(*b)),
        )
        .sum();
    if band_volume / h.powi(3) > p.max_samples as f64 {
        return Err(budget(band_volume / h.powi(3)));
    }
    progress.begin("isomesh", 3);
    let lattice = SparseLattice {
        origin: lo,
        spacing: h,
    };
    let nt = corners.len();
    let (blocks, starts, prims) = blocks_of(
        &lattice,
        nt + seg.len(),
        |n| {
            if n < nt {
                let [a, b, c] = corners[n];
                (a.min(b).min(c), a.max(b).max(c), band_s)
            } else {
                let [a, b] = seg[n - nt];
                (a.min(b), a.max(b), band_r)
            }
        },
        |n, q| {
            if n < nt {
                let [a, b, c] = corners[n];
                q.distance(closest_point_on_triangle(q, a, b, c))
            } else {
                let [a, b] = seg[n - nt];
                segment_distance(q, a, b)
            }
        },
    );
    let samples = (blocks.len() * BLOCK.pow(3)) as f64;
    if samples > p.max_samples as f64 {
        progress.finish();
        return Err(budget(samples));
    }
    progress.advance(1);
    let (half32, r32, k32) = (half as f32, r as f32, k as f32);
    let (bs32, br32) = (band_s as f32, band_r as f32);
    let fill = |n: usize, key: BlockKey, values: &mut [f32]| {
        let start = SparseLattice::block_start(key);
        let mine = &prims[starts[n] as usize..starts[n + 1] as usize];
        values.fill(bs32);
        for &q in mine.iter().filter(|&&q| (q as usize) < nt) {
            visit_triangle(&lattice, start, &corners[q as usize], band_s, values);
        }
        if seg.is_empty() {
            values.iter_mut().for_each(|d| *d = d.min(bs32) - half32);
            return;
        }
        let mut rib = vec![br32; values.len()];
        for &q in mine.iter().filter(|&&q| (q as usize) >= nt) {
            visit_segment(&lattice, start, &seg[q as usize - nt], band_r, &mut rib);
        }
        // clamped to the bands, every sample is a function of its position alone, whichever
        // block computes it
        for (d, e) in values.iter_mut().zip(rib) {
            *d = smooth_min(d.min(bs32) - half32, e.min(br32) - r32, k32);
        }
    };
    let surface = sparse_surface_nets(&lattice, &blocks, fill, 0.0, Inside::Below);
    progress.advance(2);
    let volume = surface.volume();
    let mesh = PolyMesh {
        positions: surface.positions,
        triangles: surface.triangles,
        quads: Vec::new(),
    };
    let t = topology(&mesh);
    progress.finish();
    let report = IsomeshReport {
        spacing: h,
        grid: bounding.to_array().map(|n| n as usize),
        blocks: blocks.len(),
        samples: blocks.len() as u64 * BLOCK_SAMPLES.pow(3) as u64,
        rib_segments: ribs.segments.len(),
        rib_radius: r,
        vertices: t.vertices,
        triangles: mesh.triangles.len(),
        area: area(&mesh),
        volume,
        components: t.components,
        boundary_edges: t.boundary_edges,
        nonmanifold_edges: t.nonmanifold_edges,
        nonmanifold_vertices: t.nonmanifold_vertices,
        euler: t.euler,
        one_closed_piece: t.watertight() && t.nonmanifold_vertices == 0 && t.components == 1,
        seconds: start.elapsed().as_secs_f64(),
    };
    Ok((mesh, report))
}

/// Check the parameters of `p`.
fn validate(p: &Isomesh) -> Result<(), SystemError> {
    if !(p.thickness.is_finite() && p.thickness > 0.0) {
        return Err(SystemError::invalid("thickness", "> 0", p.thickness));
    }
    if !(p.spacing.is_finite() && p.spacing >= 0.0) {
        return Err(SystemError::invalid(
            "spacing",
            ">= 0 (0: automatic)",
            p.spacing,
        ));
    }
    if !(p.blend.is_finite() && p.blend >= 0.0) {
        return Err(SystemError::invalid("blend", ">= 0", p.blend));
    }
    if p.max_samples < 8 {
        return Err(SystemError::invalid("max_samples", ">= 8", p.max_samples));
    }
    Ok(())
}

impl SimSystem for Isomesh {
    const NAME: &'static str = "Isomesh";
    const PHASE: Phase = Phase::Finish;
    const DOC: &'static str = "The shell (offset by half its thickness) and the ornament's ribs fused by a smooth union into one closed mesh (isomesh.glb, and isomesh.stl unless stl: false).";
    fn needs(&self, world: &World) -> Vec<Need> {
        if world.contains_resource::<super::ShellMesh>() {
            return Vec::new();
        }
        vec![Need {
            what: "a shell mesh",
            providers: &["ReconstructMesh", "LoadMesh"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        validate(self)
    }
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        let p = self.clone();
        Ok(system(
            move |mut commands: Commands,
                  shell: Option<Res<super::ShellMesh>>,
                  network: Option<Res<OrnamentNetwork>>,
                  progress: Option<Res<Progress>>,
                  mut fault: ResMut<Fault>| {
                let Some(shell) = shell else {
                    fault.raise(
                        "Isomesh needs a shell mesh (ReconstructMesh or LoadMesh) before it",
                    );
                    return;
                };
                let segments: Vec<[DVec3; 2]> = network
                    .as_ref()
                    .map(|n| {
                        n.edges
                            .iter()
                            .map(|e| e.map(|v| n.nodes[v as usize].as_dvec3()))
                            .collect()
                    })
                    .unwrap_or_default();
                let radius = network.as_ref().map_or(0.0, |n| f64::from(n.rib_radius));
                let progress = progress.map(|p| (*p).clone()).unwrap_or_default();
                let ribs = Ribs {
                    segments: &segments,
                    radius,
                };
                match isomesh(&shell.mesh, ribs, &p, &progress) {
                    Ok((mesh, report)) => {
                        if !report.one_closed_piece {
                            tracing::warn!(
                                "isomesh is not one closed manifold piece ({} pieces, {} open edges, {} non-manifold edges, {} non-manifold vertices): a finer spacing may help",
                                report.components,
                                report.boundary_edges,
                                report.nonmanifold_edges,
                                report.nonmanifold_vertices
                            );
                        }
                        commands.insert_resource(ShellIsomesh {
                            mesh,
                            report,
                            stl: p.stl,
                        });
                    }
                    Err(e) => fault.raise(format!("Isomesh: {e}")),
                }
            },
        ))
    }
}
