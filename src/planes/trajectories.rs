//! The [`Trajectories`] resource: polylines resampled to a spacing, each sample carrying a
//! rotation-minimising frame, indexed for closest-point-on-segment queries.

use crate::geom::{Hit, PointIndex};
use bevy_ecs::prelude::*;
use glam::Vec3;

/// Why trajectories could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// The spacing is not a positive finite length.
    #[error("the resampling spacing must be a positive length in metres (got {0})")]
    Spacing(f32),
    /// A polyline point is NaN or infinite.
    #[error("polyline {line}, point {point}: coordinate is not finite ({value})")]
    NonFinite {
        /// Polyline index.
        line: usize,
        /// Point index.
        point: usize,
        /// The point.
        value: Vec3,
    },
    /// Nothing with a length was given.
    #[error("no polyline has a positive length; the planes need at least one trajectory")]
    Empty,
    /// The KD-tree refused the samples.
    #[error("{0}")]
    Index(String),
}

/// A trajectory sample: position and rotation-minimising frame (tangent, normal, binormal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSample {
    /// Position, m.
    pub p: Vec3,
    /// Unit tangent.
    pub t: Vec3,
    /// Unit normal (parallel-transported, not the Frenet normal).
    pub n: Vec3,
    /// Unit binormal `t × n`.
    pub b: Vec3,
}

/// The closest point of the trajectories to a query point, with the frame there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveHit {
    /// Closest point, m.
    pub point: Vec3,
    /// Distance from the query point, m.
    pub distance: f32,
    /// Index of the segment's first sample.
    pub segment: u32,
    /// Frame at the closest point (interpolated between the segment's samples).
    pub frame: FrameSample,
}

/// Polylines resampled to (at most) `spacing`, with rotation-minimising frames, in metres.
#[derive(Resource, Debug)]
pub struct Trajectories {
    samples: Vec<FrameSample>,
    /// `linked[i]`: sample `i` and `i + 1` belong to the same polyline (segment `i` exists).
    linked: Vec<bool>,
    lines: usize,
    spacing: f32,
    max_segment: f32,
    index: PointIndex,
}

