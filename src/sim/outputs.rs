//! Output files and `summary.json` sections, registered by the plugin that owns them.
//!
//! A plugin calls [`RegisterOutputs::add_output`] and [`RegisterOutputs::add_summary_section`]
//! beside `add_sim_system`; the [`OutputRegistry`] keeps them in registration order (the
//! built-in plugins register field, trails, planes, mesh, fe in that order), so a run's files
//! and sections come out in the same order every time. [`collect`] builds every file in
//! memory from the finished world, `summary.json` last; the caller writes them only when all
//! of them were built, so a failed run leaves nothing behind.
//!
//! ```
//! use bevy_ecs::prelude::*;
//! use deep_trails::sim::{OutputError, RegisterOutputs};
//!
//! fn clock_txt(world: &World) -> Result<Option<Vec<(String, Vec<u8>)>>, OutputError> {
//!     let step = world.get_resource::<deep_trails::sim::Clock>().map(|c| c.step);
//!     Ok(step.map(|s| vec![("clock.txt".to_string(), format!("{s}\n").into_bytes())]))
//! }
//!
//! struct ClockPlugin;
//! impl bevy_app::Plugin for ClockPlugin {
//!     fn build(&self, app: &mut bevy_app::App) {
//!         app.add_output("clock", clock_txt)
//!             .add_summary_section("clock", |w| {
//!                 w.get_resource::<deep_trails::sim::Clock>().map(|c| serde_json::json!(c.step))
//!             });
//!     }
//! }
//! ```

use super::rng::Seed;
use super::simulation::{SceneInfo, StageStats};
use bevy_ecs::prelude::*;
use serde_json::{Map, Value, json};

/// Output files: (path relative to the output folder, with `/` between folders; bytes).
pub type Files = Vec<(String, Vec<u8>)>;

/// Builds the files of one output from the finished world; `Ok(None)` when the stage that
/// makes them did not run.
pub type OutputFn = fn(&World) -> Result<Option<Files>, OutputError>;

/// Builds one `summary.json` section from the finished world; `None` leaves the key out.
pub type SectionFn = fn(&World) -> Option<Value>;

/// Why the outputs of a run could not be built (nothing is written then).
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file could not be encoded.
    #[error("{file}: {source}")]
    Encode {
        /// File name relative to the output folder.
        file: String,
        /// The encoder's error.
        source: std::io::Error,
    },
    /// The world holds data no file may carry (e.g. non-finite values).
    #[error("{file}: {message}; nothing written")]
    Invalid {
        /// File name relative to the output folder.
        file: String,
        /// What was wrong.
        message: String,
    },
    /// Two outputs produced the same file name.
    #[error("outputs `{first}` and `{second}` both write {file}")]
    Duplicate {
        /// File name relative to the output folder.
        file: String,
        /// The output registered first.
        first: &'static str,
        /// The output registered later.
        second: &'static str,
    },
    /// `summary.json` could not be serialised.
    #[error("summary.json: {0}")]
    Summary(#[from] serde_json::Error),
}

impl OutputError {
    /// An encoding error of `file`.
    pub fn encode(file: impl Into<String>, source: std::io::Error) -> Self {
        Self::Encode {
            file: file.into(),
            source,
        }
    }
    /// Invalid content for `file`.
    pub fn invalid(file: impl Into<String>, message: impl std::fmt::Display) -> Self {
        Self::Invalid {
            file: file.into(),
            message: message.to_string(),
        }
    }
}

