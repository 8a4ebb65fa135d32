//! Sheet remeshing: an oriented cloud that samples one open sheet (the agent planes wrapping a
//! trail network) resampled onto an even quad grid over the cloud's principal plane. The grid is
//! the FE shell: one component, manifold, all quads, every element near-square.
//!
//! Why not ball pivoting alone: the planes' cloud is uneven (stray planes far from the trails,
//! folds where the sheet turns, sampling gaps), so pivoting a ball over it leaves several
//! components, hole patches that pinch into non-manifold edges, and crumpled triangles whose quads
//! fail warpage and angle limits. Resampling the sheet to an even spacing first removes all three
//! causes at once.
//!
//! Steps of [`sheet_quads`]:
//! 1. principal plane of the whole cloud (least-squares plane, Hoppe et al., SIGGRAPH 1992, §3.2):
//!    grid axes along the largest and middle principal directions, heights along the normal;
//! 2. cells of side `cell` holding at least `min_density` times the typical point count are
//!    covered (stray planes in sparse cells are not), a morphological closing (Serra, "Image
//!    Analysis and Mathematical Morphology", 1982) bridges gaps of up to `2 closing` cells;
//! 3. cells touching only at a corner are joined by one more cell (two cells sharing a lone
//!    corner make it non-manifold), the largest edge-connected piece is kept (an FE shell must
//!    be one piece: a piece joined to the rest by no edge carries no load to a support) and
//!    interior gaps are filled (a sheet sampled by planes is continuous; a gap is missing
//!    samples);
//! 4. the height of each grid node is a Gaussian-weighted least-squares plane through the
//!    points around it, reweighted once against outliers (a moving-least-squares fit of degree
//!    1, Levin, "Mesh-independent surface interpolation", 2003), nodes without points take the mean
//!    of their neighbours, and `smoothing` Laplacian passes (weight 1/2) fair the sheet;
//! 5. up to `fairing` more passes run over the corners of the quads that still fail an element
//!    quality threshold (warped by the cloud's noise) and their neighbours, until every quad
//!    meets them.
//!
//! A height field over one plane cannot hold a sheet that folds back over it (a vault bent past
//! 90 deg, a tube, a dome closed more than a hemisphere, an S-fold), nor a steep one: a grid
//! quad over a slope of angle a is stretched 1 / cos a across it (past 78 deg beyond the aspect
//! limit 5). So the cloud decides ([`SheetMap::Auto`]): where it has no principal plane (its two
//! smallest spreads within a factor 2, as a tube or a deep dome), steps 1 and 4 are replaced by a grid on the
//! cloud's conformal map ([`super::unfold`]); where it has one but the height field's shell
//! keeps more than [`FOLD_FAILING_SHARE`] of its quads outside the thresholds after fairing
//! (a vault bent past 90 deg: the rim quads are stretched and its two layers averaged), the
//! conformal map is tried too and kept if it does better. The cell grid, smoothing and fairing are shared. A cloud whose second spread
//! is under [`THIN_SPREAD`] of its first, or narrower than two cells, is refused at once: it
//! lies along a line and spans no sheet.
//! Smoothing and fairing move nodes along their normals only (on the height field, the plane
//! normal: the Laplacian of the heights).

use super::cells::{Cells, GridTopology};
use super::quality::{QualityThresholds, element_quality};
use super::unfold::{UnfoldStats, unfold_nodes};
use super::{MeshError, OrientedCloud, QuadMesh};
use crate::geom::{PointIndex, fit_plane};
use glam::DVec3;

/// Normals more than this far from the principal plane's normal count as steep [deg].
pub const STEEP_ANGLE_DEG: f64 = 70.0;

/// A share of steep normals above this is reported as a fold (`SheetStats::steep_share`; a
/// vault bent 10 deg past vertical on both sides has a fifth of its normals there) [-]. It does
/// not choose the map: a planes' cloud of a trail network has normals noisy enough to pass it
/// where the height field is fine, and the conformal map's scaffold can tear there; `Auto`
/// judges the height field by its shell instead.
pub const STEEP_SHARE: f64 = 0.1;

/// A cloud whose second principal spread (standard deviation) is under this share of its first
/// lies along a line: it is refused as no sheet (a strip 20 times longer than wide, or a line of
/// planes with noise) [-].
pub const THIN_SPREAD: f64 = 0.05;

