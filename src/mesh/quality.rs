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

/// Quality of triangle `p`: aspect, and the smallest and largest corner angles from the
/// extreme corner cosines (the arc cosine falls as the cosine rises, so two arc cosines give
/// both; each cosine is the one `angle_between` takes, so are the angles).
fn triangle_quality(p: &[DVec3; 3]) -> ElementQuality {
    let side = [p[1] - p[0], p[2] - p[1], p[0] - p[2]];
    let len2 = side.map(|s| s.length_squared());
    let len = len2.map(f64::sqrt);
    let (lmax, lmin) = (
        len[0].max(len[1]).max(len[2]),
        len[0].min(len[1]).min(len[2]),
    );
    // corner k between the sides leaving it: to corner k + 1 and to corner k - 1
    let cosine = |k: usize| {
        let (a, b) = (side[k], -side[(k + 2) % 3]);
        (a.dot(b) / (len2[k] * len2[(k + 2) % 3]).sqrt()).clamp(-1.0, 1.0)
    };
    let c = [cosine(0), cosine(1), cosine(2)];
    // NaN cosines (a zero side) are skipped, as the angle folds below skip NaN angles
    let cmax = c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let cmin = c.iter().copied().fold(f64::INFINITY, f64::min);
    sides_and_angles(
        lmin,
        lmax,
        cmax.clamp(-1.0, 1.0).acos().to_degrees().min(180.0),
        cmin.clamp(-1.0, 1.0).acos().to_degrees().max(0.0),
    )
}

/// The quality of an element as far as its shortest and longest side (model units) and its
/// smallest and largest corner angle (degrees) decide it: the aspect ratio lmax / lmin
/// (infinite for a zero side) and the angles; warpage, skew and taper 0 and the Jacobian
/// ratio 1, as for a triangle (a quad's own measures are set after).
fn sides_and_angles(
    lmin: f64,
    lmax: f64,
    min_angle_deg: f64,
    max_angle_deg: f64,
) -> ElementQuality {
    ElementQuality {
        aspect: if lmin > 0.0 {
            lmax / lmin
        } else {
            f64::INFINITY
        },
        warpage_deg: 0.0,
        skew_deg: 0.0,
        jacobian: 1.0,
        min_angle_deg,
        max_angle_deg,
        taper: 0.0,
    }
}

