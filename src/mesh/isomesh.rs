//! `Isomesh(...)`: shell and ribs fused into one closed mesh for fabrication and rendering.
//!
//! One signed-distance field on a regular grid: the shell as its unsigned distance minus half
//! its thickness (a slab of that thickness with rounded rims), the ribs as capsules (distance
//! to each segment minus the rib radius), joined by the polynomial smooth minimum of Quilez
//! ("Smooth minimum", iquilezles.org, 2013), and polygonised by naive surface nets
//! ([`crate::geom::surface_nets`]) at level 0.
//!
//! Distances are computed in a narrow band only: every triangle and every segment visits the
//! samples within its band (the largest offset plus the blend radius plus two samples) and
//! keeps the smallest distance, z layer by z layer in parallel; farther samples keep the band
//! value, which is outside. The minimum does not depend on the visiting order, so the field and
//! the mesh are identical on any thread count. Memory is about 12 bytes per grid sample
//! (two distance arrays and the cell vertex slots); grids above `max_samples` are refused with
//! the spacing that would fit.
//!
//! The rib lines are the [`OrnamentNetwork`] of the bodies stage when one ran; without it the
//! isomesh is the thickened shell alone.

use super::PolyMesh;
use super::metrics::{area, topology};
use super::quad::smooth::closest_point_on_triangle;
use crate::bodies::OrnamentNetwork;
use crate::geom::{GridError, Inside, ScalarGrid, surface_nets};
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
    /// Largest grid, about 12 bytes per sample; a larger one is refused with the spacing that
    /// fits [samples].
    pub max_samples: u64,
}
}

