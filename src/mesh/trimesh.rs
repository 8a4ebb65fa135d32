//! Indexed triangle mesh: positions and counter-clockwise (outward) triangles.

use glam::DVec3;

/// An indexed triangle mesh. Triangles are counter-clockwise seen from the outside, so
/// `(b - a) x (c - a)` is the outward normal.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions (model units).
    pub positions: Vec<DVec3>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// The three corner positions of triangle `t`.
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Twice the vector area of triangle `t` (cross product of two edges).
    pub fn area_vector2(&self, t: usize) -> DVec3 {
        let [a, b, c] = self.corners(t);
        (b - a).cross(c - a)
    }

    /// Area of triangle `t` (half the cross-product norm).
    pub fn area(&self, t: usize) -> f64 {
        0.5 * self.area_vector2(t).length()
    }

    /// Unit normal of triangle `t` (zero for a degenerate triangle).
    pub fn normal(&self, t: usize) -> DVec3 {
        self.area_vector2(t).normalize_or_zero()
    }

    /// Sum of triangle areas.
    pub fn total_area(&self) -> f64 {
        (0..self.triangles.len()).map(|t| self.area(t)).sum()
    }

    /// Drop vertices no triangle uses and renumber; returns the old index of each kept vertex.
    pub fn compact(&mut self) -> Vec<u32> {
        let (positions, map) = compact_vertices(&self.positions, self.triangles.iter().flatten());
        // with every vertex kept the map is the identity
        if positions.len() < self.positions.len() {
            use rayon::prelude::*;
            self.triangles
                .par_iter_mut()
                .with_min_len(4096)
                .for_each(|t| *t = t.map(|v| map[v as usize]));
        }
        let kept = kept_indices(&map);
        self.positions = positions;
        kept
    }
}

/// Keep the vertices referenced by `used` in index order: new positions and old -> new map
/// (`u32::MAX` for dropped vertices).
pub(crate) fn compact_vertices<'a>(
    positions: &[DVec3],
    used: impl Iterator<Item = &'a u32>,
) -> (Vec<DVec3>, Vec<u32>) {
    let mut map = vec![u32::MAX; positions.len()];
    for &v in used {
        map[v as usize] = 0;
    }
    let mut out = Vec::with_capacity(positions.len());
    for (i, m) in map.iter_mut().enumerate() {
        if *m == 0 {
            *m = out.len() as u32;
            out.push(positions[i]);
        }
    }
    (out, map)
}

/// Inverse of an old -> new map: the old index of each new vertex.
pub(crate) fn kept_indices(map: &[u32]) -> Vec<u32> {
    let n = map.iter().filter(|&&m| m != u32::MAX).count();
    let mut kept = vec![0; n];
    for (old, &new) in map.iter().enumerate() {
        if new != u32::MAX {
            kept[new as usize] = old as u32;
        }
    }
    kept
}
