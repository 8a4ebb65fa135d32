//! What the behaviours share: the tip query, a snapshot of every tip in stable-id order, the
//! needs every behaviour declares, and the stretch limit on the surface.

use super::components::{BodyCore, Tentacle, TentacleOf, Tip, TipState};
use super::surface::BodySurface;
use crate::sim::StableId;
use crate::sim::registry::Need;
use bevy_ecs::prelude::*;
use glam::Vec3;

/// The query every behaviour walks: the tentacle entities with their tips.
pub type TipQuery<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static StableId,
        &'static Tentacle,
        &'static TentacleOf,
        &'static mut Tip,
    ),
>;

/// One tip as the step found it.
#[derive(Debug, Clone, Copy)]
pub struct TipView {
    /// The tentacle entity.
    pub entity: Entity,
    /// The body's core entity.
    pub core: Entity,
    /// Core position [m].
    pub core_position: Vec3,
    /// Tip position [m].
    pub position: Vec3,
    /// Unit direction from the core to the tip (the tentacle's heading while they coincide).
    pub direction: Vec3,
    /// Largest core-to-tip distance [m].
    pub max_length: f32,
    /// Connection state.
    pub state: TipState,
}

/// Every tip, sorted by stable id (so no result depends on bevy's storage order).
pub fn snapshot(tips: &TipQuery, cores: &Query<&BodyCore>) -> Vec<TipView> {
    let mut v: Vec<(StableId, TipView)> = tips
        .iter()
        .filter_map(|(entity, id, tentacle, of, tip)| {
            let core = cores.get(of.0).ok()?;
            let d = tip.position - core.position;
            let direction = if d.length() > 1e-6 {
                d.normalize()
            } else {
                tentacle.heading
            };
            Some((
                *id,
                TipView {
                    entity,
                    core: of.0,
                    core_position: core.position,
                    position: tip.position,
                    direction,
                    max_length: tentacle.max_length,
                    state: tip.state,
                },
            ))
        })
        .collect();
    v.sort_by_key(|(id, _)| *id);
    v.into_iter().map(|(_, t)| t).collect()
}

/// Index pairs `(i, j)`, `i < j`, of `all` where tip `i`'s `partner` (e.g. the entity it seeks
/// or is locked with) is tip `j`, in snapshot order; one lookup table instead of a scan per tip.
pub fn partner_pairs(
    all: &[TipView],
    partner: impl Fn(TipState) -> Option<Entity>,
) -> Vec<(usize, usize)> {
    let index: std::collections::HashMap<Entity, usize> =
        all.iter().enumerate().map(|(i, t)| (t.entity, i)).collect();
    all.iter()
        .enumerate()
        .filter_map(|(i, a)| {
            let j = *index.get(&partner(a.state)?)?;
            (j > i).then_some((i, j))
        })
        .collect()
}

/// Needs of every bodies behaviour: the `Bodies` spawner.
pub fn bodies_need() -> Vec<Need> {
    vec![Need {
        what: "agent bodies",
        providers: &["Bodies"],
    }]
}

/// The point of the surface closest to `p` that lies within `max_length` of `core`, moving from
/// `from` (on the surface, within the limit) toward `p`: the furthest of the surface points
/// closest to from + s (p - from), s in [0, 1], that keeps the limit, found by bisection on s
/// (20 halvings). `from` itself is returned when even small steps break the limit.
pub fn limited(surface: &BodySurface, core: Vec3, max_length: f32, from: Vec3, p: Vec3) -> Vec3 {
    let at = |s: f32| surface.closest(from.lerp(p, s)).point;
    let end = at(1.0);
    if end.distance(core) <= max_length {
        return end;
    }
    let start = if from.distance(core) <= max_length {
        from
    } else {
        // The start breaks the limit too: restart from the point at the limit along the chord.
        let d = (from - core).normalize_or_zero();
        let q = surface.closest(core + 0.999 * max_length * d).point;
        if q.distance(core) > max_length {
            return core;
        }
        q
    };
    let (mut lo, mut hi) = (0.0f32, 1.0f32);
    let mut best = start;
    for _ in 0..20 {
        let mid = 0.5 * (lo + hi);
        let q = surface.closest(start.lerp(p, mid)).point;
        if q.distance(core) <= max_length {
            lo = mid;
            best = q;
        } else {
            hi = mid;
        }
    }
    best
}
