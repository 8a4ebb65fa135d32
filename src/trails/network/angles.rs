//! Angles between the branches at a junction.

use glam::DVec3;

use crate::geom::{scatter, symmetric_eigen};

/// Initial direction of a branch leaving a junction. `pts` run from the junction outward; the
/// direction is the principal axis (total least squares line fit, Pearson 1901) of the points
/// whose arc length from the junction lies in `window` (voxels), oriented away from the
/// junction. With fewer than two points in the window, the chord from the junction to the point
/// at arc length `window[1]` (or the branch's end) is used.
pub(crate) fn branch_direction(pts: &[DVec3], window: [f64; 2]) -> DVec3 {
    let mut s = 0.0;
    let mut inside = Vec::new();
    let mut chord_end = *pts.last().expect("a branch has points");
    for (i, p) in pts.iter().enumerate() {
        if i > 0 {
            s += p.distance(pts[i - 1]);
        }
        if s >= window[0] && s <= window[1] {
            inside.push(*p);
        }
        if s <= window[1] {
            chord_end = *p;
        }
    }
    let chord = chord_end - pts[0];
    if inside.len() < 2 {
        return chord.normalize_or_zero();
    }
    let mean = inside.iter().sum::<DVec3>() / inside.len() as f64;
    let (_, axes) = symmetric_eigen(scatter(inside.iter().map(|p| *p - mean)));
    let axis = axes[2];
    let outward = *inside.last().unwrap() - inside[0];
    let outward = if outward.length() > 0.0 {
        outward
    } else {
        chord
    };
    if axis.dot(outward) < 0.0 { -axis } else { axis }
}

/// A junction's position and its branches' directions fitted together. A thick trail tube's
/// skeleton puts the junction node off the trails' meeting point (a few voxels into one of
/// the branches, where the thinning of the junction blob ended), and arc-length windows
/// measured from that node then fall on the bend of the other branches. Here each branch is a
/// line fitted (total least squares, Pearson 1901) to its points whose *distance* from the
/// junction estimate lies in `window` (voxels; the run that leaves the window outward), the
/// junction moves to the point of least summed squared distance to those lines, and this
/// repeats until it moves less than a hundredth of a voxel (at most 8 times). A chain shorter
/// than the window has it narrowed to 0.7 x its end-to-end distance, and one that ends at a
/// cue (`to_cue`) closer than `window[1]` is the line through the junction and the cue
/// centre (with `to_cue` all false, no chord is used). `chains` run from
/// `start` (the skeleton node) outward. Returns the junction and the outward unit direction of
/// each chain; a move farther than `window[1]` from `start` is refused (the lines are then
/// near-parallel), and so is a singular system: `start` and the arc-length directions of
/// [`branch_direction`] are returned.
pub(crate) fn fit_junction(
    chains: &[Vec<DVec3>],
    to_cue: &[bool],
    start: DVec3,
    window: [f64; 2],
) -> (DVec3, Vec<DVec3>) {
    let fallback = || {
        (
            start,
            chains
                .iter()
                .map(|c| branch_direction(c, window))
                .collect::<Vec<_>>(),
        )
    };
    let mut junction = start;
    let mut lines = Vec::new();
    for _ in 0..8 {
        lines = chains
            .iter()
            .zip(to_cue)
            .map(|(c, &cue)| {
                let end = *c.last().expect("a branch has points");
                if cue && end.distance(junction) < window[1] {
                    // A short branch to a cue: the cue centre is exact, the skeleton between
                    // the junction blob and the cue blob is mostly bend.
                    (end, (end - junction).normalize_or_zero())
                } else {
                    line_around(c, junction, chain_window(c, window))
                }
            })
            .collect::<Vec<_>>();
        let mut a = glam::DMat3::ZERO;
        let mut b = DVec3::ZERO;
        for &(centre, dir) in &lines {
            let proj = glam::DMat3::IDENTITY
                - glam::DMat3::from_cols(dir * dir.x, dir * dir.y, dir * dir.z);
            a += proj;
            b += proj * centre;
        }
        if a.determinant().abs() < 1e-6 * lines.len().pow(3) as f64 {
            return fallback();
        }
        let next = a.inverse() * b;
        if !next.is_finite() || next.distance(start) > window[1] {
            return fallback();
        }
        let moved = next.distance(junction);
        junction = next;
        if moved < 0.01 {
            break;
        }
    }
    let dirs = lines
        .iter()
        .zip(chains)
        .map(|(&(centre, dir), chain)| {
            let out = centre - junction;
            let out = if out.length() > 1e-9 {
                out
            } else {
                *chain.last().expect("a branch has points") - junction
            };
            if dir.dot(out) < 0.0 { -dir } else { dir }
        })
        .collect();
    (junction, dirs)
}

/// `window` narrowed for a short chain: its outer radius at most 0.7 x the chain's end-to-end
/// distance, so that the fit stays off the bend at the chain's other end (a neighbouring
/// junction or a cue), and its inner radius at most half the outer one.
fn chain_window(chain: &[DVec3], window: [f64; 2]) -> [f64; 2] {
    let span = chain[0].distance(*chain.last().expect("a branch has points"));
    let outer = window[1].min(0.7 * span).max(2.0);
    [window[0].min(outer / 2.0), outer]
}

