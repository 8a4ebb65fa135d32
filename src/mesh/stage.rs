//! The meshing stage as one library call: oriented cloud + parameters -> cleaned mesh (triangles
//! or quads) + report. Used by `deep-trails mesh` and by the scene stage after planes (whose
//! report goes under the `mesh` key of `summary.json`).
//!
//! Steps: validate the cloud; repair or estimate normals; choose radii; ball pivoting; clean;
//! fill small holes; optionally remesh to quads; measure.

use super::ball_pivot::grid::Grid;
use super::ball_pivot::{PivotStats, ball_pivot};
use super::clean::{CleanParams, CleanReport, clean_with_edges};
use super::holes::fill_holes_with;
use super::metrics::{Horizontality, HorizontalitySettings};
use super::normals::{
    INCONSISTENT_SHARE, NORMAL_NEIGHBOURS, estimate_normals, inconsistent_share_sampled,
    orient_normals,
};
use super::quad::{QuadParams, QuadStats, remesh_quads};
use super::quality::{QualityReport, QualityThresholds};
use super::radius::{DENSITY_NEIGHBOURS, auto_radii_from_knn};
use super::sheet::{SheetParams, SheetStats, sheet_quads};
use super::{MeshError, OrientedCloud, PolyMesh};
use crate::geom::PointIndex;
use std::time::Instant;

/// Ball radii.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Radii {
    /// From the point spacing: `radius_factors` times it (see [`super::radius`]).
    Auto,
    /// Absolute radii (model units), increasing.
    List(Vec<f64>),
}

/// How the cloud becomes a mesh.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum MeshMethod {
    /// Ball pivoting, cleaning, hole filling and the optional quad remeshing (default): any
    /// surface, closed or open, if the cloud samples it evenly.
    BallPivoting,
    /// Resampling onto an even quad grid over the cloud's principal plane, or on its conformal
    /// map where the sheet folds over that plane (see [`super::sheet`]): one manifold all-quad
    /// piece from an uneven cloud of one open sheet.
    Sheet(SheetParams),
}

/// What to do with the cloud's normals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum NormalMode {
    /// Require normals; repair their signs by propagation if more than 1 % of neighbour pairs
    /// disagree (default).
    Auto,
    /// Use the normals as given.
    Keep,
    /// Estimate normals from neighbours (PCA) and orient them by propagation, ignoring any given.
    Estimate,
}

crate::sim_params! {
/// Parameters of the meshing stage.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeshParams {
    /// `BallPivoting` or `Sheet(cell: .., min_density: .., closing: .., smoothing: .., map: ..)`,
    /// the even quad grid over the principal plane or, where the sheet folds, on its conformal
    /// map (always quads) [-].
    pub method: MeshMethod,
    /// Ball radii: `Auto` or `Fixed([r1, r2, ...])` [m].
    pub radii: Radii,
    /// Multiples of the point spacing used by `Auto` radii: one radius that closes evenly spaced
    /// clouds, one hole-filling pass (Bernardini et al. 1999 ask for a ball slightly larger than
    /// the sample spacing) [x spacing].
    pub radius_factors: Vec<f64>,
    /// Normal handling: Auto (repair signs), Keep or Estimate [-].
    pub normals: NormalMode,
    /// Remesh to an all-quad mesh (false: triangles) [bool].
    pub quads: bool,
    /// Cleaning thresholds [-].
    pub clean: CleanParams,
    /// Largest hole filled, in boundary edges; 0 disables [edges].
    pub max_hole_edges: usize,
    /// Quad remeshing settings [-].
    pub quad: QuadParams,
    /// Element quality thresholds [-].
    pub quality: QualityThresholds,
    /// Horizontality angle and elevation band [-].
    pub horizontality: HorizontalitySettings,
}
}

impl Default for MeshParams {
    fn default() -> Self {
        Self {
            method: MeshMethod::BallPivoting,
            radii: Radii::Auto,
            radius_factors: vec![1.8, 2.7],
            normals: NormalMode::Auto,
            quads: false,
            clean: CleanParams::default(),
            max_hole_edges: 30,
            quad: QuadParams::default(),
            quality: QualityThresholds::default(),
            horizontality: HorizontalitySettings::default(),
        }
    }
}

