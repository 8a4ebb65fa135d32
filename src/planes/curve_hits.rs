//! [`CurveHits`]: each plane's closest point on the trajectories, computed once per step and
//! shared by curve cohesion and frame alignment.
//!
//! The nearest segment within any radius r is the overall nearest segment when its distance
//! is at most r, so one unbounded query serves every behaviour whatever its radius.

use super::plane::{CHUNK, PlaneState, PlaneView};
use super::trajectories::{CurveHit, Trajectories};
use bevy_ecs::prelude::*;
use rayon::prelude::*;

/// Closest trajectory point per plane (index = [`PlaneState`] order), valid for one step.
#[derive(Resource, Debug, Default)]
pub struct CurveHits {
    step: u64,
    hits: Vec<Option<CurveHit>>,
}

impl CurveHits {
    /// The hits for global step `step`, computing them if this step has none yet.
    pub fn for_step(
        &mut self,
        step: u64,
        state: &PlaneState,
        trajectories: &Trajectories,
    ) -> &[Option<CurveHit>] {
        if self.step != step || self.hits.len() != state.len() {
            self.step = step;
            self.hits.clear();
            self.hits.resize(state.len(), None);
            self.hits
                .par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(c, out)| {
                    let mut scratch = Vec::new();
                    for (k, h) in out.iter_mut().enumerate() {
                        *h = trajectories.nearest(state.origins[c * CHUNK + k], &mut scratch);
                    }
                });
        }
        &self.hits
    }
}

/// What every curve behaviour needs: agent planes to steer and trajectories to steer them by.
pub fn curve_needs() -> Vec<crate::sim::registry::Need> {
    use crate::sim::registry::Need;
    vec![
        Need {
            what: "agent planes",
            providers: &["Planes"],
        },
        Need {
            what: "trajectories",
            providers: &["Trajectories"],
        },
    ]
}

/// The system shared by the curve behaviours: every plane's steering gains `f(state, i, hit)`
/// = (acceleration, spin), kept as behaviour `name`'s part, where `hit` is its closest
/// trajectory point this step (computed once per step for all curve behaviours). The behaviours declare that they need a `Planes` and a
/// `Trajectories` spawner ([`SimSystem::needs`](crate::sim::SimSystem::needs)), checked when the
/// scene is built.
pub fn curve_steering_system(
    world: &mut World,
    name: &'static str,
    f: impl Fn(&PlaneState, usize, Option<&CurveHit>) -> (glam::Vec3, glam::Vec3)
    + Send
    + Sync
    + 'static,
) -> Result<crate::sim::SystemConfig, crate::sim::SystemError> {
    world.init_resource::<CurveHits>();
    world.init_resource::<super::plane::Steering>();
    Ok(crate::sim::system(
        move |mut view: PlaneView,
              trajectories: Option<Res<Trajectories>>,
              mut hits: ResMut<CurveHits>,
              mut steering: ResMut<super::plane::Steering>| {
            let step = view.step();
            let (Some(state), Some(tr)) = (view.current(), trajectories) else {
                return;
            };
            let state = &*state;
            let hits = hits.for_step(step, state, &tr);
            super::plane::add_steering::<()>(&mut steering, name, |i, _| {
                f(state, i, hits[i].as_ref())
            });
        },
    ))
}