/// A height-field shell with more than this share of its quads outside a quality threshold
/// after fairing does not hold the sheet (a fold or a slope too steep for it): `Auto` tries the
/// conformal map too. A vault bent 15 deg past vertical leaves 3 % there; a planes' cloud of a
/// trail network a quad or two of noise in hundreds [-].
pub const FOLD_FAILING_SHARE: f64 = 0.01;

/// Where the sheet's grid is laid.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SheetMap {
    /// The height field, or the conformal map where the cloud has no principal plane or the
    /// height field leaves more than [`FOLD_FAILING_SHARE`] of its quads outside the quality
    /// thresholds and the map does better
    /// (default).
    #[default]
    Auto,
    /// Over the cloud's principal plane (node heights along its normal).
    Height,
    /// On the least-squares conformal map of a scaffold of the cloud (any open sheet).
    Conformal,
}

/// Settings of sheet remeshing (`method: Sheet(...)` of `ReconstructMesh`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SheetParams {
    /// Grid cell edge in m; 0 = twice the cloud's spacing (default 0).
    pub cell: f64,
    /// A cell is covered when it holds at least this fraction of the point count of the cell a
    /// typical (median) point lies in (default 0.25).
    pub min_density: f64,
    /// Closing radius in cells: gaps up to twice this wide are bridged (default 1).
    pub closing: usize,
    /// Laplacian smoothing passes over the node heights (default 4).
    pub smoothing: usize,
    /// Most extra passes over the corners of quads that still fail a quality threshold
    /// (default 1000).
    pub fairing: usize,
    /// Where the grid is laid: `Auto` (default), `Height` or `Conformal`.
    pub map: SheetMap,
}

impl Default for SheetParams {
    fn default() -> Self {
        Self {
            cell: 0.0,
            min_density: 0.25,
            closing: 1,
            smoothing: 4,
            fairing: 1000,
            map: SheetMap::Auto,
        }
    }
}

/// What sheet remeshing did (report key `sheet`).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct SheetStats {
    /// Cell edge used (m).
    pub cell: f64,
    /// Grid cells along the two principal directions (or the map's axes).
    pub grid: [usize; 2],
    /// Unit normal of the principal plane (the height direction).
    pub plane_normal: [f64; 3],
    /// Where the grid was laid (`Height` or `Conformal`).
    pub map: SheetMap,
    /// Share of the cloud's normals more than [`STEEP_ANGLE_DEG`] from the plane normal.
    pub steep_share: f64,
    /// The conformal map's counts (map `Conformal`).
    pub unfold: Option<UnfoldStats>,
    /// Points per cell needed to cover it.
    pub min_points: usize,
    /// Cells covered by points alone.
    pub covered_cells: usize,
    /// Cells added by the closing.
    pub closing_cells: usize,
    /// Cells added by filling interior gaps.
    pub gap_cells: usize,
    /// Cells added to join cells meeting only at a corner.
    pub pinch_cells: usize,
    /// Fairing passes run over the corners of quads failing a quality threshold.
    pub fairing_passes: usize,
    /// Quads of the shell.
    pub quads: usize,
    /// Quads still outside a quality threshold after fairing.
    pub failing_quads: usize,
    /// Map `Auto` chose the conformal map because the height field left this many quads
    /// outside the thresholds (more than [`FOLD_FAILING_SHARE`]: a fold or a slope too steep
    /// for it); `None` otherwise.
    pub height_failing_quads: Option<usize>,
    /// Cells dropped with the pieces other than the largest.
    pub dropped_cells: usize,
    /// Pieces dropped.
    pub dropped_pieces: usize,
    /// Share of the cloud's points over the kept cells.
    pub points_kept_share: f64,
    /// Mean distance along the normal from the kept points to the shell (m; on the conformal
    /// map, along the normal of the nearest node).
    pub mean_height_deviation: f64,
    /// 95th percentile of that distance (m).
    pub p95_height_deviation: f64,
}

impl SheetStats {
    /// Share of the quads within every quality threshold, [0, 1].
    pub fn passing_share(&self) -> f64 {
        1.0 - self.failing_quads as f64 / self.quads.max(1) as f64
    }
}