/// Report of the meshing stage (`--report` JSON and the `mesh` section of `summary.json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshReport {
    /// Vertices of the output mesh.
    pub vertices: usize,
    /// Triangles of the output mesh.
    pub triangles: usize,
    /// Quads of the output mesh.
    pub quads: usize,
    /// Edges used by one face.
    pub boundary_edges: usize,
    /// Boundary loops (holes and open rims).
    pub boundary_loops: usize,
    /// Edges used by three or more faces.
    pub nonmanifold_edges: usize,
    /// Vertices whose faces are not one fan.
    pub nonmanifold_vertices: usize,
    /// Connected components.
    pub components: usize,
    /// Euler characteristic.
    pub euler: i64,
    /// Genus, if closed and connected.
    pub genus: Option<i64>,
    /// Surface area (model units squared).
    pub area: f64,
    /// Horizontality (paper sec. 3.3).
    pub horizontality: Horizontality,
    /// Element quality per metric.
    pub quality: QualityReport,
    /// Wall time of the stage (seconds).
    pub seconds: f64,
    /// Radii used (model units).
    pub radii: Vec<f64>,
    /// Normals flipped by orientation repair (or estimated: all points).
    pub normals_repaired: usize,
    /// Ball pivoting counts.
    pub ball_pivoting: PivotStats,
    /// Cleaning counts.
    pub cleaning: CleanReport,
    /// Holes filled.
    pub holes_filled: usize,
    /// Triangles added by hole filling.
    pub hole_triangles_added: usize,
    /// Quad remeshing counts (if quads were made).
    pub quad_remeshing: Option<QuadStats>,
    /// Sheet remeshing counts (method `Sheet`).
    pub sheet: Option<SheetStats>,
}

/// Check parameters before work.
pub fn validate_params(p: &MeshParams) -> Result<(), MeshError> {
    let bad = |name, message: String| Err(MeshError::Parameter { name, message });
    if let Radii::List(r) = &p.radii {
        if r.is_empty() || r.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
            return bad(
                "radii",
                format!("expected positive finite radii, got {r:?}"),
            );
        }
        if r.windows(2).any(|w| w[1] <= w[0]) {
            return bad("radii", format!("expected increasing radii, got {r:?}"));
        }
    }
    if p.radius_factors.is_empty()
        || p.radius_factors
            .iter()
            .any(|x| !(x.is_finite() && *x > 0.0))
        || p.radius_factors.windows(2).any(|w| w[1] <= w[0])
    {
        return bad(
            "radius_factors",
            format!(
                "expected increasing positive factors, got {:?}",
                p.radius_factors
            ),
        );
    }
    if let MeshMethod::Sheet(s) = &p.method {
        super::sheet::validate(s)?;
    }
    if !(0.0..1.0).contains(&p.clean.min_component_area_fraction) {
        return bad(
            "clean.min_component_area_fraction",
            "expected a fraction in [0, 1)".into(),
        );
    }
    if !(0.0..90.0).contains(&p.horizontality.angle_deg) {
        return bad(
            "horizontality.angle_deg",
            "expected degrees in [0, 90)".into(),
        );
    }
    Ok(())
}

/// Reconstruct, clean and measure a mesh from an oriented cloud.
pub fn reconstruct(
    cloud: OrientedCloud,
    p: &MeshParams,
) -> Result<(PolyMesh, MeshReport), MeshError> {
    reconstruct_with(cloud, p, |_| ()).map(|(mesh, report, ())| (mesh, report))
}

