//! The system registry: every behaviour a scene can name, with its phase, parameters and docs.
//!
//! Built-in and user-written behaviours are registered the same way, by a bevy [`Plugin`](bevy_app::Plugin)
//! calling [`RegisterSim::add_sim_system`] (or [`RegisterSim::add_sim_spawner`]). A scene then
//! writes `Name(param: value, ...)`; the scene parser looks the name up here and deserialises the
//! parameters straight from the RON text into the registered type, so every error keeps its
//! line and column.

use super::phase::Phase;
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::ScheduleConfigs;
use bevy_ecs::system::ScheduleSystem;
use serde::{Serialize, de::DeserializeOwned};
use std::collections::BTreeMap;
use std::fmt::Debug;
use std::sync::Arc;

/// Documentation of one parameter, printed by `deep-trails list-systems`.
#[derive(Debug, Clone, Copy)]
pub struct ParamDoc {
    /// Field name as written in the scene.
    pub name: &'static str,
    /// Unit ("voxels", "m", "deg", "1" for dimensionless...).
    pub unit: &'static str,
    /// One line.
    pub doc: &'static str,
}

/// Shorthand for building a [`ParamDoc`] table.
pub const fn param(name: &'static str, unit: &'static str, doc: &'static str) -> ParamDoc {
    ParamDoc { name, unit, doc }
}

/// A behaviour a scene can name: its parameters are the implementing struct (deserialised from
/// the scene with `deny_unknown_fields` and defaults), and [`SimSystem::build`] turns them into a
/// bevy system for the stage's schedule.
///
/// ```
/// use deep_trails::prelude::*;
/// use bevy_ecs::prelude::*;
///
/// #[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
/// #[serde(deny_unknown_fields, default)]
/// struct CountSteps { by: u64 }
///
/// #[derive(Resource, Default)]
/// struct Counter(u64);
///
/// impl SimSystem for CountSteps {
///     const NAME: &'static str = "CountSteps";
///     const PHASE: Phase = Phase::Record;
///     const DOC: &'static str = "Adds `by` to a counter every step.";
///     fn build(&self, world: &mut World) -> Result<SystemConfig, String> {
///         world.init_resource::<Counter>();
///         let by = self.by;
///         Ok(system(move |mut c: ResMut<Counter>| c.0 += by))
///     }
/// }
/// ```
pub trait SimSystem:
    Serialize + DeserializeOwned + Default + Debug + Send + Sync + 'static
{
    /// The name scenes use.
    const NAME: &'static str;
    /// The phase it runs in.
    const PHASE: Phase;
    /// One-line description.
    const DOC: &'static str;
    /// Parameter documentation (units); fields not listed are shown without a unit.
    const PARAMS: &'static [ParamDoc] = &[];
    /// Check parameter values (ranges); the message becomes a scene error at this entry.
    fn validate(&self) -> Result<(), String> {
        Ok(())
    }
    /// Build the system. May insert resources it owns; should check that the resources it
    /// needs exist and say which scene section provides them if not.
    fn build(&self, world: &mut World) -> Result<SystemConfig, String>;
}

/// Something a stage spawns when it starts (agents, cues, planes...), named in a stage's `spawn` list.
pub trait SimSpawner:
    Serialize + DeserializeOwned + Default + Debug + Send + Sync + 'static
{
    /// The name scenes use.
    const NAME: &'static str;
    /// One-line description.
    const DOC: &'static str;
    /// Parameter documentation (units).
    const PARAMS: &'static [ParamDoc] = &[];
    /// Check parameter values (ranges).
    fn validate(&self) -> Result<(), String> {
        Ok(())
    }
    /// Check, at load time, that the spawn can happen in this world (e.g. a field exists).
    fn check(&self, _world: &World) -> Result<(), String> {
        Ok(())
    }
    /// Spawn the entities.
    fn spawn(&self, world: &mut World) -> Result<(), String>;
}

/// A configured system ready for a schedule.
pub type SystemConfig = ScheduleConfigs<ScheduleSystem>;

/// Turn any bevy system (function or closure) into a [`SystemConfig`].
pub fn system<M>(
    s: impl bevy_ecs::schedule::IntoScheduleConfigs<ScheduleSystem, M>,
) -> SystemConfig {
    s.into_configs()
}

/// A parsed system entry of a scene, type-erased.
pub trait DynSystem: Debug + Send + Sync {
    /// Registered name.
    fn name(&self) -> &'static str;
    /// Its phase.
    fn phase(&self) -> Phase;
    /// Build it.
    fn build(&self, world: &mut World) -> Result<SystemConfig, String>;
}

impl<S: SimSystem> DynSystem for S {
    fn name(&self) -> &'static str {
        S::NAME
    }
    fn phase(&self) -> Phase {
        S::PHASE
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, String> {
        SimSystem::build(self, world)
    }
}

/// A parsed spawn entry of a scene, type-erased.
pub trait DynSpawner: Debug + Send + Sync {
    /// Registered name.
    fn name(&self) -> &'static str;
    /// Load-time check.
    fn check(&self, world: &World) -> Result<(), String>;
    /// Spawn.
    fn spawn(&self, world: &mut World) -> Result<(), String>;
}

impl<S: SimSpawner> DynSpawner for S {
    fn name(&self) -> &'static str {
        S::NAME
    }
    fn check(&self, world: &World) -> Result<(), String> {
        SimSpawner::check(self, world)
    }
    fn spawn(&self, world: &mut World) -> Result<(), String> {
        SimSpawner::spawn(self, world)
    }
}

