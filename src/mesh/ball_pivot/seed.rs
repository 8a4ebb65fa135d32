//! Seed triangles: a first triangle for a new front loop, from orphan points only.

use super::ball::{EMPTY_TOL, ball_centre};
use glam::DVec3;

/// Orphan neighbours tried per seed vertex (nearest first); pairs among them are tried in order.
pub const SEED_NEIGHBOURS: usize = 10;

/// Try to build a seed triangle at orphan vertex `v` with ball radius `r` (Bernardini et al.
/// 1999, sec. 4.5): pairs (a, b) of orphan neighbours by increasing distance; the triangle is
/// wound so its normal agrees with v's normal, must agree with all three vertex normals, and a
/// ball of radius r on its outer side must touch the three points and contain no other.
/// `near` are all points within 2r of v (v excluded). Returns the triangle and ball centre.
pub fn find_seed(
    v: u32,
    r: f64,
    near: &[u32],
    points: &[DVec3],
    normals: &[DVec3],
    used: &[bool],
) -> Option<([u32; 3], DVec3)> {
    let pv = points[v as usize];
    let nv = normals[v as usize];
    let mut cands: Vec<(f64, u32)> = near
        .iter()
        .filter(|&&x| !used[x as usize])
        .map(|&x| (points[x as usize].distance_squared(pv), x))
        .filter(|&(d2, _)| d2 <= 4.0 * r * r && d2 > 0.0)
        .collect();
    cands.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    cands.truncate(SEED_NEIGHBOURS);
    let inside = r * r * (1.0 - EMPTY_TOL);
    for (ia, &(_, a)) in cands.iter().enumerate() {
        for &(_, b) in &cands[ia + 1..] {
            let (pa, pb) = (points[a as usize], points[b as usize]);
            let n = (pa - pv).cross(pb - pv);
            let (a, b, pa, pb) = if n.dot(nv) < 0.0 {
                (b, a, pb, pa)
            } else {
                (a, b, pa, pb)
            };
            let n = (pa - pv).cross(pb - pv);
            if n.dot(normals[a as usize]) <= 0.0
                || n.dot(normals[b as usize]) <= 0.0
                || n.dot(nv) <= 0.0
            {
                continue;
            }
            let Some(c) = ball_centre(pv, pa, pb, r) else {
                continue;
            };
            let empty = near
                .iter()
                .all(|&x| x == a || x == b || points[x as usize].distance_squared(c) >= inside);
            if empty {
                return Some(([v, a, b], c));
            }
        }
    }
    None
}
