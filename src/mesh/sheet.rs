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
//! The mesh is a height field over the principal plane: a sheet that folds back over that plane
//! (a tube, a closed dome) is flattened to its mean height there; such clouds need ball
//! pivoting.

use super::quality::{QualityThresholds, element_quality};
use super::{MeshError, OrientedCloud, QuadMesh};
use crate::geom::{PointIndex, fit_plane};
use glam::DVec3;
use std::collections::VecDeque;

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
}

impl Default for SheetParams {
    fn default() -> Self {
        Self {
            cell: 0.0,
            min_density: 0.25,
            closing: 1,
            smoothing: 4,
            fairing: 1000,
        }
    }
}

/// What sheet remeshing did (report key `sheet`).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct SheetStats {
    /// Cell edge used (m).
    pub cell: f64,
    /// Grid cells along the two principal directions.
    pub grid: [usize; 2],
    /// Unit normal of the principal plane (the height direction).
    pub plane_normal: [f64; 3],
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
    /// Cells dropped with the pieces other than the largest.
    pub dropped_cells: usize,
    /// Pieces dropped.
    pub dropped_pieces: usize,
    /// Share of the cloud's points over the kept cells.
    pub points_kept_share: f64,
    /// Mean distance along the normal from the kept points to the shell (m).
    pub mean_height_deviation: f64,
    /// 95th percentile of that distance (m).
    pub p95_height_deviation: f64,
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
const MAX_CELLS: usize = 4_000_000;

/// A boolean cell grid, row-major (`i` along the first axis).
struct Cells {
    nu: usize,
    nv: usize,
    on: Vec<bool>,
}

impl Cells {
    fn at(&self, i: isize, j: isize) -> bool {
        i >= 0
            && j >= 0
            && (i as usize) < self.nu
            && (j as usize) < self.nv
            && self.on[j as usize * self.nu + i as usize]
    }

    fn count(&self) -> usize {
        self.on.iter().filter(|c| **c).count()
    }

    /// One pass of dilation (`grow`) or erosion by the 3x3 square.
    fn morph(&mut self, grow: bool) {
        let mut next = self.on.clone();
        for j in 0..self.nv as isize {
            for i in 0..self.nu as isize {
                let mut any = false;
                let mut all = true;
                for dj in -1..=1 {
                    for di in -1..=1 {
                        let c = self.at(i + di, j + dj);
                        any |= c;
                        all &= c;
                    }
                }
                next[j as usize * self.nu + i as usize] = if grow { any } else { all };
            }
        }
        self.on = next;
    }

    /// Edge-connected pieces of the cells that are `on == value`: a label per cell (usize::MAX
    /// for the others) and the size of each piece, labelled in row-major order of first cell.
    fn pieces(&self, value: bool) -> (Vec<usize>, Vec<usize>) {
        let mut label = vec![usize::MAX; self.on.len()];
        let mut sizes = Vec::new();
        let mut queue = VecDeque::new();
        for start in 0..self.on.len() {
            if self.on[start] != value || label[start] != usize::MAX {
                continue;
            }
            let l = sizes.len();
            let mut size = 0;
            label[start] = l;
            queue.push_back(start);
            while let Some(c) = queue.pop_front() {
                size += 1;
                let (i, j) = ((c % self.nu) as isize, (c / self.nu) as isize);
                for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                    let (a, b) = (i + di, j + dj);
                    if a < 0 || b < 0 || a as usize >= self.nu || b as usize >= self.nv {
                        continue;
                    }
                    let n = b as usize * self.nu + a as usize;
                    if self.on[n] == value && label[n] == usize::MAX {
                        label[n] = l;
                        queue.push_back(n);
                    }
                }
            }
            sizes.push(size);
        }
        (label, sizes)
    }

    /// Turn on every off cell not edge-connected to the grid's rim; returns the cells added.
    fn fill_gaps(&mut self) -> usize {
        let (label, _) = self.pieces(false);
        let mut outside = vec![false; label.len().max(1)];
        for j in 0..self.nv {
            for i in 0..self.nu {
                if i == 0 || j == 0 || i + 1 == self.nu || j + 1 == self.nv {
                    let l = label[j * self.nu + i];
                    if l != usize::MAX {
                        outside[l] = true;
                    }
                }
            }
        }
        let mut added = 0;
        for (c, l) in label.iter().enumerate() {
            if *l != usize::MAX && !outside[*l] {
                self.on[c] = true;
                added += 1;
            }
        }
        added
    }

    /// Keep the largest edge-connected piece (the first in row-major order on a tie); returns
    /// (cells dropped, pieces dropped).
    fn keep_largest(&mut self) -> (usize, usize) {
        let (label, sizes) = self.pieces(true);
        let Some(best) = (0..sizes.len()).max_by_key(|&l| (sizes[l], std::cmp::Reverse(l))) else {
            return (0, 0);
        };
        let mut dropped = 0;
        for (c, l) in label.iter().enumerate() {
            if *l != usize::MAX && *l != best {
                self.on[c] = false;
                dropped += 1;
            }
        }
        (dropped, sizes.len() - 1)
    }

    /// Join cells that meet only at a corner by turning on one of the two other cells at that
    /// corner (the one holding more points, the first on a tie); returns the cells added.
    fn join_corners(&mut self, counts: &[usize]) -> usize {
        let mut added = 0;
        loop {
            let mut changed = false;
            for j in 1..self.nv {
                for i in 1..self.nu {
                    // the four cells around grid node (i, j)
                    let c = [
                        (j - 1) * self.nu + i - 1,
                        (j - 1) * self.nu + i,
                        j * self.nu + i,
                        j * self.nu + i - 1,
                    ];
                    let on = c.map(|k| self.on[k]);
                    let pick = match on {
                        [true, false, true, false] => Some((c[1], c[3])),
                        [false, true, false, true] => Some((c[0], c[2])),
                        _ => None,
                    };
                    if let Some((a, b)) = pick {
                        let k = if counts[b] > counts[a] { b } else { a };
                        self.on[k] = true;
                        added += 1;
                        changed = true;
                    }
                }
            }
            if !changed {
                return added;
            }
        }
    }
}

