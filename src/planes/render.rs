//! `planes.png`: the agent planes as small oriented squares (their X, Y axes), coloured by the
//! height of their origin, over the trajectories, in an isometric view.

use super::cloud::PointCloud;
use super::plane::PlaneState;
use super::trajectories::Trajectories;
use crate::render::{Camera, Canvas, Colormap, Shading, View};
use bevy_ecs::prelude::*;
use glam::Vec3;

/// Picture size, pixels.
const SIZE: u32 = 800;

/// The PNG bytes of the planes, or `None` when no planes ran. Squares have half the mean
/// nearest-neighbour spacing as half side, so neighbours just touch.
pub fn planes_png(world: &World) -> Option<Vec<u8>> {
    let state = world.get_resource::<PlaneState>()?;
    if state.is_empty() {
        return None;
    }
    let (lo, hi) = state
        .origins
        .iter()
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(a, b), &p| {
            (a.min(p), b.max(p))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let mean_nn = state
        .origins
        .iter()
        .filter_map(|&o| state.index.nearest_n(o, 2).get(1).map(|h| h.distance))
        .sum::<f32>()
        / state.len() as f32;
    let half = (0.5 * mean_nn).max(1e-4);
    let cam = Camera::fit(lo - half, hi + half, View::Iso, SIZE, SIZE);
    let mut canvas = Canvas::new(SIZE, SIZE, [255, 255, 255]).with_shading(Shading::LAMBERT);
    if let Some(tr) = world.get_resource::<Trajectories>() {
        for (a, b) in tr.segments() {
            canvas.line(&cam, a, b, [150, 150, 150], 1.0);
        }
    }
    let span = (hi.z - lo.z).max(1e-6);
    // The handed-on frames (oriented) when the cloud exists, else the current ones.
    let cloud = world.get_resource::<PointCloud>();
    for (k, (&o, q)) in state.origins.iter().zip(&state.rotations).enumerate() {
        let (x, y) = (*q * Vec3::X, *q * Vec3::Y);
        let colour = Colormap::Viridis.rgb((o.z - lo.z) / span);
        let centre = cloud.and_then(|c| c.points.get(k)).copied().unwrap_or(o);
        canvas.oriented_square_frame(&cam, centre, x, y, half, colour);
    }
    canvas.text(8, 8, &format!("{} agent planes", state.len()), [0, 0, 0], 2);
    Some(canvas.to_png_bytes())
}