impl Trajectories {
    /// Resample `polylines` (metres) at arc-length spacing `spacing` (each polyline gets
    /// `ceil(L / spacing)` equal segments) and attach frames. Polylines of zero length are skipped.
    pub fn from_polylines(polylines: &[Vec<Vec3>], spacing: f32) -> Result<Self, TrajectoryError> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(TrajectoryError::Spacing(spacing));
        }
        let mut samples = Vec::new();
        let mut linked = Vec::new();
        let mut lines = 0;
        let mut max_segment = 0.0f32;
        for (li, line) in polylines.iter().enumerate() {
            if let Some(pi) = line.iter().position(|p| !p.is_finite()) {
                return Err(TrajectoryError::NonFinite {
                    line: li,
                    point: pi,
                    value: line[pi],
                });
            }
            let pts = resample(line, spacing);
            if pts.len() < 2 {
                continue;
            }
            for w in pts.windows(2) {
                max_segment = max_segment.max(w[0].distance(w[1]));
            }
            let frames = rotation_minimising_frames(&pts);
            linked.extend(std::iter::repeat_n(true, frames.len() - 1));
            linked.push(false);
            samples.extend(frames);
            lines += 1;
        }
        if samples.is_empty() {
            return Err(TrajectoryError::Empty);
        }
        let pos: Vec<Vec3> = samples.iter().map(|s| s.p).collect();
        let index = PointIndex::build(&pos).map_err(|e| TrajectoryError::Index(e.to_string()))?;
        Ok(Self {
            samples,
            linked,
            lines,
            spacing,
            max_segment,
            index,
        })
    }
    /// All samples, polyline after polyline.
    pub fn samples(&self) -> &[FrameSample] {
        &self.samples
    }
    /// Number of polylines kept.
    pub fn lines(&self) -> usize {
        self.lines
    }
    /// The resampling spacing asked for, m.
    pub fn spacing(&self) -> f32 {
        self.spacing
    }
    /// The segments (consecutive samples of one polyline), as point pairs.
    pub fn segments(&self) -> impl Iterator<Item = (Vec3, Vec3)> + '_ {
        (0..self.samples.len())
            .filter(|&i| self.linked[i])
            .map(|i| (self.samples[i].p, self.samples[i + 1].p))
    }
    /// The KD-tree over the sample positions.
    pub fn index(&self) -> &PointIndex {
        &self.index
    }
    /// Longest segment after resampling, m (at most the spacing).
    pub fn max_segment(&self) -> f32 {
        self.max_segment
    }
    /// Axis-aligned bounds of the samples (min, max), m.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.samples
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s.p), hi.max(s.p))
            })
    }
    /// The closest point on any segment to `q` (exact: not the nearest sample), ties by
    /// segment index; `scratch` is a reusable buffer.
    pub fn nearest(&self, q: Vec3, scratch: &mut Vec<Hit>) -> Option<CurveHit> {
        // Any segment closer than the nearest sample d0 has an endpoint within d0 + L/2 of q,
        // L the longest segment, so those samples are the only candidates.
        let d0 = self.index.nearest_one(q)?.distance;
        self.index
            .within_into(q, d0 + 0.5 * self.max_segment * 1.0001 + 1e-6, scratch);
        let mut best: Option<(f32, u32, f32)> = None;
        for h in scratch.iter() {
            let i = h.index as usize;
            let segs = [
                (i > 0 && self.linked[i - 1]).then(|| i - 1),
                self.linked[i].then_some(i),
            ];
            for s in segs.into_iter().flatten() {
                let (u, d) = closest_on_segment(q, self.samples[s].p, self.samples[s + 1].p);
                let better = match best {
                    None => true,
                    Some((bd, bs, _)) => d < bd || (d == bd && (s as u32) < bs),
                };
                if better {
                    best = Some((d, s as u32, u));
                }
            }
        }
        let (distance, segment, u) = best?;
        let a = &self.samples[segment as usize];
        let b = &self.samples[segment as usize + 1];
        let frame = interpolate_frame(a, b, u);
        Some(CurveHit {
            point: frame.p,
            distance,
            segment,
            frame,
        })
    }
}