/// Resample an oriented cloud that samples one open sheet onto an even quad grid over its
/// principal plane (see the module docs). Quads are counter-clockwise seen from the side the
/// plane normal points to (upward where the plane is not vertical).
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
    if fit.is_line_like() {
        return Err(MeshError::Parameter {
            name: "method",
            message: "the cloud lies along a line: it spans no sheet".into(),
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
    let cell_of = |l: &DVec3| {
        let i = (((l.x - u0) / cell).floor() as usize).min(nu - 1);
        let j = (((l.y - v0) / cell).floor() as usize).min(nv - 1);
        j * nu + i
    };
    let mut counts = vec![0usize; nu * nv];
    for l in &local {
        counts[cell_of(l)] += 1;
    }
    // the count of the cell a median point lies in
    let mut seen: Vec<usize> = local.iter().map(|l| counts[cell_of(l)]).collect();
    seen.sort_unstable();
    let typical = seen[seen.len() / 2];
    let min_points = ((p.min_density * typical as f64).ceil() as usize).max(1);
    let mut cells = Cells {
        nu,
        nv,
        on: counts.iter().map(|&c| c >= min_points).collect(),
    };
    let covered_cells = cells.count();
    for _ in 0..p.closing {
        cells.morph(true);
    }
    for _ in 0..p.closing {
        cells.morph(false);
    }
    let closing_cells = cells.count().saturating_sub(covered_cells);
    // join corner contacts first, so pieces meeting at a corner stay in the shell
    let mut pinch_cells = cells.join_corners(&counts);
    let (dropped_cells, dropped_pieces) = cells.keep_largest();
    let mut gap_cells = 0;
    loop {
        let g = cells.fill_gaps();
        let c = cells.join_corners(&counts);
        gap_cells += g;
        pinch_cells += c;
        if g == 0 && c == 0 {
            break;
        }
    }
    if cells.count() == 0 {
        return Err(MeshError::Parameter {
            name: "method",
            message: "no grid cell holds enough points: lower min_density or enlarge the cell"
                .into(),
        });
    }

    // grid nodes of the kept cells, numbered in row-major order
    let (mu, mv) = (nu + 1, nv + 1);
    let mut node = vec![u32::MAX; mu * mv];
    let mut quads_ij = Vec::new();
    for j in 0..nv {
        for i in 0..nu {
            if cells.on[j * nu + i] {
                quads_ij.push((i, j));
                for (a, b) in [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)] {
                    node[b * mu + a] = 0;
                }
            }
        }
    }
    let mut ids = Vec::new();
    for (k, slot) in node.iter_mut().enumerate() {
        if *slot == 0 {
            *slot = ids.len() as u32;
            ids.push(k);
        }
    }
    // node heights: Gaussian-weighted mean of nearby point heights, once reweighted
    let flat: Vec<DVec3> = local.iter().map(|l| DVec3::new(l.x, l.y, 0.0)).collect();
    let index = PointIndex::build(&flat)?;
    let reach = 1.5 * cell;
    let mut hits = Vec::new();
    let mut height: Vec<Option<f64>> = ids
        .iter()
        .map(|&k| {
            let q = DVec3::new(
                u0 + (k % mu) as f64 * cell,
                v0 + (k / mu) as f64 * cell,
                0.0,
            );
            index.within_into(q, reach, &mut hits);
            weighted_height(&hits, &local, (q.x, q.y), cell)
        })
        .collect();
    // neighbours of each node along the grid lines of kept cells
    let edge_used = |a: usize, b: usize| node[a] != u32::MAX && node[b] != u32::MAX;
    let neighbours: Vec<Vec<u32>> = ids
        .iter()
        .map(|&k| {
            let (i, j) = (k % mu, k / mu);
            let mut out = Vec::with_capacity(4);
            let cell_on = |ci: isize, cj: isize| cells.at(ci, cj);
            let (ii, jj) = (i as isize, j as isize);
            // an edge exists when a kept cell lies on one of its sides
            if i + 1 < mu && edge_used(k, k + 1) && (cell_on(ii, jj - 1) || cell_on(ii, jj)) {
                out.push(node[k + 1]);
            }
            if i > 0 && edge_used(k, k - 1) && (cell_on(ii - 1, jj - 1) || cell_on(ii - 1, jj)) {
                out.push(node[k - 1]);
            }
            if j + 1 < mv && edge_used(k, k + mu) && (cell_on(ii - 1, jj) || cell_on(ii, jj)) {
                out.push(node[k + mu]);
            }
            if j > 0 && edge_used(k, k - mu) && (cell_on(ii - 1, jj - 1) || cell_on(ii, jj - 1)) {
                out.push(node[k - mu]);
            }
            out
        })
        .collect();
    // nodes without points: mean of known neighbours, spreading inward (Jacobi sweeps)
    while height.iter().any(Option::is_none) {
        let next: Vec<Option<f64>> = (0..ids.len())
            .map(|v| {
                height[v].or_else(|| {
                    let known: Vec<f64> = neighbours[v]
                        .iter()
                        .filter_map(|&w| height[w as usize])
                        .collect();
                    (!known.is_empty()).then(|| known.iter().sum::<f64>() / known.len() as f64)
                })
            })
            .collect();
        if next.iter().filter(|h| h.is_some()).count()
            == height.iter().filter(|h| h.is_some()).count()
        {
            // only possible for a piece with no point near any node: put it on the plane
            height = next.into_iter().map(|h| h.or(Some(0.0))).collect();
            break;
        }
        height = next;
    }
    let mut h: Vec<f64> = height.into_iter().map(|h| h.unwrap_or(0.0)).collect();
    for _ in 0..p.smoothing {
        h = (0..ids.len())
            .map(|v| {
                let nb = &neighbours[v];
                if nb.is_empty() {
                    return h[v];
                }
                let mean = nb.iter().map(|&w| h[w as usize]).sum::<f64>() / nb.len() as f64;
                0.5 * h[v] + 0.5 * mean
            })
            .collect();
    }
    let place = |h: &[f64]| -> Vec<DVec3> {
        ids.iter()
            .zip(h)
            .map(|(&k, &hk)| {
                let u = u0 + (k % mu) as f64 * cell;
                let v = v0 + (k / mu) as f64 * cell;
                c0 + u * e1 + v * e2 + hk * n
            })
            .collect()
    };
    let quads: Vec<[u32; 4]> = quads_ij
        .iter()
        .map(|&(i, j)| {
            [
                node[j * mu + i],
                node[j * mu + i + 1],
                node[(j + 1) * mu + i + 1],
                node[(j + 1) * mu + i],
            ]
        })
        .collect();
    // fairing where the sheet stays too warped: Laplacian passes over the corners of the quads
    // that fail a threshold, until none does (a flat grid meets every one)
    let mut fairing_passes = 0;
    let mut grown = vec![false; ids.len()];
    while fairing_passes < p.fairing {
        let positions = place(&h);
        let mut marked = vec![false; ids.len()];
        let mut any = false;
        for q in &quads {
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
        for v in 0..ids.len() {
            if marked[v] {
                for &w in &neighbours[v] {
                    grown[w as usize] = true;
                }
                grown[v] = true;
            }
        }
        let marked = std::mem::replace(&mut grown, vec![false; ids.len()]);
        h = (0..ids.len())
            .map(|v| {
                let nb = &neighbours[v];
                if !marked[v] || nb.is_empty() {
                    return h[v];
                }
                let mean = nb.iter().map(|&w| h[w as usize]).sum::<f64>() / nb.len() as f64;
                0.5 * h[v] + 0.5 * mean
            })
            .collect();
        fairing_passes += 1;
    }
    let positions = place(&h);
    // how far the kept points lie from the shell, along the normal (bilinear in each cell)
    let mut dev: Vec<f64> = local
        .iter()
        .filter(|l| cells.on[cell_of(l)])
        .map(|l| {
            let c = cell_of(l);
            let (i, j) = (c % nu, c / nu);
            let s = ((l.x - u0) / cell - i as f64).clamp(0.0, 1.0);
            let t = ((l.y - v0) / cell - j as f64).clamp(0.0, 1.0);
            let hn = |a: usize, b: usize| h[node[b * mu + a] as usize];
            let hb = (1.0 - s) * (1.0 - t) * hn(i, j)
                + s * (1.0 - t) * hn(i + 1, j)
                + s * t * hn(i + 1, j + 1)
                + (1.0 - s) * t * hn(i, j + 1);
            (l.z - hb).abs()
        })
        .collect();
    let kept = dev.len();
    dev.sort_unstable_by(f64::total_cmp);
    let stats = SheetStats {
        cell,
        grid: [nu, nv],
        plane_normal: n.to_array(),
        min_points,
        covered_cells,
        closing_cells,
        gap_cells,
        pinch_cells,
        fairing_passes,
        dropped_cells,
        dropped_pieces,
        points_kept_share: kept as f64 / local.len() as f64,
        mean_height_deviation: dev.iter().sum::<f64>() / kept.max(1) as f64,
        p95_height_deviation: dev
            .get(((0.95 * kept.saturating_sub(1) as f64).round()) as usize)
            .copied()
            .unwrap_or(0.0),
    };
    Ok((QuadMesh { positions, quads }, stats))
}

/// Height at a node from the points `hits` around it (`d` their offsets from the node in the
/// plane): a weighted least-squares plane h = a + b du + c dv evaluated at the node (a
/// moving-least-squares fit of degree 1, Levin 2003: exact for a sloped plane even where the
/// points lie on one side, as on the rim). Weights are Gaussian, exp(-(d / cell)^2), then once
/// more times Cauchy weights 1 / (1 + (r / sigma)^2) on the residuals r, sigma their weighted
/// spread (at least a quarter cell), so a fold or a stray plane does not drag the node. Falls
/// back to the weighted mean where the points do not span the plane.
fn weighted_height(
    hits: &[crate::geom::Hit<f64>],
    local: &[DVec3],
    node: (f64, f64),
    cell: f64,
) -> Option<f64> {
    if hits.is_empty() {
        return None;
    }
    let pts: Vec<DVec3> = hits
        .iter()
        .map(|h| {
            let l = local[h.index as usize];
            DVec3::new(l.x - node.0, l.y - node.1, l.z)
        })
        .collect();
    let w0: Vec<f64> = hits
        .iter()
        .map(|h| (-(h.distance / cell).powi(2)).exp())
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

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(rows: &[&str]) -> Cells {
        let nv = rows.len();
        let nu = rows[0].len();
        let mut on = vec![false; nu * nv];
        for (j, r) in rows.iter().enumerate() {
            for (i, ch) in r.chars().enumerate() {
                on[j * nu + i] = ch == '#';
            }
        }
        Cells { nu, nv, on }
    }

    #[test]
    fn corner_contact_is_joined_by_one_cell() {
        let mut c = cells(&["....", ".#..", "..#.", "...."]);
        let counts = vec![0; 16];
        assert_eq!(c.join_corners(&counts), 1);
        assert_eq!(c.pieces(true).1, vec![3]);
    }

    #[test]
    fn interior_gap_is_filled_and_the_largest_piece_kept() {
        let mut c = cells(&[".......", ".###...", ".#.#.#.", ".###...", "......."]);
        assert_eq!(c.keep_largest(), (1, 1));
        assert_eq!(c.fill_gaps(), 1);
        assert_eq!(c.count(), 9);
    }

    #[test]
    fn closing_bridges_a_one_cell_gap() {
        let mut c = cells(&[".......", ".##.##.", ".##.##.", "......."]);
        c.morph(true);
        c.morph(false);
        assert_eq!(c.pieces(true).1, vec![10]);
    }
}