impl Default for Isomesh {
    fn default() -> Self {
        Self {
            thickness: 0.004,
            spacing: 0.0,
            blend: 0.5,
            max_samples: 20_000_000,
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
        "isomesh grid of {dims:?} = {samples} samples at spacing {spacing} m exceeds max_samples = {max}; \
         use spacing >= {fits:.3e} m or raise max_samples"
    )]
    Budget {
        /// Samples along X, Y, Z.
        dims: [u64; 3],
        /// Their product.
        samples: u64,
        /// Spacing asked for [m].
        spacing: f64,
        /// The budget [samples].
        max: u64,
        /// A spacing whose grid fits the budget [m].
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
    /// Grid samples along X, Y, Z.
    pub grid: [usize; 3],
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

/// The grid layout: origin, spacing, dims.
struct Layout {
    origin: DVec3,
    h: f64,
    dims: [usize; 3],
}

impl Layout {
    /// Sample index range along `axis` whose positions lie within [lo, hi].
    fn range(&self, axis: usize, lo: f64, hi: f64) -> std::ops::Range<usize> {
        let o = self.origin[axis];
        let a = ((lo - o) / self.h).ceil().max(0.0) as usize;
        let b = (((hi - o) / self.h).floor() + 1.0).clamp(0.0, self.dims[axis] as f64) as usize;
        a..b.max(a)
    }
    fn point(&self, i: usize, j: usize, k: usize) -> DVec3 {
        self.origin + DVec3::new(i as f64, j as f64, k as f64) * self.h
    }
}

/// Smallest distance from every sample within `band` of a primitive to it (`band` elsewhere).
/// `bounds` gives each primitive's box, `dist` its distance; z layers run in parallel.
fn narrow_band(
    g: &Layout,
    count: usize,
    band: f64,
    bounds: impl Fn(usize) -> (DVec3, DVec3),
    dist: impl Fn(usize, DVec3) -> f64 + Sync,
) -> Vec<f32> {
    let [nx, ny, nz] = g.dims;
    let mut boxes = Vec::with_capacity(count);
    let mut by_layer: Vec<Vec<u32>> = vec![Vec::new(); nz];
    for n in 0..count {
        let (lo, hi) = bounds(n);
        let (lo, hi) = (lo - DVec3::splat(band), hi + DVec3::splat(band));
        for layer in &mut by_layer[g.range(2, lo.z, hi.z)] {
            layer.push(n as u32);
        }
        boxes.push((lo, hi));
    }
    let mut out = vec![band as f32; nx * ny * nz];
    out.par_chunks_mut(nx * ny)
        .zip(by_layer.par_iter())
        .enumerate()
        .for_each(|(k, (slab, prims))| {
            for &n in prims {
                let (lo, hi) = boxes[n as usize];
                for j in g.range(1, lo.y, hi.y) {
                    for i in g.range(0, lo.x, hi.x) {
                        let d = dist(n as usize, g.point(i, j, k)) as f32;
                        let s = &mut slab[i + nx * j];
                        if d < *s {
                            *s = d;
                        }
                    }
                }
            }
        });
    out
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
    let dims_u = ((hi - lo) / h).ceil().as_u64vec3() + glam::U64Vec3::ONE;
    let samples = dims_u.x.saturating_mul(dims_u.y).saturating_mul(dims_u.z);
    if samples > p.max_samples {
        let e = hi - lo;
        // the spacing s whose grid (e / s + 1 per axis) just fits: solve with s = cbrt(V / N) and grow
        let mut fits = (e.x * e.y * e.z / p.max_samples as f64).cbrt();
        while ((e / fits).ceil() + DVec3::ONE).element_product() > p.max_samples as f64 {
            fits *= 1.05;
        }
        return Err(IsomeshError::Budget {
            dims: dims_u.to_array(),
            samples,
            spacing: h,
            max: p.max_samples,
            fits,
        });
    }
    progress.begin("isomesh", 3);
    let g = Layout {
        origin: lo,
        h,
        dims: dims_u.to_array().map(|n| n as usize),
    };
    let corners: Vec<[DVec3; 3]> = tris
        .iter()
        .map(|t| t.map(|v| shell.positions[v as usize]))
        .collect();
    let mut field = narrow_band(
        &g,
        corners.len(),
        half + k + 2.0 * h,
        |n| {
            let [a, b, c] = corners[n];
            (a.min(b).min(c), a.max(b).max(c))
        },
        |n, q| {
            let [a, b, c] = corners[n];
            q.distance(closest_point_on_triangle(q, a, b, c))
        },
    );
    let half32 = half as f32;
    if ribs.segments.is_empty() {
        field.par_iter_mut().for_each(|d| *d -= half32);
    } else {
        let seg = ribs.segments;
        let rib = narrow_band(
            &g,
            seg.len(),
            r + k + 2.0 * h,
            |n| (seg[n][0].min(seg[n][1]), seg[n][0].max(seg[n][1])),
            |n, q| segment_distance(q, seg[n][0], seg[n][1]),
        );
        let (r32, k32) = (r as f32, k as f32);
        field
            .par_iter_mut()
            .zip(rib.par_iter())
            .for_each(|(d, &e)| *d = smooth_min(*d - half32, e - r32, k32));
    }
    progress.advance(1);
    let grid = ScalarGrid::new(g.origin, h, g.dims, field)?;
    let surface = surface_nets(&grid, 0.0, Inside::Below);
    drop(grid);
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
        grid: g.dims,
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
    const DOC: &'static str = "The shell (offset by half its thickness) and the ornament's ribs fused by a smooth union into one closed mesh (isomesh.stl, isomesh.glb).";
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
                        commands.insert_resource(ShellIsomesh { mesh, report });
                    }
                    Err(e) => fault.raise(format!("Isomesh: {e}")),
                }
            },
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::smooth_min;

    #[test]
    fn smooth_min_is_the_minimum_away_from_the_blend_and_below_it_inside() {
        assert_eq!(smooth_min(1.0, 3.0, 0.5), 1.0);
        assert_eq!(smooth_min(1.0, 3.0, 0.0), 1.0);
        // at a = b the dip is k / 4
        assert!((smooth_min(2.0, 2.0, 0.4) - 1.9).abs() < 1e-6);
    }
}