type ParseFn<T> = fn(&mut dyn erased_serde::Deserializer) -> Result<Box<T>, erased_serde::Error>;

/// One registered entry.
pub struct Entry<T: ?Sized> {
    /// Name scenes use.
    pub name: &'static str,
    /// Phase (systems only).
    pub phase: Option<Phase>,
    /// One line.
    pub doc: &'static str,
    /// Parameter docs.
    pub params: &'static [ParamDoc],
    /// The defaults, as RON.
    pub defaults: String,
    pub(crate) parse: ParseFn<T>,
}

impl<T: ?Sized> Clone for Entry<T> {
    fn clone(&self) -> Self {
        Self {
            name: self.name,
            phase: self.phase,
            doc: self.doc,
            params: self.params,
            defaults: self.defaults.clone(),
            parse: self.parse,
        }
    }
}

fn parse_system<S: SimSystem>(
    d: &mut dyn erased_serde::Deserializer,
) -> Result<Box<dyn DynSystem>, erased_serde::Error> {
    let s: S = erased_serde::deserialize(d)?;
    s.validate()
        .map_err(<erased_serde::Error as serde::de::Error>::custom)?;
    Ok(Box::new(s))
}

fn parse_spawner<S: SimSpawner>(
    d: &mut dyn erased_serde::Deserializer,
) -> Result<Box<dyn DynSpawner>, erased_serde::Error> {
    let s: S = erased_serde::deserialize(d)?;
    s.validate()
        .map_err(<erased_serde::Error as serde::de::Error>::custom)?;
    Ok(Box::new(s))
}

/// All behaviours and spawners a scene may name. Names are unique across both kinds.
#[derive(Resource, Default, Clone)]
pub struct SystemRegistry {
    systems: BTreeMap<&'static str, Entry<dyn DynSystem>>,
    spawners: BTreeMap<&'static str, Entry<dyn DynSpawner>>,
}

impl SystemRegistry {
    /// Register a behaviour. Panics if the name is taken (a programming error, found at start-up).
    pub fn add_system<S: SimSystem>(&mut self) {
        assert!(
            !self.systems.contains_key(S::NAME) && !self.spawners.contains_key(S::NAME),
            "system name `{}` registered twice",
            S::NAME
        );
        self.systems.insert(
            S::NAME,
            Entry {
                name: S::NAME,
                phase: Some(S::PHASE),
                doc: S::DOC,
                params: S::PARAMS,
                defaults: ron::to_string(&S::default()).unwrap_or_default(),
                parse: parse_system::<S>,
            },
        );
    }
    /// Register a spawner.
    pub fn add_spawner<S: SimSpawner>(&mut self) {
        assert!(
            !self.systems.contains_key(S::NAME) && !self.spawners.contains_key(S::NAME),
            "spawner name `{}` registered twice",
            S::NAME
        );
        self.spawners.insert(
            S::NAME,
            Entry {
                name: S::NAME,
                phase: None,
                doc: S::DOC,
                params: S::PARAMS,
                defaults: ron::to_string(&S::default()).unwrap_or_default(),
                parse: parse_spawner::<S>,
            },
        );
    }
    /// Registered behaviours, sorted by name.
    pub fn systems(&self) -> impl Iterator<Item = &Entry<dyn DynSystem>> {
        self.systems.values()
    }
    /// Registered spawners, sorted by name.
    pub fn spawners(&self) -> impl Iterator<Item = &Entry<dyn DynSpawner>> {
        self.spawners.values()
    }
    /// Look up a behaviour.
    pub fn system(&self, name: &str) -> Option<&Entry<dyn DynSystem>> {
        self.systems.get(name)
    }
    /// Look up a spawner.
    pub fn spawner(&self, name: &str) -> Option<&Entry<dyn DynSpawner>> {
        self.spawners.get(name)
    }
    /// Shared handle for the scene parser.
    pub fn shared(&self) -> Arc<SystemRegistry> {
        Arc::new(self.clone())
    }
}

/// Registration on a bevy [`App`](bevy_app::App), for plugins.
pub trait RegisterSim {
    /// Register a behaviour under [`SimSystem::NAME`].
    fn add_sim_system<S: SimSystem>(&mut self) -> &mut Self;
    /// Register a spawner under [`SimSpawner::NAME`].
    fn add_sim_spawner<S: SimSpawner>(&mut self) -> &mut Self;
}

impl RegisterSim for bevy_app::App {
    fn add_sim_system<S: SimSystem>(&mut self) -> &mut Self {
        self.world_mut()
            .get_resource_or_init::<SystemRegistry>()
            .add_system::<S>();
        self
    }
    fn add_sim_spawner<S: SimSpawner>(&mut self) -> &mut Self {
        self.world_mut()
            .get_resource_or_init::<SystemRegistry>()
            .add_spawner::<S>();
        self
    }
}

/// The closest registered name to `wrong` (Jaro-Winkler), if it is close enough to suggest.
pub fn suggest<'a>(wrong: &str, names: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    names
        .into_iter()
        .map(|n| {
            (
                strsim::jaro_winkler(&wrong.to_lowercase(), &n.to_lowercase()),
                n,
            )
        })
        .filter(|(s, _)| *s > 0.7)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, n)| n)
}