/// Check the settings.
pub fn validate(p: &SheetParams) -> Result<(), MeshError> {
    let bad = |name, message: String| Err(MeshError::Parameter { name, message });
    if !(p.cell.is_finite() && p.cell >= 0.0) {
        return bad(
            "method.cell",
            format!("expected a cell edge >= 0 m (0: auto), got {}", p.cell),
        );
    }
    if !(p.min_density.is_finite() && p.min_density > 0.0 && p.min_density <= 1.0) {
        return bad(
            "method.min_density",
            format!("expected a fraction in (0, 1], got {}", p.min_density),
        );
    }
    Ok(())
}

/// Largest grid (cells) sheet remeshing builds; a finer grid is a parameter error.
pub(super) const MAX_CELLS: usize = 4_000_000;

/// Resample an oriented cloud that samples one open sheet onto an even quad grid over its
/// principal plane, or over its conformal map where it folds (see the module docs). Quads are
/// counter-clockwise seen from the side the plane normal points to (upward where the plane is
/// not vertical), on the conformal map from the side of the cloud's normals.
pub fn sheet_quads(
    cloud: &OrientedCloud,
    p: &SheetParams,
    thresholds: &QualityThresholds,
) -> Result<(QuadMesh, SheetStats), MeshError> {
    validate(p)?;
    let pts = &cloud.points;
    if pts.len() < 3 {
        return Err(MeshError::TooFewPoints {
            found: pts.len(),
            needed: 3,
        });
    }
    let fit = fit_plane(pts.iter().copied()).ok_or(MeshError::TooFewPoints {
        found: pts.len(),
        needed: 3,
    })?;
    let [l0, l1, l2] = fit.eigenvalues;
    if l1.is_nan() || l1 <= 1e-6 * l2 {
        return Err(MeshError::Parameter {
            name: "method",
            message: "the cloud lies along a line: it spans no sheet".into(),
        });
    }
    // a cloud far longer than wide is a line with noise, not a sheet (and its noise would give
    // the conformal map a scaffold without a surface to unfold): rejected before any grid
    let (spread1, spread2) = (l1.sqrt(), l2.sqrt());
    if spread1 < THIN_SPREAD * spread2 {
        return Err(MeshError::Parameter {
            name: "method",
            message: format!(
                "the cloud lies almost along a line (spreads {spread2:.3} m along it and {spread1:.3} m across, under {THIN_SPREAD} of it): it spans no sheet"
            ),
        });
    }
    // no principal plane (the two smallest spreads within a factor 2: a tube, a deep dome):
    // the cloud is no height field over any plane
    let no_plane = l1 <= 2.0 * l0.max(0.0);
    if no_plane && p.map == SheetMap::Height {
        return Err(MeshError::Parameter {
            name: "method.map",
            message: "the cloud has no principal plane (it spreads alike in two directions): use map: Conformal or Auto".into(),
        });
    }
    let mut n = fit.normal();
    let up = if n.z.abs() > 1e-9 {
        n.z
    } else {
        cloud.normals.iter().map(|m| m.dot(n)).sum::<f64>()
    };
    if up < 0.0 {
        n = -n;
    }
    let cell = if p.cell > 0.0 {
        p.cell
    } else {
        let index = PointIndex::build(pts)?;
        2.0 * super::radius::spacing(pts, &index)
    };
    if !(cell.is_finite() && cell > 0.0) {
        return Err(MeshError::Parameter {
            name: "method.cell",
            message: "the cloud's spacing is zero: give a cell edge".into(),
        });
    }
    // width of a uniform strip of the second spread: w^2 / 12 = l1
    let width = (12.0 * l1).sqrt();
    if width < 2.0 * cell {
        return Err(MeshError::Parameter {
            name: "method",
            message: format!(
                "the cloud is about {width:.3} m wide across its length, under two {cell} m cells: it spans no sheet at this cell (give a smaller cell)"
            ),
        });
    }
    // normals steep or turned away: the cloud's normals on the side of n (a consistently
    // oriented cloud points one way; a sign flip of all of them is no fold)
    let side = if cloud.normals.iter().map(|m| m.dot(n)).sum::<f64>() < 0.0 {
        -1.0
    } else {
        1.0
    };
    let cos_steep = STEEP_ANGLE_DEG.to_radians().cos();
    let steep_share = cloud
        .normals
        .iter()
        .filter(|m| side * m.dot(n) < cos_steep * m.length())
        .count() as f64
        / cloud.normals.len().max(1) as f64;
    let base = SheetStats {
        cell,
        plane_normal: n.to_array(),
        steep_share,
        ..SheetStats::default()
    };
    let lay = |map| lay_sheet(cloud, &fit, n, map, p, thresholds, base);
    match p.map {
        SheetMap::Auto if no_plane => lay(SheetMap::Conformal),
        SheetMap::Auto => {
            // the height field holds the sheet unless more than FOLD_FAILING_SHARE of its quads
            // stay outside the thresholds after fairing (a slope past 78 deg stretches quads
            // beyond the aspect limit, a fold over the plane averages its two layers; a quad or
            // two warped by the cloud's noise is no fold): then the conformal map is tried and
            // kept where it does better on both the passing share and the deviation from the
            // cloud (on a trail network's cloud its scaffold can tear, so it is no default)
            let height = lay(SheetMap::Height)?;
            if height.1.failing_quads as f64 <= FOLD_FAILING_SHARE * height.1.quads as f64 {
                return Ok(height);
            }
            match lay(SheetMap::Conformal) {
                Ok(mut conformal)
                    if conformal.1.passing_share() > height.1.passing_share()
                        && conformal.1.p95_height_deviation <= height.1.p95_height_deviation =>
                {
                    conformal.1.height_failing_quads = Some(height.1.failing_quads);
                    Ok(conformal)
                }
                _ => Ok(height),
            }
        }
        m => lay(m),
    }
}