/// Closest point on segment [a, b] to q: (parameter u in [0, 1], distance)
/// (Ericson, Real-Time Collision Detection, 2005, §5.1.2).
pub fn closest_on_segment(q: Vec3, a: Vec3, b: Vec3) -> (f32, f32) {
    let ab = b - a;
    let l2 = ab.length_squared();
    let u = if l2 > 0.0 {
        ((q - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (u, q.distance(a + ab * u))
}

/// Frame at parameter u between two rotation-minimising samples: positions and axes lerped,
/// then re-orthonormalised (Gram-Schmidt; the two frames differ by a small rotation because
/// the samples are one spacing apart, Wang et al. 2008 §3).
fn interpolate_frame(a: &FrameSample, b: &FrameSample, u: f32) -> FrameSample {
    let p = a.p.lerp(b.p, u);
    let t = a.t.lerp(b.t, u).try_normalize().unwrap_or(a.t);
    let n0 = a.n.lerp(b.n, u);
    let n = (n0 - t * n0.dot(t))
        .try_normalize()
        .unwrap_or_else(|| t.any_orthonormal_vector());
    FrameSample {
        p,
        t,
        n,
        b: t.cross(n),
    }
}

/// Centred moving average of `window` points along `line` (a box filter, Smith, "The
/// Scientist and Engineer's Guide to Digital Signal Processing", 1997, ch. 15): point `i`
/// becomes the mean of points `i - h ..= i + h`, `h = window / 2`, the half-width shrunk to
/// `min(h, i, n - 1 - i)` near the ends so the window stays centred. So the endpoints are kept,
/// collinear points stay on their line and equally spaced collinear points do not move; over a
/// whole number of periods of a periodic wiggle the average is the wiggle's mean. `window` 0
/// or 1 returns the line unchanged; an even `window` acts as `window + 1`.
pub fn moving_average(line: &[Vec3], window: usize) -> Vec<Vec3> {
    let h = window / 2;
    let n = line.len();
    if h == 0 || n < 3 {
        return line.to_vec();
    }
    // Prefix sums in f64 so the mean of a window does not depend on rounding order.
    let mut prefix = Vec::with_capacity(n + 1);
    let mut acc = glam::DVec3::ZERO;
    prefix.push(acc);
    for p in line {
        acc += p.as_dvec3();
        prefix.push(acc);
    }
    (0..n)
        .map(|i| {
            let k = h.min(i).min(n - 1 - i);
            if k == 0 {
                return line[i];
            }
            ((prefix[i + k + 1] - prefix[i - k]) / (2 * k + 1) as f64).as_vec3()
        })
        .collect()
}

/// Points at equal arc-length steps along `line`, `ceil(L / spacing)` segments (at least one);
/// empty when the polyline has zero length.
pub fn resample(line: &[Vec3], spacing: f32) -> Vec<Vec3> {
    let lengths: Vec<f32> = line.windows(2).map(|w| w[0].distance(w[1])).collect();
    let total: f32 = lengths.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return Vec::new();
    }
    let n = ((total / spacing).ceil() as usize).max(1);
    let step = total / n as f32;
    let mut out = Vec::with_capacity(n + 1);
    out.push(line[0]);
    let (mut seg, mut start) = (0usize, 0.0f32);
    for k in 1..n {
        let s = step * k as f32;
        while seg + 1 < lengths.len() && start + lengths[seg] < s {
            start += lengths[seg];
            seg += 1;
        }
        let u = if lengths[seg] > 0.0 {
            ((s - start) / lengths[seg]).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(line[seg].lerp(line[seg + 1], u));
    }
    out.push(*line.last().expect("non-empty"));
    out
}

/// Unit tangents at the samples: central differences inside, one-sided at the ends.
fn tangents(pts: &[Vec3]) -> Vec<Vec3> {
    let n = pts.len();
    let mut out: Vec<Vec3> = Vec::with_capacity(n);
    for i in 0..n {
        let d = pts[(i + 1).min(n - 1)] - pts[i.saturating_sub(1)];
        let fallback = out.last().copied().unwrap_or(Vec3::X);
        out.push(d.try_normalize().unwrap_or(fallback));
    }
    out
}

/// Rotation-minimising frames along a polyline by the double reflection method
/// (Wang, Jüttler, Zheng & Liu, "Computation of rotation minimizing frames", ACM TOG 27(1), 2008, Alg. 1).
/// The first normal is the world axis least aligned with the first tangent, made perpendicular.
pub fn rotation_minimising_frames(pts: &[Vec3]) -> Vec<FrameSample> {
    let ts = tangents(pts);
    let t0 = ts[0];
    let axis = [Vec3::X, Vec3::Y, Vec3::Z]
        .into_iter()
        .min_by(|a, b| a.dot(t0).abs().total_cmp(&b.dot(t0).abs()))
        .expect("three axes");
    let mut r = (axis - t0 * axis.dot(t0)).normalize();
    let mut out = Vec::with_capacity(pts.len());
    out.push(FrameSample {
        p: pts[0],
        t: t0,
        n: r,
        b: t0.cross(r),
    });
    for i in 0..pts.len() - 1 {
        let (ti, tn) = (ts[i], ts[i + 1]);
        let v1 = pts[i + 1] - pts[i];
        let c1 = v1.dot(v1);
        let (r_l, t_l) = if c1 > 0.0 {
            (
                r - v1 * (2.0 / c1 * v1.dot(r)),
                ti - v1 * (2.0 / c1 * v1.dot(ti)),
            )
        } else {
            (r, ti)
        };
        let v2 = tn - t_l;
        let c2 = v2.dot(v2);
        let r_next = if c2 > 1e-20 {
            r_l - v2 * (2.0 / c2 * v2.dot(r_l))
        } else {
            r_l
        };
        // Remove the rounding drift so the frame stays orthonormal.
        r = (r_next - tn * r_next.dot(tn))
            .try_normalize()
            .unwrap_or_else(|| tn.any_orthonormal_vector());
        out.push(FrameSample {
            p: pts[i + 1],
            t: tn,
            n: r,
            b: tn.cross(r),
        });
    }
    out
}
