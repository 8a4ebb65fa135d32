//! Shell element quality: aspect ratio, warpage, skew, Jacobian ratio, interior angles and
//! taper, with configurable thresholds (definitions after Altair HyperMesh "How element quality
//! is calculated" and Oasys PRIMER "Max Warpage").

use super::PolyMesh;
use glam::DVec3;

/// Thresholds an element must meet. Defaults follow the common crash-model convention
/// (Altair HyperMesh quality criteria): aspect 5, warpage 15 deg, skew 45 deg, Jacobian 0.6, quad angles 45-135 deg,
/// triangle angles 30-120 deg, taper 0.5.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QualityThresholds {
    /// Largest longest/shortest edge ratio (default 5).
    pub aspect: f64,
    /// Largest warpage (degrees, default 15).
    pub warpage_deg: f64,
    /// Largest skew (degrees, default 45).
    pub skew_deg: f64,
    /// Smallest Jacobian ratio at the 2x2 Gauss points (default 0.6).
    pub jacobian: f64,
    /// Smallest quad interior angle (degrees, default 45).
    pub quad_min_angle_deg: f64,
    /// Largest quad interior angle (degrees, default 135).
    pub quad_max_angle_deg: f64,
    /// Smallest triangle interior angle (degrees, default 30).
    pub tria_min_angle_deg: f64,
    /// Largest triangle interior angle (degrees, default 120).
    pub tria_max_angle_deg: f64,
    /// Largest taper 1 - min corner-triangle area / mean (default 0.5).
    pub taper: f64,
}

impl Default for QualityThresholds {
    fn default() -> Self {
        Self {
            aspect: 5.0,
            warpage_deg: 15.0,
            skew_deg: 45.0,
            jacobian: 0.6,
            quad_min_angle_deg: 45.0,
            quad_max_angle_deg: 135.0,
            tria_min_angle_deg: 30.0,
            tria_max_angle_deg: 120.0,
            taper: 0.5,
        }
    }
}

/// Quality measures of one element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementQuality {
    /// Longest / shortest edge.
    pub aspect: f64,
    /// Warpage (degrees; 0 for triangles).
    pub warpage_deg: f64,
    /// Skew (degrees; 0 for triangles).
    pub skew_deg: f64,
    /// Jacobian ratio min/max over the 2x2 Gauss points (1 for triangles; <= 0 = inverted).
    pub jacobian: f64,
    /// Smallest interior angle (degrees).
    pub min_angle_deg: f64,
    /// Largest interior angle (degrees).
    pub max_angle_deg: f64,
    /// Taper (0 for triangles).
    pub taper: f64,
}

fn angle_deg(a: DVec3, b: DVec3) -> f64 {
    a.angle_between(b).to_degrees()
}