/// Lay the grid on `map` (`Height` or `Conformal`), smooth and fair it.
fn lay_sheet(
    cloud: &OrientedCloud,
    fit: &crate::geom::PlaneFit,
    n: DVec3,
    map: SheetMap,
    p: &SheetParams,
    thresholds: &QualityThresholds,
    base: SheetStats,
) -> Result<(QuadMesh, SheetStats), MeshError> {
    let (pts, cell) = (&cloud.points, base.cell);
    let mut stats = SheetStats { map, ..base };
    let (topology, mut positions, normals, kept) = if map == SheetMap::Conformal {
        let u = unfold_nodes(pts, &cloud.normals, cell, p)?;
        stats.grid = [u.cells.nu, u.cells.nv];
        stats.covered_cells = u.stats.covered_cells;
        stats.gap_cells = u.stats.gap_cells;
        stats.pinch_cells = u.stats.pinch_cells;
        stats.dropped_cells = u.stats.dropped_cells;
        stats.dropped_pieces = u.stats.dropped_pieces;
        stats.unfold = Some(u.stats);
        (
            u.topology,
            u.positions,
            u.normals,
            Kept::Points(u.kept_points),
        )
    } else {
        let h = height_nodes(pts, fit, n, cell, p, &mut stats)?;
        let normals = vec![n; h.positions.len()];
        (h.topology, h.positions, normals, Kept::Grid(h.grid))
    };
    let neighbours = &topology.neighbours;
    for _ in 0..p.smoothing {
        positions = smooth_along_normals(&positions, &normals, neighbours, None);
    }
    // fairing where the sheet stays too warped: passes over the corners of the quads that
    // fail a threshold and their neighbours, until none does (a flat grid meets every one)
    let nodes = positions.len();
    while stats.fairing_passes < p.fairing {
        let mut marked = vec![false; nodes];
        let mut any = false;
        for q in &topology.quads {
            let corners = q.map(|v| positions[v as usize]);
            if !element_quality(&corners).passes(thresholds, true) {
                any = true;
                for v in q {
                    marked[*v as usize] = true;
                }
            }
        }
        if !any {
            break;
        }
        // and their neighbours, so a warped corner is not pulled back by its own ring
        let mut grown = marked.clone();
        for v in 0..nodes {
            if marked[v] {
                for &w in &neighbours[v] {
                    grown[w as usize] = true;
                }
            }
        }
        positions = smooth_along_normals(&positions, &normals, neighbours, Some(&grown));
        stats.fairing_passes += 1;
    }
    stats.quads = topology.quads.len();
    stats.failing_quads = topology
        .quads
        .iter()
        .filter(|q| !element_quality(&q.map(|v| positions[v as usize])).passes(thresholds, true))
        .count();
    let mut dev = match kept {
        Kept::Grid(g) => g.deviations(&topology, &positions, n),
        Kept::Points(points) => nearest_node_deviations(&points, &positions, &normals, cell)?,
    };
    let kept = dev.len();
    dev.sort_unstable_by(f64::total_cmp);
    stats.points_kept_share = kept as f64 / pts.len() as f64;
    stats.mean_height_deviation = dev.iter().sum::<f64>() / kept.max(1) as f64;
    stats.p95_height_deviation = dev
        .get(((0.95 * kept.saturating_sub(1) as f64).round()) as usize)
        .copied()
        .unwrap_or(0.0);
    let quads = topology.quads;
    Ok((QuadMesh { positions, quads }, stats))
}

