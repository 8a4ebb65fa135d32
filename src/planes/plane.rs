//! Agent-plane components, the dense per-step state the behaviours read, and the steering
//! accumulator they write.
//!
//! Each behaviour reads only the state at the start of the step ([`PlaneState`]) and adds its
//! contribution for plane `i` into slot `i` of [`Steering`]; [`PlaneIntegrate`](super::PlaneIntegrate)
//! applies the sums, writes the components and refreshes the state. A plane's update therefore
//! depends only on the previous state, so the result is the same for any thread count.
//! The dense copy exists because every behaviour needs random access to neighbours' origins and
//! frames by KD-tree index; component access by entity would need a lookup per neighbour.

use crate::spatial::PointIndex;
use bevy_ecs::prelude::*;
use glam::{Mat3, Quat, Vec3};
use rayon::prelude::*;

/// An oriented agent plane: origin (m) and orthonormal frame (X, Y, Z tripod), stored as a unit
/// quaternion so the tripod stays orthonormal to rounding.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct AgentPlane {
    /// Origin, m.
    pub origin: Vec3,
    /// Rotation taking the world axes to the plane's X, Y, Z.
    pub rotation: Quat,
}

impl AgentPlane {
    /// The frame's X axis.
    pub fn x(&self) -> Vec3 {
        self.rotation * Vec3::X
    }
    /// The frame's Y axis.
    pub fn y(&self) -> Vec3 {
        self.rotation * Vec3::Y
    }
    /// The frame's Z axis (the normal handed on with the point cloud).
    pub fn z(&self) -> Vec3 {
        self.rotation * Vec3::Z
    }
    /// The frame as a matrix with columns X, Y, Z.
    pub fn frame(&self) -> Mat3 {
        Mat3::from_quat(self.rotation)
    }
}

/// Velocity of a plane's origin, m/step.
#[derive(Component, Debug, Clone, Copy, PartialEq, Default)]
pub struct PlaneVelocity(pub Vec3);

/// Dense copy of all planes at the start of a step, in [`StableId`](crate::sim::StableId) order,
/// with a KD-tree over the origins.
#[derive(Resource, Debug, Default)]
pub struct PlaneState {
    /// The plane entities.
    pub entities: Vec<Entity>,
    /// Their stable ids (increasing).
    pub ids: Vec<u64>,
    /// Origins, m.
    pub origins: Vec<Vec3>,
    /// Frames.
    pub rotations: Vec<Quat>,
    /// Velocities, m/step.
    pub velocities: Vec<Vec3>,
    /// KD-tree over `origins`.
    pub index: PointIndex,
}

impl PlaneState {
    /// Number of planes.
    pub fn len(&self) -> usize {
        self.origins.len()
    }
    /// True when there are no planes.
    pub fn is_empty(&self) -> bool {
        self.origins.is_empty()
    }
    /// Rebuild the KD-tree from the current origins.
    pub fn reindex(&mut self) -> Result<(), String> {
        self.index = PointIndex::build(&self.origins).map_err(|e| e.to_string())?;
        Ok(())
    }
}

/// Per-plane sums of the behaviours' contributions for the current step.
#[derive(Resource, Debug, Default)]
pub struct Steering {
    /// Acceleration of the origin, m/step².
    pub accel: Vec<Vec3>,
    /// Rotation vector (axis × angle, rad) to apply to the frame this step.
    pub spin: Vec<Vec3>,
}

impl Steering {
    /// Zeroed buffers for `n` planes.
    pub fn reset(&mut self, n: usize) {
        self.accel.clear();
        self.accel.resize(n, Vec3::ZERO);
        self.spin.clear();
        self.spin.resize(n, Vec3::ZERO);
    }
}

/// Planes per parallel work item. Fixed, so the split never depends on the thread count.
pub const CHUNK: usize = 256;

/// Add `f(i, scratch)` = (acceleration, spin) to every plane's steering, in parallel over fixed
/// chunks; `scratch` is a per-chunk buffer for neighbour lists (its contents never carry over
/// between planes).
pub fn add_steering<S: Default + Send>(
    steering: &mut Steering,
    f: impl Fn(usize, &mut S) -> (Vec3, Vec3) + Sync,
) {
    steering
        .accel
        .par_chunks_mut(CHUNK)
        .zip(steering.spin.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(c, (acc, spin))| {
            let mut scratch = S::default();
            for k in 0..acc.len() {
                let (a, s) = f(c * CHUNK + k, &mut scratch);
                acc[k] += a;
                spin[k] += s;
            }
        });
}

/// The rotation vector (axis × angle) that turns unit vector `from` onto unit vector `to` along
/// the shortest arc, scaled by `rate` in [0, 1] (Rodrigues' rotation formula, axis `from × to`).
pub fn turn_toward(from: Vec3, to: Vec3, rate: f32) -> Vec3 {
    let axis = from.cross(to);
    let s = axis.length();
    let c = from.dot(to);
    if s < 1e-12 {
        if c >= 0.0 {
            return Vec3::ZERO;
        }
        // Antiparallel: turn about any axis perpendicular to `from`.
        return from.any_orthonormal_vector() * std::f32::consts::PI * rate;
    }
    axis / s * s.atan2(c) * rate
}