/// Every registered output and summary section, in registration order.
#[derive(Resource, Default, Clone)]
pub struct OutputRegistry {
    outputs: Vec<(&'static str, OutputFn)>,
    sections: Vec<(&'static str, SectionFn)>,
}

/// Keys of `summary.json` the engine writes itself; sections may not take them.
pub const ENGINE_KEYS: [&str; 5] = ["scene", "seed", "threads", "wall_seconds", "stages"];

impl OutputRegistry {
    /// Register an output under `name`. Panics if the name is taken (a programming error,
    /// found at start-up).
    pub fn add_output(&mut self, name: &'static str, f: OutputFn) {
        assert!(
            self.outputs.iter().all(|(n, _)| *n != name),
            "output `{name}` registered twice"
        );
        self.outputs.push((name, f));
    }
    /// Register a summary section under `key`. Panics if the key is taken or is one of
    /// [`ENGINE_KEYS`].
    pub fn add_summary_section(&mut self, key: &'static str, f: SectionFn) {
        assert!(
            !ENGINE_KEYS.contains(&key) && self.sections.iter().all(|(k, _)| *k != key),
            "summary section `{key}` registered twice or reserved"
        );
        self.sections.push((key, f));
    }
    /// Output names, in registration order.
    pub fn outputs(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.outputs.iter().map(|(n, _)| *n)
    }
    /// Section keys, in registration order.
    pub fn sections(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.sections.iter().map(|(k, _)| *k)
    }
}

/// Registration of outputs and summary sections on a bevy [`App`](bevy_app::App), for plugins.
pub trait RegisterOutputs {
    /// Register an output (one or more files) under a unique `name`.
    fn add_output(&mut self, name: &'static str, f: OutputFn) -> &mut Self;
    /// Register the `summary.json` section `key`.
    fn add_summary_section(&mut self, key: &'static str, f: SectionFn) -> &mut Self;
}

impl RegisterOutputs for bevy_app::App {
    fn add_output(&mut self, name: &'static str, f: OutputFn) -> &mut Self {
        self.world_mut()
            .get_resource_or_init::<OutputRegistry>()
            .add_output(name, f);
        self
    }
    fn add_summary_section(&mut self, key: &'static str, f: SectionFn) -> &mut Self {
        self.world_mut()
            .get_resource_or_init::<OutputRegistry>()
            .add_summary_section(key, f);
        self
    }
}

/// The summary of a finished run: `scene`, `seed`, `threads`, `wall_seconds`, `stages`, then
/// every registered section that returns a value.
pub fn summary(world: &World, threads: usize, wall_seconds: f64) -> Value {
    let mut m = Map::new();
    let info = world.get_resource::<SceneInfo>();
    m.insert("scene".into(), json!(info.map(|i| i.name.clone())));
    m.insert(
        "seed".into(),
        json!(world.get_resource::<Seed>().map(|s| s.0)),
    );
    m.insert("threads".into(), json!(threads));
    m.insert("wall_seconds".into(), json!(wall_seconds));
    if let Some(stats) = world.get_resource::<StageStats>() {
        m.insert(
            "stages".into(),
            serde_json::to_value(&stats.0).unwrap_or(Value::Null),
        );
    }
    if let Some(reg) = world.get_resource::<OutputRegistry>() {
        for (key, f) in &reg.sections {
            if let Some(v) = f(world) {
                m.insert((*key).into(), v);
            }
        }
    }
    Value::Object(m)
}

/// Every output of a finished run in registration order, `summary.json` last. Fails on the
/// first output that cannot be built, or when two outputs name the same file.
pub fn collect(world: &World, threads: usize, wall_seconds: f64) -> Result<Files, OutputError> {
    let mut files = Files::new();
    let mut owner: Vec<&'static str> = Vec::new();
    if let Some(reg) = world.get_resource::<OutputRegistry>() {
        for (name, f) in &reg.outputs {
            for (file, bytes) in f(world)?.unwrap_or_default() {
                if let Some(i) = files.iter().position(|(n, _)| *n == file) {
                    return Err(OutputError::Duplicate {
                        file,
                        first: owner[i],
                        second: name,
                    });
                }
                files.push((file, bytes));
                owner.push(name);
            }
        }
    }
    let text = serde_json::to_string_pretty(&summary(world, threads, wall_seconds))?;
    if files.iter().any(|(n, _)| n == "summary.json") {
        return Err(OutputError::invalid(
            "summary.json",
            "an output may not write the engine's summary file",
        ));
    }
    files.push(("summary.json".into(), text.into_bytes()));
    Ok(files)
}