/// The points a shell's deviation is measured on.
enum Kept {
    /// The height field's points in its frame.
    Grid(HeightGrid),
    /// The conformal map's points left after dropping strays.
    Points(Vec<DVec3>),
}

/// The height field's frame and cells, to measure the points' heights over the shell.
struct HeightGrid {
    centroid: DVec3,
    cells: Cells,
    origin: (f64, f64),
    cell: f64,
    /// Points in the frame (u, v, height).
    local: Vec<DVec3>,
}

impl HeightGrid {
    fn cell_of(&self, l: &DVec3) -> usize {
        let i = (((l.x - self.origin.0) / self.cell).floor() as usize).min(self.cells.nu - 1);
        let j = (((l.y - self.origin.1) / self.cell).floor() as usize).min(self.cells.nv - 1);
        j * self.cells.nu + i
    }

    /// Distance along the normal from each point over a kept cell to the shell (bilinear in
    /// each cell).
    fn deviations(&self, topology: &GridTopology, positions: &[DVec3], n: DVec3) -> Vec<f64> {
        let (nu, mu, cell) = (self.cells.nu, topology.mu, self.cell);
        let (u0, v0) = self.origin;
        self.local
            .iter()
            .filter(|l| self.cells.on[self.cell_of(l)])
            .map(|l| {
                let c = self.cell_of(l);
                let (i, j) = (c % nu, c / nu);
                let s = ((l.x - u0) / cell - i as f64).clamp(0.0, 1.0);
                let t = ((l.y - v0) / cell - j as f64).clamp(0.0, 1.0);
                let hn = |a: usize, b: usize| {
                    (positions[topology.node[b * mu + a] as usize] - self.centroid).dot(n)
                };
                let hb = (1.0 - s) * (1.0 - t) * hn(i, j)
                    + s * (1.0 - t) * hn(i + 1, j)
                    + s * t * hn(i + 1, j + 1)
                    + (1.0 - s) * t * hn(i, j + 1);
                (l.z - hb).abs()
            })
            .collect()
    }
}

/// The height field's nodes before smoothing.
struct HeightNodes {
    topology: GridTopology,
    positions: Vec<DVec3>,
    grid: HeightGrid,
}

