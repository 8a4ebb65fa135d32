//! Polyline simplification and length: branch lengths are measured on simplified polylines,
//! not by counting voxel steps (1 / sqrt 2 / sqrt 3 step weights over-count oblique lines by up
//! to about 8 %: 1.082 x on a line at 22.5 degrees).

use glam::DVec3;

/// Distance from `p` to the segment `a`-`b`.
pub(crate) fn point_segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return p.distance(a);
    }
    let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// Douglas-Peucker simplification (Douglas & Peucker 1973): keep the end points, and recursively
/// the point farthest from the chord while it lies more than `tolerance` away. Returns the kept
/// points in order.
pub fn douglas_peucker(points: &[DVec3], tolerance: f64) -> Vec<DVec3> {
    if points.len() <= 2 {
        return points.to_vec();
    }
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut stack = vec![(0, points.len() - 1)];
    while let Some((first, last)) = stack.pop() {
        let (mut far, mut far_d) = (first, -1.0);
        for (i, p) in points.iter().enumerate().take(last).skip(first + 1) {
            let d = point_segment_distance(*p, points[first], points[last]);
            if d > far_d {
                far = i;
                far_d = d;
            }
        }
        if far_d > tolerance {
            keep[far] = true;
            stack.push((far, last));
            stack.push((first, far));
        }
    }
    points
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(p, _)| *p)
        .collect()
}

/// Symmetric moving average over `half_width` points on each side; the window shrinks near the
/// ends so that it stays symmetric, which keeps the end points fixed and straight lines exactly
/// straight. Damps the one-voxel zigzag of a digital skeleton before simplification.
pub fn smooth(points: &[DVec3], half_width: usize) -> Vec<DVec3> {
    let n = points.len();
    (0..n)
        .map(|i| {
            let k = half_width.min(i).min(n - 1 - i);
            points[i - k..=i + k].iter().sum::<DVec3>() / (2 * k + 1) as f64
        })
        .collect()
}

/// How branch polylines are measured: smoothed, then simplified.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measure {
    /// Douglas-Peucker tolerance (voxels).
    pub tolerance: f64,
    /// Half-width (chain points) of the moving average applied first.
    pub smoothing: usize,
}

impl Measure {
    /// The measured polyline of a voxel chain.
    pub fn polyline(&self, points: &[DVec3]) -> Vec<DVec3> {
        douglas_peucker(&smooth(points, self.smoothing), self.tolerance)
    }

    /// Length (voxels) of the measured polyline.
    pub fn length(&self, points: &[DVec3]) -> f64 {
        polyline_length(&self.polyline(points))
    }
}

/// Sum of segment lengths of a polyline.
pub fn polyline_length(points: &[DVec3]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}