/// Quality of the polygon with corners `p` (3 or 4, counter-clockwise).
pub fn element_quality(p: &[DVec3]) -> ElementQuality {
    if let Ok(t) = <&[DVec3; 3]>::try_from(p) {
        return triangle_quality(t);
    }
    let n = p.len();
    let edges = (0..n).map(|k| p[k].distance(p[(k + 1) % n]));
    let lmax = edges.clone().fold(0.0, f64::max);
    let lmin = edges.fold(f64::INFINITY, f64::min);
    let angles = (0..n).map(|k| angle_deg(p[(k + 1) % n] - p[k], p[(k + n - 1) % n] - p[k]));
    let mut q = sides_and_angles(
        lmin,
        lmax,
        angles.clone().fold(180.0, f64::min),
        angles.fold(0.0, f64::max),
    );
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

/// Summary of metric `f` over the elements `q`. One pass finds the extremes and the count
/// over the threshold; the median is found by selection (linear, not a sort) over a column
/// built only when the values differ (a metric that is constant over the mesh, as warpage,
/// skew, Jacobian and taper are on triangles, has it at hand).
fn summary(
    q: &[ElementQuality],
    f: fn(&ElementQuality) -> f64,
    threshold: f64,
    lower_is_bad: bool,
) -> MetricSummary {
    use std::cmp::Ordering;
    let (mut min, mut max, mut over) = (None::<f64>, None::<f64>, 0usize);
    for e in q {
        let x = f(e);
        over += usize::from(if lower_is_bad {
            x < threshold
        } else {
            x > threshold
        });
        if min.is_none_or(|m| x.total_cmp(&m) == Ordering::Less) {
            min = Some(x);
        }
        if max.is_none_or(|m| x.total_cmp(&m) != Ordering::Less) {
            max = Some(x);
        }
    }
    let median = match (min, max) {
        (Some(lo), Some(hi)) if lo.total_cmp(&hi) == Ordering::Equal => lo,
        (Some(_), Some(_)) => {
            // selected on integer keys in the order of `f64::total_cmp` (a third fewer
            // instructions than comparing floats by it; the same element, each key being one
            // bit pattern)
            let mut v: Vec<i64> = q.iter().map(|e| total_order_key(f(e))).collect();
            let mid = v.len() / 2;
            from_total_order_key(*v.select_nth_unstable(mid).1)
        }
        _ => 0.0,
    };
    MetricSummary {
        min: min.unwrap_or(0.0),
        median,
        max: max.unwrap_or(0.0),
        over_threshold: over,
        threshold,
    }
}

/// The integer whose order is that of [`f64::total_cmp`] on `x` (the transform that method
/// applies before comparing: negative values get their magnitude bits flipped).
fn total_order_key(x: f64) -> i64 {
    let bits = x.to_bits() as i64;
    bits ^ ((((bits >> 63) as u64) >> 1) as i64)
}

/// Inverse of [`total_order_key`] (the transform is its own inverse: it keeps the sign bit).
fn from_total_order_key(key: i64) -> f64 {
    f64::from_bits((key ^ ((((key >> 63) as u64) >> 1) as i64)) as u64)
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
    use rayon::prelude::*;
    let q = mesh_quality(mesh);
    let nt = mesh.triangles.len();
    let any_quad = !mesh.quads.is_empty();
    let (amin, amax) = if any_quad {
        (t.quad_min_angle_deg, t.quad_max_angle_deg)
    } else {
        (t.tria_min_angle_deg, t.tria_max_angle_deg)
    };
    // (measure, threshold, lower is bad, its value on every triangle if it has one)
    type Metric = (fn(&ElementQuality) -> f64, f64, bool, Option<f64>);
    let metrics: [Metric; 7] = [
        (|e| e.aspect, t.aspect, false, None),
        (|e| e.warpage_deg, t.warpage_deg, false, Some(0.0)),
        (|e| e.skew_deg, t.skew_deg, false, Some(0.0)),
        (|e| e.jacobian, t.jacobian, true, Some(1.0)),
        (|e| e.min_angle_deg, amin, true, None),
        (|e| e.max_angle_deg, amax, false, None),
        (|e| e.taper, t.taper, false, Some(0.0)),
    ];
    // the seven summaries side by side (each a pure function of `q`: no order reaches them);
    // a measure that is the same on every element of an all-triangle mesh is summarised
    // without a pass, as the pass would (min = median = max, all over the threshold or none)
    let s: Vec<MetricSummary> = metrics
        .par_iter()
        .map(|&(f, threshold, lower, on_triangles)| match on_triangles {
            Some(c) if !any_quad && !q.is_empty() => MetricSummary {
                min: c,
                median: c,
                max: c,
                over_threshold: if (lower && c < threshold) || (!lower && c > threshold) {
                    q.len()
                } else {
                    0
                },
                threshold,
            },
            _ => summary(&q, f, threshold, lower),
        })
        .collect();
    let (passing, inverted) = q
        .par_iter()
        .enumerate()
        .with_min_len(4096)
        .map(|(i, e)| {
            (
                usize::from(e.passes(t, i >= nt)),
                usize::from(e.jacobian <= 0.0),
            )
        })
        .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    QualityReport {
        aspect: s[0],
        warpage_deg: s[1],
        skew_deg: s[2],
        jacobian: s[3],
        min_angle_deg: s[4],
        max_angle_deg: s[5],
        taper: s[6],
        elements_passing: passing,
        passing_pct: 100.0 * passing as f64 / q.len().max(1) as f64,
        inverted,
    }
}
