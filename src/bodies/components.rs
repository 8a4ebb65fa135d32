//! The entities of the bodies stage: a [`BodyCore`] fixed on the shell, its tentacles (one entity
//! each, holding [`Tentacle`] and [`Tip`], related to the core by [`TentacleOf`]), so a body's
//! tentacles are queried from its core through [`BodyTentacles`].

use bevy_ecs::prelude::*;
use glam::Vec3;

/// The fixed centre of a body, on the shell.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct BodyCore {
    /// Position on the shell surface [m].
    pub position: Vec3,
    /// Unit surface normal at the core.
    pub normal: Vec3,
    /// Unit tangent the body is oriented along (the principal stress direction when placed from
    /// stress).
    pub axis: Vec3,
    /// The stress measure at the core that placed it [Pa] (0 when placed by hand).
    pub stress: f64,
}

/// A tentacle: a straight line on the shell from its core to its [`Tip`].
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct Tentacle {
    /// Unit tangent it grows along from the core.
    pub heading: Vec3,
    /// Length it is spawned with [m].
    pub rest_length: f32,
    /// Largest straight-line distance from the core to the tip [m].
    pub max_length: f32,
}

/// Connection state of a tip.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TipState {
    /// No partner: the tip stretches along its tentacle's heading.
    Free,
    /// Paired with the tip of another body's tentacle (that tentacle's entity); both migrate to
    /// their common midpoint.
    Seeking(Entity),
    /// Locked with that tentacle's tip: the two tips share one position.
    Locked(Entity),
}

/// The moving end of a tentacle (on the tentacle's entity).
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct Tip {
    /// Position on the shell surface [m].
    pub position: Vec3,
    /// Position at the start of the step, on the surface and within the stretch limit [m].
    pub previous: Vec3,
    /// Connection state.
    pub state: TipState,
}

impl Tip {
    /// True once locked.
    pub fn is_locked(&self) -> bool {
        matches!(self.state, TipState::Locked(_))
    }
}

/// The body (core entity) a tentacle belongs to.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
#[relationship(relationship_target = BodyTentacles)]
pub struct TentacleOf(pub Entity);

/// The tentacles of a body, on its core entity (kept by bevy from [`TentacleOf`]).
#[derive(Component, Debug, Default)]
#[relationship_target(relationship = TentacleOf, linked_spawn)]
pub struct BodyTentacles(Vec<Entity>);

impl BodyTentacles {
    /// The tentacle entities, in the order they were attached.
    pub fn tentacles(&self) -> &[Entity] {
        &self.0
    }
}
