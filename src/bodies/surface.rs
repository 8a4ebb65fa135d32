//! [`BodySurface`]: the shell the bodies live on, with closest-point queries (the surface
//! constraint of tips and tentacles).

use super::BodiesError;
use crate::geom::{PointIndex, closest_point_on_triangle};
use bevy_ecs::prelude::*;
use glam::Vec3;

/// The shell as triangles (quads split along N1-N3) in its reference (unloaded) shape, indexed
/// by triangle centroid.
#[derive(Resource, Debug)]
pub struct BodySurface {
    /// Vertex positions [m].
    pub positions: Vec<Vec3>,
    /// Triangles (vertex indices).
    pub triangles: Vec<[u32; 3]>,
    /// The face (quad or triangle, in input order) each triangle comes from.
    pub face_of: Vec<u32>,
    centroids: PointIndex<Vec3>,
    /// Largest distance from a triangle's centroid to one of its vertices [m].
    reach: f32,
}

/// A point on the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// The point [m].
    pub point: Vec3,
    /// Unit normal of the triangle it lies on.
    pub normal: Vec3,
    /// The face (input order) it lies on.
    pub face: u32,
}

impl BodySurface {
    /// The surface of faces given as quads (a triangle repeats its third node) over `positions`.
    pub fn new(positions: Vec<Vec3>, faces: &[[u32; 4]]) -> Result<Self, BodiesError> {
        let mut triangles = Vec::new();
        let mut face_of = Vec::new();
        for (f, q) in faces.iter().enumerate() {
            if q.iter().any(|&v| v as usize >= positions.len()) {
                return Err(BodiesError::Surface(format!(
                    "face {f} refers to a vertex beyond the {} positions",
                    positions.len()
                )));
            }
            triangles.push([q[0], q[1], q[2]]);
            face_of.push(f as u32);
            if q[2] != q[3] {
                triangles.push([q[0], q[2], q[3]]);
                face_of.push(f as u32);
            }
        }
        if triangles.is_empty() {
            return Err(BodiesError::Surface("the shell has no faces".into()));
        }
        let mut reach: f32 = 0.0;
        let centroids: Vec<Vec3> = triangles
            .iter()
            .map(|t| {
                let v = t.map(|i| positions[i as usize]);
                let c = (v[0] + v[1] + v[2]) / 3.0;
                for p in v {
                    reach = reach.max(p.distance(c));
                }
                c
            })
            .collect();
        let centroids =
            PointIndex::build(&centroids).map_err(|e| BodiesError::Surface(e.to_string()))?;
        Ok(Self {
            positions,
            triangles,
            face_of,
            centroids,
            reach,
        })
    }

    /// Corners of triangle `t`.
    pub fn corners(&self, t: usize) -> [Vec3; 3] {
        self.triangles[t].map(|i| self.positions[i as usize])
    }

    /// The point of the surface closest to `p`. Exact: the closest point lies on a triangle
    /// whose centroid is within (distance to the nearest centroid + largest centroid-vertex
    /// distance) of `p`, and every such triangle is tested (ties go to the lower triangle).
    pub fn closest(&self, p: Vec3) -> SurfacePoint {
        let near = self
            .centroids
            .nearest_one(p)
            .expect("the surface has triangles");
        let mut best = (f32::INFINITY, 0usize, p);
        for h in self.centroids.within(p, near.distance + self.reach + 1e-6) {
            let t = h.index as usize;
            let [a, b, c] = self.corners(t);
            let q = closest_point_on_triangle(p, a, b, c);
            let d = q.distance_squared(p);
            if d < best.0 || (d == best.0 && t < best.1) {
                best = (d, t, q);
            }
        }
        let [a, b, c] = self.corners(best.1);
        SurfacePoint {
            point: best.2,
            normal: (b - a).cross(c - a).normalize_or_zero(),
            face: self.face_of[best.1],
        }
    }

    /// Distance from `p` to the surface [m].
    pub fn distance(&self, p: Vec3) -> f32 {
        self.closest(p).point.distance(p)
    }

    /// Bounding box (min, max) [m].
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        )
    }
}