/// Quality of the polygon with corners `p` (3 or 4, counter-clockwise).
pub fn element_quality(p: &[DVec3]) -> ElementQuality {
    let n = p.len();
    let edges = (0..n).map(|k| p[k].distance(p[(k + 1) % n]));
    let lmax = edges.clone().fold(0.0, f64::max);
    let lmin = edges.fold(f64::INFINITY, f64::min);
    let angles = (0..n).map(|k| angle_deg(p[(k + 1) % n] - p[k], p[(k + n - 1) % n] - p[k]));
    let mut q = ElementQuality {
        aspect: if lmin > 0.0 {
            lmax / lmin
        } else {
            f64::INFINITY
        },
        warpage_deg: 0.0,
        skew_deg: 0.0,
        jacobian: 1.0,
        min_angle_deg: angles.clone().fold(180.0, f64::min),
        max_angle_deg: angles.fold(0.0, f64::max),
        taper: 0.0,
    };
    if n != 4 {
        return q;
    }
    // warpage: angle between the normals of the two triangles of each diagonal split, max (PRIMER)
    let split = |a: usize, b: usize, c: usize, d: usize| {
        let n1 = (p[b] - p[a]).cross(p[c] - p[a]);
        let n2 = (p[c] - p[a]).cross(p[d] - p[a]);
        angle_deg(n1, n2)
    };
    q.warpage_deg = split(0, 1, 2, 3).max(split(1, 2, 3, 0));
    // skew: 90 deg minus the angle between the lines joining opposite edge midpoints (HyperMesh)
    let m = |k: usize| 0.5 * (p[k] + p[(k + 1) % 4]);
    let l1 = m(2) - m(0);
    let l2 = m(3) - m(1);
    let theta = angle_deg(l1, l2);
    q.skew_deg = 90.0 - theta.min(180.0 - theta);
    // Jacobian of the bilinear map at the 2x2 Gauss points, in the plane of the mean normal
    let normal = (p[2] - p[0]).cross(p[3] - p[1]).normalize_or_zero();
    let ex = (p[1] - p[0])
        .reject_from_normalized(normal)
        .normalize_or_zero();
    let ey = normal.cross(ex);
    let xy: Vec<(f64, f64)> = p
        .iter()
        .map(|&c| ((c - p[0]).dot(ex), (c - p[0]).dot(ey)))
        .collect();
    let g = 1.0 / 3f64.sqrt();
    let dets: Vec<f64> = [(-g, -g), (g, -g), (g, g), (-g, g)]
        .iter()
        .map(|&(s, t)| {
            // N_i = (1 + s_i s)(1 + t_i t) / 4 with corners (-1,-1), (1,-1), (1,1), (-1,1)
            let ds = [-(1.0 - t), 1.0 - t, 1.0 + t, -(1.0 + t)].map(|v| 0.25 * v);
            let dt = [-(1.0 - s), -(1.0 + s), 1.0 + s, 1.0 - s].map(|v| 0.25 * v);
            let (mut xs, mut ys, mut xt, mut yt) = (0.0, 0.0, 0.0, 0.0);
            for k in 0..4 {
                xs += ds[k] * xy[k].0;
                ys += ds[k] * xy[k].1;
                xt += dt[k] * xy[k].0;
                yt += dt[k] * xy[k].1;
            }
            xs * yt - xt * ys
        })
        .collect();
    let dmax = dets.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let dmin = dets.iter().copied().fold(f64::INFINITY, f64::min);
    q.jacobian = if dmax > 0.0 { dmin / dmax } else { -1.0 };
    // taper: 1 - smallest corner-triangle area / mean corner-triangle area (HyperMesh)
    let corner: Vec<f64> = (0..4)
        .map(|k| {
            0.5 * (p[(k + 1) % 4] - p[k])
                .cross(p[(k + 3) % 4] - p[k])
                .length()
        })
        .collect();
    let mean = corner.iter().sum::<f64>() / 4.0;
    q.taper = if mean > 0.0 {
        1.0 - corner.iter().copied().fold(f64::INFINITY, f64::min) / mean
    } else {
        1.0
    };
    q
}

impl ElementQuality {
    /// True if the element meets every threshold (angle limits by element type).
    pub fn passes(&self, t: &QualityThresholds, quad: bool) -> bool {
        let (amin, amax) = if quad {
            (t.quad_min_angle_deg, t.quad_max_angle_deg)
        } else {
            (t.tria_min_angle_deg, t.tria_max_angle_deg)
        };
        self.aspect <= t.aspect
            && self.warpage_deg <= t.warpage_deg
            && self.skew_deg <= t.skew_deg
            && self.jacobian >= t.jacobian
            && self.min_angle_deg >= amin
            && self.max_angle_deg <= amax
            && self.taper <= t.taper
    }
}

/// Distribution of one measure over the elements and how many fail its threshold.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MetricSummary {
    /// Smallest value.
    pub min: f64,
    /// Median value.
    pub median: f64,
    /// Largest value.
    pub max: f64,
    /// Elements failing the threshold (above it, or below it for Jacobian and minimum angle).
    pub over_threshold: usize,
    /// The threshold.
    pub threshold: f64,
}