/// The line (a point on it and its unit direction) through the points of `chain` whose
/// distance from `junction` lies in `window`, in the run of such points that leaves the
/// window outward (points before the chain's last return inside `window[0]` are dropped);
/// with fewer than two, the chord from `junction` to the last point within `window[1]` (or
/// the chain's end).
fn line_around(chain: &[DVec3], junction: DVec3, window: [f64; 2]) -> (DVec3, DVec3) {
    let mut inside = Vec::new();
    let mut chord_end = *chain.last().expect("a branch has points");
    for p in chain {
        let d = p.distance(junction);
        if d > window[1] && !inside.is_empty() {
            break;
        }
        if d < window[0] {
            // Back inside the inner radius: the chain is still winding through the junction.
            inside.clear();
        }
        if d >= window[0] && d <= window[1] {
            inside.push(*p);
        }
        if d <= window[1] {
            chord_end = *p;
        }
    }
    if inside.len() < 2 {
        let chord = (chord_end - junction).normalize_or_zero();
        return (chord_end, chord);
    }
    let mean = inside.iter().sum::<DVec3>() / inside.len() as f64;
    let (_, axes) = symmetric_eigen(scatter(inside.iter().map(|p| *p - mean)));
    (mean, axes[2])
}

/// Angles (degrees) between cyclically adjacent branch directions around a junction.
///
/// The directions are ordered by azimuth around the junction's mean plane (normal: the
/// eigenvector of least eigenvalue of `sum d d^T`), starting from the first direction; the
/// result holds, for each direction in that order, its 3D angle to the next one. For a degree-3
/// junction these are the three pairwise angles.
pub(crate) fn junction_angles(dirs: &[DVec3]) -> Vec<f64> {
    let dirs: Vec<DVec3> = dirs.iter().map(|d| d.normalize_or_zero()).collect();
    if dirs.len() < 2 {
        return Vec::new();
    }
    let (_, axes) = symmetric_eigen(scatter(dirs.iter().copied()));
    let normal = axes[0];
    let mut u = dirs[0] - normal * dirs[0].dot(normal);
    if u.length() < 1e-12 {
        u = normal.any_orthonormal_vector();
    }
    let u = u.normalize();
    let v = normal.cross(u);
    let mut order: Vec<(f64, usize)> = dirs
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let az = d.dot(v).atan2(d.dot(u));
            (
                if az < -1e-12 {
                    az + std::f64::consts::TAU
                } else {
                    az.max(0.0)
                },
                i,
            )
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let k = order.len();
    let pairs = if k == 2 { 1 } else { k };
    (0..pairs)
        .map(|i| {
            let (a, b) = (dirs[order[i].1], dirs[order[(i + 1) % k].1]);
            a.dot(b).clamp(-1.0, 1.0).acos().to_degrees()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_y_and_a_cross_have_their_angles() {
        let q = glam::DQuat::from_axis_angle(DVec3::new(0.3, -1.0, 2.0).normalize(), 1.2);
        let y: Vec<DVec3> = [0.0f64, 100.0, 230.0]
            .iter()
            .map(|a| q * DVec3::new(a.to_radians().cos(), a.to_radians().sin(), 0.0))
            .collect();
        let angles = junction_angles(&y);
        let mut sorted = angles.clone();
        sorted.sort_by(f64::total_cmp);
        for (got, want) in sorted.iter().zip([100.0, 130.0, 130.0]) {
            assert!((got - want).abs() < 1e-9, "{angles:?}");
        }
        let x: Vec<DVec3> = [0.0f64, 180.0, 90.0, 270.0]
            .iter()
            .map(|a| q * DVec3::new(a.to_radians().cos(), a.to_radians().sin(), 0.0))
            .collect();
        for a in junction_angles(&x) {
            assert!(
                (a - 90.0).abs() < 1e-9,
                "adjacent, not opposite, branches: {a}"
            );
        }
    }

    #[test]
    fn junction_fit_finds_the_meeting_point_of_a_y_drawn_off_centre() {
        // A planar Y meeting at the origin (arms at 90, 210 and 330 degrees, 30 voxels long);
        // the skeleton node sits 5 voxels up the first arm, and the other two chains run from
        // it down to the origin before leaving along their arms.
        let arm = |deg: f64| {
            let t = deg.to_radians();
            DVec3::new(t.cos(), t.sin(), 0.0)
        };
        let node = arm(90.0) * 5.0;
        let mut chains = Vec::new();
        for deg in [90.0, 210.0, 330.0] {
            let mut c = Vec::new();
            if deg != 90.0 {
                c.extend((0..5).map(|i| arm(90.0) * (5 - i) as f64));
            }
            let from = if deg == 90.0 { 5 } else { 0 };
            c.extend((from..=30).map(|i| arm(deg) * i as f64));
            chains.push(c);
        }
        let (j, dirs) = fit_junction(&chains, &[false; 3], node, [5.0, 20.0]);
        assert!(j.length() < 1e-9, "junction at {j}");
        for (d, deg) in dirs.iter().zip([90.0, 210.0, 330.0]) {
            assert!(d.dot(arm(deg)) > 1.0 - 1e-12, "{d} vs {deg}");
        }
        for a in junction_angles(&dirs) {
            assert!((a - 120.0).abs() < 1e-6, "{a}");
        }
    }

    #[test]
    fn direction_fit_ignores_a_bend_at_the_junction() {
        // A branch that leaves the junction sideways for 2 voxels, then runs along +x.
        let mut pts = vec![
            DVec3::ZERO,
            DVec3::new(0.5, 1.0, 0.0),
            DVec3::new(1.0, 1.5, 0.0),
        ];
        for i in 2..20 {
            pts.push(DVec3::new(i as f64, 1.5, 0.0));
        }
        let d = branch_direction(&pts, [2.0, 10.0]);
        assert!(d.dot(DVec3::X) > 0.9999, "{d}");
    }
}
