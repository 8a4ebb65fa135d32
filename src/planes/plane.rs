//! Agent-plane components, the dense per-step state the behaviours read, and the steering
//! accumulator they write.
//!
//! The components ([`AgentPlane`], [`PlaneVelocity`]) are the truth. [`PlaneState`] is a dense
//! copy, in stable-id order with a k-d tree over the origins, because every behaviour needs
//! random access to neighbours' origins and frames by tree index (component access by entity
//! would need a lookup per neighbour). The copy is gathered from the components
//! ([`PlaneState::gather`], through [`PlaneView`]) by the first planes system of each step and
//! again by [`PlaneIntegrate`](super::PlaneIntegrate) before it integrates, so a user system
//! that moves, turns or re-speeds a plane, or spawns or despawns one, at any phase is honoured:
//! edits made before `Integrate` are the base the step integrates from, later ones are seen by
//! the next step's behaviours.
//!
//! Each behaviour reads only the state at the start of the step and adds its contribution for
//! plane `i` into slot `i` of [`Steering`]; `PlaneIntegrate` applies the sums, writes the
//! components and re-indexes. A plane's update therefore depends only on the previous state, so
//! the result is the same for any thread count.

use crate::geom::PointIndex;
use crate::sim::{Clock, Fault, StableId};
use bevy_ecs::prelude::*;
use bevy_ecs::system::SystemParam;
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
    /// k-d tree over `origins`.
    pub index: PointIndex,
    /// Global step ([`Clock::step`]) of the last [`PlaneState::gather`].
    pub gathered_step: Option<u64>,
}

/// The plane components [`PlaneState::gather`] reads.
pub type PlaneRows<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static StableId,
        &'static AgentPlane,
        &'static PlaneVelocity,
    ),
>;

impl PlaneState {
    /// Number of planes.
    pub fn len(&self) -> usize {
        self.origins.len()
    }
    /// True when there are no planes.
    pub fn is_empty(&self) -> bool {
        self.origins.is_empty()
    }
    /// Rebuild the k-d tree from the current origins.
    pub fn reindex(&mut self) -> Result<(), String> {
        self.index = PointIndex::build(&self.origins).map_err(|e| e.to_string())?;
        Ok(())
    }

    /// Replace the planes by `rows` (stable id, entity, plane, velocity), put in stable-id order;
    /// the tree is not rebuilt.
    pub fn fill(&mut self, rows: impl Iterator<Item = (u64, Entity, AgentPlane, Vec3)>) {
        let mut rows: Vec<_> = rows.collect();
        rows.sort_unstable_by_key(|r| r.0);
        self.entities = rows.iter().map(|r| r.1).collect();
        self.ids = rows.iter().map(|r| r.0).collect();
        self.origins = rows.iter().map(|r| r.2.origin).collect();
        self.rotations = rows.iter().map(|r| r.2.rotation).collect();
        self.velocities = rows.iter().map(|r| r.3).collect();
    }

    /// Bring the dense copy up to date with the components: values that differ are copied (the
    /// tree is rebuilt if an origin moved); a plane spawned or despawned since the last gather
    /// rebuilds the whole copy in stable-id order. Returns whether anything changed.
    pub fn gather(&mut self, planes: &PlaneRows, step: u64) -> Result<bool, String> {
        self.gathered_step = Some(step);
        let mut moved = false;
        let mut changed = false;
        let mut same_set = planes.iter().len() == self.len();
        for k in 0..self.len() {
            let Ok((_, _, plane, vel)) = planes.get(self.entities[k]) else {
                same_set = false;
                break;
            };
            if plane.origin != self.origins[k] {
                self.origins[k] = plane.origin;
                moved = true;
            }
            if plane.rotation != self.rotations[k] || vel.0 != self.velocities[k] {
                self.rotations[k] = plane.rotation;
                self.velocities[k] = vel.0;
                changed = true;
            }
        }
        if !same_set {
            self.fill(planes.iter().map(|(e, id, p, v)| (id.0, e, *p, v.0)));
            moved = true;
        }
        if let Some(k) = (0..self.len()).find(|&k| !self.origins[k].is_finite()) {
            return Err(format!(
                "plane {} has a non-finite origin ({})",
                self.ids[k], self.origins[k]
            ));
        }
        if moved {
            self.reindex()?;
        }
        Ok(moved || changed)
    }
}

/// What a planes system reads: the [`PlaneState`], gathered from the components once per step
/// by whichever planes system runs first in it.
#[derive(SystemParam)]
pub struct PlaneView<'w, 's> {
    state: Option<ResMut<'w, PlaneState>>,
    clock: Res<'w, Clock>,
    planes: PlaneRows<'w, 's>,
    fault: ResMut<'w, Fault>,
}

impl PlaneView<'_, '_> {
    /// The global step ([`Clock::step`]).
    pub fn step(&self) -> u64 {
        self.clock.step
    }

    /// The state, up to date with the components this step; `None` (and a [`Fault`]) when a
    /// component holds a non-finite origin, or before the `Planes` spawner ran.
    pub fn current(&mut self) -> Option<&mut PlaneState> {
        let step = self.clock.step;
        let state = self.state.as_deref_mut()?;
        if state.gathered_step != Some(step)
            && let Err(e) = state.gather(&self.planes, step)
        {
            self.fault.raise(e);
            return None;
        }
        Some(state)
    }
}

/// Per-plane sums of the behaviours' contributions for the current step.
#[derive(Resource, Debug, Default)]
pub struct Steering {
    /// Acceleration of the origin, m/step².
    pub accel: Vec<Vec3>,
    /// Rotation vector (axis × angle, rad) to apply to the frame this step.
    pub spin: Vec<Vec3>,
    /// Each behaviour's share of `accel` this step: (behaviour name, per-plane acceleration,
    /// m/step²), in the order the behaviours ran.
    pub parts: Vec<(&'static str, Vec<Vec3>)>,
}

impl Steering {
    /// Zeroed buffers for `n` planes.
    pub fn reset(&mut self, n: usize) {
        self.accel.clear();
        self.accel.resize(n, Vec3::ZERO);
        self.spin.clear();
        self.spin.resize(n, Vec3::ZERO);
        self.parts.clear();
    }
}

/// Planes per parallel work item. Fixed, so the split never depends on the thread count.
pub const CHUNK: usize = 256;

/// Add `f(i, scratch)` = (acceleration, spin) to every plane's steering, in parallel over fixed
/// chunks, and keep the accelerations as behaviour `name`'s part (for the drift budget of
/// [`PlaneIntegrate`](super::PlaneIntegrate)); `scratch` is a per-chunk buffer for neighbour
/// lists (its contents never carry over between planes).
pub fn add_steering<S: Default + Send>(
    steering: &mut Steering,
    name: &'static str,
    f: impl Fn(usize, &mut S) -> (Vec3, Vec3) + Sync,
) {
    let mut part = vec![Vec3::ZERO; steering.accel.len()];
    steering
        .accel
        .par_chunks_mut(CHUNK)
        .zip(steering.spin.par_chunks_mut(CHUNK))
        .zip(part.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(c, ((acc, spin), part))| {
            let mut scratch = S::default();
            for k in 0..acc.len() {
                let (a, s) = f(c * CHUNK + k, &mut scratch);
                acc[k] += a;
                spin[k] += s;
                part[k] = a;
            }
        });
    steering.parts.push((name, part));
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