/// Steps 1 to 4 of the module docs: cells over the principal plane, node heights by moving
/// least squares.
fn height_nodes(
    pts: &[DVec3],
    fit: &crate::geom::PlaneFit,
    n: DVec3,
    cell: f64,
    p: &SheetParams,
    stats: &mut SheetStats,
) -> Result<HeightNodes, MeshError> {
    let e1 = fit.axes[2];
    let e2 = n.cross(e1);
    let c0 = fit.centroid;
    let local: Vec<DVec3> = pts
        .iter()
        .map(|&q| {
            let d = q - c0;
            DVec3::new(d.dot(e1), d.dot(e2), d.dot(n))
        })
        .collect();
    let (mut umin, mut umax, mut vmin, mut vmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for l in &local {
        umin = umin.min(l.x);
        umax = umax.max(l.x);
        vmin = vmin.min(l.y);
        vmax = vmax.max(l.y);
    }
    // a rim of empty cells wider than the closing, so dilation never reaches the grid's edge
    let rim = p.closing + 1;
    let nu = ((umax - umin) / cell).floor() as usize + 1 + 2 * rim;
    let nv = ((vmax - vmin) / cell).floor() as usize + 1 + 2 * rim;
    if nu.saturating_mul(nv) > MAX_CELLS {
        return Err(MeshError::Parameter {
            name: "method.cell",
            message: format!(
                "a {cell} m cell makes a {nu} x {nv} grid (more than {MAX_CELLS} cells): give a larger cell"
            ),
        });
    }
    let u0 = umin - rim as f64 * cell;
    let v0 = vmin - rim as f64 * cell;
    let mut grid = HeightGrid {
        centroid: c0,
        cells: Cells {
            nu,
            nv,
            on: Vec::new(),
        },
        origin: (u0, v0),
        cell,
        local,
    };
    let mut counts = vec![0usize; nu * nv];
    for l in &grid.local {
        counts[grid.cell_of(l)] += 1;
    }
    // the count of the cell a median point lies in
    let mut seen: Vec<usize> = grid.local.iter().map(|l| counts[grid.cell_of(l)]).collect();
    seen.sort_unstable();
    let typical = seen[seen.len() / 2];
    let min_points = ((p.min_density * typical as f64).ceil() as usize).max(1);
    let cells = &mut grid.cells;
    cells.on = counts.iter().map(|&c| c >= min_points).collect();
    let covered_cells = cells.count();
    for _ in 0..p.closing {
        cells.morph(true);
    }
    for _ in 0..p.closing {
        cells.morph(false);
    }
    let closing_cells = cells.count().saturating_sub(covered_cells);
    let super::cells::Tidied {
        gap_cells,
        pinch_cells,
        dropped_cells,
        dropped_pieces,
    } = cells.tidy(&counts);
    if cells.count() == 0 {
        return Err(MeshError::Parameter {
            name: "method",
            message: "no grid cell holds enough points: lower min_density or enlarge the cell"
                .into(),
        });
    }
    *stats = SheetStats {
        grid: [nu, nv],
        min_points,
        covered_cells,
        closing_cells,
        gap_cells,
        pinch_cells,
        dropped_cells,
        dropped_pieces,
        ..*stats
    };
    let topology = GridTopology::new(cells);
    let mu = topology.mu;
    // node heights: a weighted least-squares plane through the points around each node
    let flat: Vec<DVec3> = grid
        .local
        .iter()
        .map(|l| DVec3::new(l.x, l.y, 0.0))
        .collect();
    let index = PointIndex::build(&flat)?;
    let reach = 1.5 * cell;
    let mut hits = Vec::new();
    let height: Vec<Option<f64>> = topology
        .ids
        .iter()
        .map(|&k| {
            let q = (u0 + (k % mu) as f64 * cell, v0 + (k / mu) as f64 * cell);
            index.within_into(DVec3::new(q.0, q.1, 0.0), reach, &mut hits);
            let near: Vec<DVec3> = hits
                .iter()
                .map(|h| {
                    let l = grid.local[h.index as usize];
                    DVec3::new(l.x - q.0, l.y - q.1, l.z)
                })
                .collect();
            mls_height(&near, cell)
        })
        .collect();
    let h = fill_missing(height, &topology.neighbours);
    let positions = topology
        .ids
        .iter()
        .zip(&h)
        .map(|(&k, &hk)| {
            let u = u0 + (k % mu) as f64 * cell;
            let v = v0 + (k / mu) as f64 * cell;
            c0 + u * e1 + v * e2 + hk * n
        })
        .collect();
    Ok(HeightNodes {
        topology,
        positions,
        grid,
    })
}

/// Values of nodes without one: the mean of their known neighbours, spreading inward (Jacobi
/// sweeps); a piece with no known value at all takes the default (on the plane, at the origin).
pub(super) fn fill_missing<T>(mut values: Vec<Option<T>>, neighbours: &[Vec<u32>]) -> Vec<T>
where
    T: Copy + Default + std::iter::Sum + std::ops::Div<f64, Output = T>,
{
    let known = |v: &[Option<T>]| v.iter().filter(|h| h.is_some()).count();
    while values.iter().any(Option::is_none) {
        let next: Vec<Option<T>> = (0..values.len())
            .map(|v| {
                values[v].or_else(|| {
                    let near: Vec<T> = neighbours[v]
                        .iter()
                        .filter_map(|&w| values[w as usize])
                        .collect();
                    (!near.is_empty()).then(|| near.iter().copied().sum::<T>() / near.len() as f64)
                })
            })
            .collect();
        if known(&next) == known(&values) {
            values = next.into_iter().map(|h| h.or(Some(T::default()))).collect();
            break;
        }
        values = next;
    }
    values.into_iter().map(Option::unwrap_or_default).collect()
}

/// One Laplacian pass (weight 1/2) moving each node (each `mask`ed node) along its normal only:
/// by half the normal component of its neighbours' mean offset.
fn smooth_along_normals(
    positions: &[DVec3],
    normals: &[DVec3],
    neighbours: &[Vec<u32>],
    mask: Option<&[bool]>,
) -> Vec<DVec3> {
    (0..positions.len())
        .map(|v| {
            let nb = &neighbours[v];
            if nb.is_empty() || mask.is_some_and(|m| !m[v]) {
                return positions[v];
            }
            let mean = nb.iter().map(|&w| positions[w as usize]).sum::<DVec3>() / nb.len() as f64;
            let m = normals[v];
            positions[v] + 0.5 * (mean - positions[v]).dot(m) * m
        })
        .collect()
}

/// Distance of each point within `cell` of a node to that nearest node's tangent plane.
fn nearest_node_deviations(
    points: &[DVec3],
    positions: &[DVec3],
    normals: &[DVec3],
    cell: f64,
) -> Result<Vec<f64>, MeshError> {
    let index = PointIndex::build(positions)?;
    Ok(points
        .iter()
        .filter_map(|&q| {
            let hit = index.nearest_one(q)?;
            (hit.distance <= cell).then(|| {
                let k = hit.index as usize;
                (q - positions[k]).dot(normals[k]).abs()
            })
        })
        .collect())
}

/// Height at a node from the points `pts` around it (offsets (du, dv) from the node in the
/// plane, height z): a weighted least-squares plane h = a + b du + c dv evaluated at the node (a
/// moving-least-squares fit of degree 1, Levin 2003: exact for a sloped plane even where the
/// points lie on one side, as on the rim). Weights are Gaussian, exp(-(d / cell)^2) of the
/// in-plane distance d, then once more times Cauchy weights 1 / (1 + (r / sigma)^2) on the
/// residuals r, sigma their weighted spread (at least a quarter cell), so a fold or a stray
/// plane does not drag the node. Falls back to the weighted mean where the points do not span
/// the plane; `None` without points.
pub(super) fn mls_height(pts: &[DVec3], cell: f64) -> Option<f64> {
    if pts.is_empty() {
        return None;
    }
    let w0: Vec<f64> = pts
        .iter()
        .map(|p| (-(p.x * p.x + p.y * p.y) / (cell * cell)).exp())
        .collect();
    let fit = |w: &[f64]| -> [f64; 3] {
        let sw: f64 = w.iter().sum();
        let mean = pts.iter().zip(w).map(|(p, w)| w * p.z).sum::<f64>() / sw;
        // normal equations of the weighted plane fit, in units of the cell for conditioning
        let mut m = [[0.0f64; 3]; 3];
        let mut r = [0.0f64; 3];
        for (p, &wk) in pts.iter().zip(w) {
            let b = [1.0, p.x / cell, p.y / cell];
            for a in 0..3 {
                for c in 0..3 {
                    m[a][c] += wk * b[a] * b[c];
                }
                r[a] += wk * b[a] * p.z;
            }
        }
        let det = glam::DMat3::from_cols_array_2d(&m).determinant();
        if pts.len() < 3 || det.abs() < 1e-6 * sw * sw * sw {
            return [mean, 0.0, 0.0];
        }
        let sol = glam::DMat3::from_cols_array_2d(&m).inverse() * DVec3::from_array(r);
        [sol.x, sol.y / cell, sol.z / cell]
    };
    let residual = |c: [f64; 3], p: &DVec3| p.z - (c[0] + c[1] * p.x + c[2] * p.y);
    let c0 = fit(&w0);
    let sw: f64 = w0.iter().sum();
    let var = pts
        .iter()
        .zip(&w0)
        .map(|(p, w)| w * residual(c0, p).powi(2))
        .sum::<f64>()
        / sw;
    let sigma = var.sqrt().max(0.25 * cell);
    let w1: Vec<f64> = pts
        .iter()
        .zip(&w0)
        .map(|(p, w)| w / (1.0 + (residual(c0, p) / sigma).powi(2)))
        .collect();
    Some(fit(&w1)[0])
}