/// Quality summary of a mesh (report key `quality`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct QualityReport {
    /// Longest / shortest edge.
    pub aspect: MetricSummary,
    /// Warpage (degrees).
    pub warpage_deg: MetricSummary,
    /// Skew (degrees).
    pub skew_deg: MetricSummary,
    /// Jacobian ratio.
    pub jacobian: MetricSummary,
    /// Smallest interior angle (degrees; threshold of quads if any quad, else of triangles).
    pub min_angle_deg: MetricSummary,
    /// Largest interior angle (degrees).
    pub max_angle_deg: MetricSummary,
    /// Taper.
    pub taper: MetricSummary,
    /// Elements that meet every threshold.
    pub elements_passing: usize,
    /// Percentage of elements that meet every threshold.
    pub passing_pct: f64,
    /// Elements with a Jacobian ratio <= 0 (inverted or degenerate).
    pub inverted: usize,
}

fn summary(mut v: Vec<f64>, threshold: f64, lower_is_bad: bool) -> MetricSummary {
    let over = v
        .iter()
        .filter(|&&x| {
            if lower_is_bad {
                x < threshold
            } else {
                x > threshold
            }
        })
        .count();
    // the order statistics of the sorted values, found in linear time (selection, not a sort)
    let min = v.iter().copied().min_by(f64::total_cmp).unwrap_or(0.0);
    let max = v.iter().copied().max_by(f64::total_cmp).unwrap_or(0.0);
    let mid = v.len() / 2;
    let median = if v.is_empty() {
        0.0
    } else {
        *v.select_nth_unstable_by(mid, f64::total_cmp).1
    };
    MetricSummary {
        min,
        median,
        max,
        over_threshold: over,
        threshold,
    }
}

/// Element quality of every face (triangles first, then quads).
pub fn mesh_quality(mesh: &PolyMesh) -> Vec<ElementQuality> {
    use rayon::prelude::*;
    let corners = |f: &[u32]| {
        let mut p = [DVec3::ZERO; 4];
        for (c, &v) in p.iter_mut().zip(f) {
            *c = mesh.positions[v as usize];
        }
        element_quality(&p[..f.len()])
    };
    // in parallel, collected in face order
    let mut q: Vec<ElementQuality> = mesh.triangles.par_iter().map(|t| corners(t)).collect();
    q.par_extend(mesh.quads.par_iter().map(|f| corners(f)));
    q
}

/// Summarise quality against thresholds.
pub fn quality_report(mesh: &PolyMesh, t: &QualityThresholds) -> QualityReport {
    let q = mesh_quality(mesh);
    let nt = mesh.triangles.len();
    let any_quad = !mesh.quads.is_empty();
    let col = |f: fn(&ElementQuality) -> f64| q.iter().map(f).collect::<Vec<_>>();
    let passing = q
        .iter()
        .enumerate()
        .filter(|(i, e)| e.passes(t, *i >= nt))
        .count();
    QualityReport {
        aspect: summary(col(|e| e.aspect), t.aspect, false),
        warpage_deg: summary(col(|e| e.warpage_deg), t.warpage_deg, false),
        skew_deg: summary(col(|e| e.skew_deg), t.skew_deg, false),
        jacobian: summary(col(|e| e.jacobian), t.jacobian, true),
        min_angle_deg: summary(
            col(|e| e.min_angle_deg),
            if any_quad {
                t.quad_min_angle_deg
            } else {
                t.tria_min_angle_deg
            },
            true,
        ),
        max_angle_deg: summary(
            col(|e| e.max_angle_deg),
            if any_quad {
                t.quad_max_angle_deg
            } else {
                t.tria_max_angle_deg
            },
            false,
        ),
        taper: summary(col(|e| e.taper), t.taper, false),
        elements_passing: passing,
        passing_pct: 100.0 * passing as f64 / q.len().max(1) as f64,
        inverted: q.iter().filter(|e| e.jacobian <= 0.0).count(),
    }
}