/// [`reconstruct`], running `beside(&mesh)` (writing the mesh, say) as soon as the mesh is
/// made, on another thread beside its measures, and returning its result too. The report's
/// `seconds` end with the measures. The measures and `beside` only read the mesh, so the
/// report is that of [`reconstruct`].
pub fn reconstruct_with<R: Send>(
    mut cloud: OrientedCloud,
    p: &MeshParams,
    beside: impl FnOnce(&PolyMesh) -> R + Send,
) -> Result<(PolyMesh, MeshReport, R), MeshError> {
    let start = Instant::now();
    validate_params(p)?;
    cloud.validate()?;
    if let MeshMethod::Sheet(s) = &p.method {
        let (quads, sheet) = sheet_quads(&cloud, s, &p.quality)?;
        let mesh = PolyMesh::from(quads);
        let (measured, out) = rayon::join(
            || {
                let measured = super::load::measure(&mesh, p);
                MeshReport {
                    seconds: start.elapsed().as_secs_f64(),
                    ..measured
                }
            },
            || beside(&mesh),
        );
        let report = MeshReport {
            sheet: Some(sheet),
            ..measured
        };
        return Ok((mesh, report, out));
    }
    let k = DENSITY_NEIGHBOURS.max(NORMAL_NEIGHBOURS);
    // the neighbour lists of the sampled points serve the normals check and the spacing,
    // from a voxel grid (linear to build); every point's lists, from a k-d tree, only when
    // normals are estimated or repaired
    let sample = neighbour_sample(cloud.len());
    let knn = nearest_of(&cloud.points, &sample, k);
    let all_knn = || -> Result<_, MeshError> {
        Ok(PointIndex::build(&cloud.points)?.all_nearest(&cloud.points, k))
    };
    let mut normals_repaired = 0;
    match p.normals {
        NormalMode::Estimate => {
            let all = all_knn()?;
            cloud.normals = estimate_normals(&cloud.points, &all);
            orient_normals(&cloud.points, &mut cloud.normals, &all);
            normals_repaired = cloud.points.len();
        }
        NormalMode::Auto | NormalMode::Keep => {
            if !cloud.has_normals() {
                return Err(MeshError::Normals(
                    "the cloud has no normals (nx, ny, nz); ball pivoting needs them: add them or let them be estimated (normals: Estimate, --normals estimate)".into(),
                ));
            }
            if p.normals == NormalMode::Auto {
                let share = inconsistent_share_sampled(&cloud.normals, &sample, &knn);
                if share > INCONSISTENT_SHARE {
                    tracing::info!(
                        "{:.1} % of neighbour normals disagree: re-orienting",
                        100.0 * share
                    );
                    let all = all_knn()?;
                    normals_repaired = orient_normals(&cloud.points, &mut cloud.normals, &all);
                }
            }
        }
    }
    // A ball wider than the whole cloud rests on no three points the way pivoting assumes (it
    // spans the convex hull at best, and its pivots cross the surface): radii given so are
    // refused, radii derived from the spacing of a tiny cloud are cut to its size.
    let (lo, hi) = cloud.points.iter().fold(
        (glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY),
        |(lo, hi), q| (lo.min(*q), hi.max(*q)),
    );
    let extent = lo.distance(hi);
    let radii = match &p.radii {
        Radii::List(r) => r.clone(),
        Radii::Auto => {
            let mut r = auto_radii_from_knn(&knn, &p.radius_factors);
            r.iter_mut().for_each(|r| *r = r.min(extent));
            r.dedup();
            r
        }
    };
    if let Some(r) = radii.iter().find(|r| **r > extent) {
        return Err(MeshError::Parameter {
            name: "radii",
            message: format!(
                "ball radius {r} is larger than the whole cloud (bounding-box diagonal {extent:.6}); expected radii of a few point spacings"
            ),
        });
    }
    // kept normals' disagreement (sampled), to name it if pivoting then finds nothing
    let kept_disagree = (p.normals == NormalMode::Keep)
        .then(|| inconsistent_share_sampled(&cloud.normals, &sample, &knn));
    drop(knn);
    tracing::info!("ball pivoting {} points with radii {radii:?}", cloud.len());
    let lap = |what: &str| {
        tracing::debug!(
            "{what} done at {:.3} s (cpu {:.2} s)",
            start.elapsed().as_secs_f64(),
            cpu_seconds()
        )
    };
    lap("normals and radii");
    let (mut tri, stats) = match ball_pivot(&cloud.points, &cloud.normals, &radii) {
        // with the normals kept as given, name their disagreement when it is the likely cause
        Err(MeshError::Empty { radii }) if kept_disagree.is_some() => {
            let share = kept_disagree.unwrap_or(0.0);
            if share > INCONSISTENT_SHARE {
                return Err(MeshError::Normals(format!(
                    "ball pivoting produced no triangle (radii {radii:?}): {:.0} % of neighbouring normals point opposite ways; re-orient them (normals: Auto, --normals auto) or estimate them",
                    100.0 * share
                )));
            }
            return Err(MeshError::Empty { radii });
        }
        r => r?,
    };
    lap("ball pivoting");
    // one edge table serves cleaning, hole finding and the measures, unless a step changes
    // the faces
    let (cleaning, table) = clean_with_edges(&mut tri, &p.clean);
    lap("cleaning");
    let (holes_filled, hole_triangles_added) = if p.max_hole_edges >= 3 {
        fill_holes_with(&mut tri, p.max_hole_edges, &table)
    } else {
        (0, 0)
    };
    lap("hole filling");
    let (mesh, quad_stats, table) = if p.quads {
        let (q, s) = remesh_quads(&tri, &p.quad);
        (PolyMesh::from(q), Some(s), None)
    } else {
        let table = (hole_triangles_added == 0).then_some(table);
        (PolyMesh::from(tri), None, table)
    };
    if let Some(i) = mesh.positions.iter().position(|v| !v.is_finite()) {
        return Err(MeshError::Parameter {
            name: "mesh",
            message: format!("vertex {i} became non-finite"),
        });
    }
    lap("quads");
    let (measured, out) = rayon::join(
        || {
            let measured = match &table {
                Some(t) => super::load::measure_with(&mesh, p, t),
                None => super::load::measure(&mesh, p),
            };
            lap("measures");
            MeshReport {
                seconds: start.elapsed().as_secs_f64(),
                ..measured
            }
        },
        || beside(&mesh),
    );
    let report = MeshReport {
        radii,
        normals_repaired,
        ball_pivoting: stats,
        cleaning,
        holes_filled,
        hole_triangles_added,
        quad_remeshing: quad_stats,
        ..measured
    };
    Ok((mesh, report, out))
}

/// Points sampled for the spacing and the normals check on large clouds: every point up to
/// twice this many, else every `n / NEIGHBOUR_SAMPLE`-th, so at least this many. The 75th
/// percentile of m = 16 384 samples sits at the whole cloud's 75 +- 0.34th (the standard error
/// sqrt(p (1 - p) / m) of a sample quantile's rank; David & Nagaraja, "Order Statistics", 3rd
/// ed., 2003, ch. 10), and the disagreeing share of 8 m pairs has a standard error below
/// 0.04 % at the 1 % threshold (binomial, sqrt(q (1 - q) / 8 m)).
pub const NEIGHBOUR_SAMPLE: usize = 16_384;

/// Indices of the points sampled for the spacing and the normals check (see
/// [`NEIGHBOUR_SAMPLE`]): a fixed stride, so the sample depends on the cloud only.
pub fn neighbour_sample(n: usize) -> Vec<u32> {
    let stride = (n / NEIGHBOUR_SAMPLE).max(1);
    (0..n as u32).step_by(stride).collect()
}

/// The `k` nearest other points of each point `sample[s]` (rows in sample order), sorted by
/// (distance, index) as [`PointIndex::all_nearest`] gives them, the tie at the k-th distance
/// going to the lower index; from a voxel grid ([`Grid::nearest_into`]), in parallel over
/// fixed chunks.
fn nearest_of(points: &[glam::DVec3], sample: &[u32], k: usize) -> Vec<Vec<crate::geom::Hit<f64>>> {
    use rayon::prelude::*;
    let grid = Grid::new(points, Grid::neighbour_cell(points));
    sample
        .par_chunks(4096)
        .flat_map_iter(|chunk| {
            let (mut found, mut reach) = (Vec::new(), 0.0);
            let grid = &grid;
            chunk.iter().map(move |&me| {
                // the previous point's reach, a little widened, usually holds k points at once
                grid.nearest_into(points[me as usize], k, me, reach, &mut found);
                reach = found.last().map_or(0.0, |h| 1.25 * h.1);
                found
                    .iter()
                    .map(|&(index, distance)| crate::geom::Hit { index, distance })
                    .collect()
            })
        })
        .collect()
}

/// CPU seconds used by this process so far (Linux `/proc/self/stat` utime + stime; 0 elsewhere),
/// for debug logs: wall time is meaningless on a shared, loaded machine.
pub fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    let fields: Vec<&str> = stat
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let tick = |i: usize| {
        fields
            .get(i)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    // after the command name: state is field 0, utime field 11, stime field 12 (proc(5))
    (tick(11) + tick(12)) / 100.0
}
