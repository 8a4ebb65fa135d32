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

/// Builds a document about the whole run (e.g. `report.html`) from the finished world, the
/// files of every plain output (in order) and the summary; documents are built after the
/// plain outputs and before `summary.json` is written, and the summary lists them.
pub type DocumentFn = fn(&World, &Files, &Value) -> Result<Vec<u8>, OutputError>;

/// Builds one `summary.json` section from the finished world; `None` leaves the key out.
pub type SectionFn = fn(&World) -> Option<Value>;

/// Writes one file's bytes to `w` (its destination file, or memory), borrowing the world.
pub type WriteFn<'w> = Box<dyn FnOnce(&mut dyn std::io::Write) -> std::io::Result<()> + 'w>;

/// A large file written straight to its destination instead of being built in memory (the
/// voxel field: 89 MiB of base64 at 256^3). Checks the finished world first, so an error
/// here still means nothing is written, then returns the writer; `Ok(None)` when the stage
/// that makes it did not run.
pub type StreamFn = for<'w> fn(&'w World) -> Result<Option<WriteFn<'w>>, OutputError>;

/// A registered output: built in memory, or one streamed file.
#[derive(Clone, Copy)]
enum Output {
    Files(OutputFn),
    Stream(&'static str, StreamFn),
}

/// The content of one output file of [`collect_streamed`].
pub enum Body<'w> {
    /// Built in memory.
    Bytes(Vec<u8>),
    /// Written on demand (see [`StreamFn`]).
    Stream(WriteFn<'w>),
}

impl Body<'_> {
    /// Write the content to `w`.
    pub fn write_to(self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        match self {
            Body::Bytes(b) => w.write_all(&b),
            Body::Stream(f) => f(w),
        }
    }
}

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
    outputs: Vec<(&'static str, Output)>,
    documents: Vec<(&'static str, &'static str, DocumentFn)>,
    sections: Vec<(&'static str, SectionFn)>,
}

/// Keys of `summary.json` the engine writes itself; sections may not take them.
pub const ENGINE_KEYS: [&str; 9] = [
    "schema_version",
    "version",
    "scene",
    "seed",
    "files",
    "removed_files",
    "stale_files",
    "stages",
    "timing",
];

impl OutputRegistry {
    /// Register an output under `name`. Panics if the name is taken (a programming error,
    /// found at start-up).
    pub fn add_output(&mut self, name: &'static str, f: OutputFn) {
        assert!(
            self.outputs.iter().all(|(n, _)| *n != name),
            "output `{name}` registered twice"
        );
        self.outputs.push((name, Output::Files(f)));
    }
    /// Register a streamed output under `name`, writing `file`. Panics if the name is taken.
    pub fn add_streamed_output(&mut self, name: &'static str, file: &'static str, f: StreamFn) {
        assert!(
            self.outputs.iter().all(|(n, _)| *n != name),
            "output `{name}` registered twice"
        );
        self.outputs.push((name, Output::Stream(file, f)));
    }
    /// Register a document under `name`, written as `file`. Panics if the name is taken.
    pub fn add_document(&mut self, name: &'static str, file: &'static str, f: DocumentFn) {
        assert!(
            self.outputs.iter().all(|(n, _)| *n != name)
                && self.documents.iter().all(|(n, _, _)| *n != name),
            "output `{name}` registered twice"
        );
        self.documents.push((name, file, f));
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
    /// Register an output of one large `file` written straight to its destination (see
    /// [`StreamFn`]) under a unique `name`.
    fn add_streamed_output(
        &mut self,
        name: &'static str,
        file: &'static str,
        f: StreamFn,
    ) -> &mut Self;
    /// Register a document about the whole run, written as `file` (see [`DocumentFn`]).
    fn add_document(&mut self, name: &'static str, file: &'static str, f: DocumentFn) -> &mut Self;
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
    fn add_streamed_output(
        &mut self,
        name: &'static str,
        file: &'static str,
        f: StreamFn,
    ) -> &mut Self {
        self.world_mut()
            .get_resource_or_init::<OutputRegistry>()
            .add_streamed_output(name, file, f);
        self
    }
    fn add_document(&mut self, name: &'static str, file: &'static str, f: DocumentFn) -> &mut Self {
        self.world_mut()
            .get_resource_or_init::<OutputRegistry>()
            .add_document(name, file, f);
        self
    }
    fn add_summary_section(&mut self, key: &'static str, f: SectionFn) -> &mut Self {
        self.world_mut()
            .get_resource_or_init::<OutputRegistry>()
            .add_summary_section(key, f);
        self
    }
}

/// Version of the `summary.json` layout; raised when a key moves or changes meaning.
pub const SCHEMA_VERSION: u32 = 1;

/// Where a run came from and where it writes, for `summary.json`. The caller (the command
/// line) inserts it before [`collect`]; without it the scene path and hash are `null` and no
/// earlier files are looked for.
#[derive(Resource, Debug, Clone, Default)]
pub struct RunInfo {
    /// The scene file as given on the command line.
    pub scene_path: Option<String>,
    /// FNV-1a 64 hash of the scene file's bytes, 16 hex digits ([`crate::io::hash`]).
    pub scene_fnv1a64: Option<String>,
    /// The output folder, searched for files of an earlier run ([`crate::io::stale`]).
    pub out_dir: Option<std::path::PathBuf>,
}

impl RunInfo {
    /// Read `scene` to hash its text; `out_dir` is where the run will write.
    pub fn from_scene_file(
        scene: &std::path::Path,
        out_dir: Option<&std::path::Path>,
    ) -> std::io::Result<Self> {
        let text = std::fs::read(scene)?;
        Ok(Self {
            scene_path: Some(scene.display().to_string()),
            scene_fnv1a64: Some(crate::io::hash::fnv1a_64_hex(&text)),
            out_dir: out_dir.map(std::path::Path::to_path_buf),
        })
    }
}

/// The program version: `crate` (Cargo version) and `commit` (git commit the binary was built
/// from, `null` when the build had no git checkout).
pub fn version() -> Value {
    json!({
        "crate": env!("CARGO_PKG_VERSION"),
        "commit": option_env!("DEEP_TRAILS_GIT_COMMIT"),
    })
}

/// True for keys that hold a time or a rate (machine dependent): `seconds`, `*_seconds`,
/// `*_per_second`.
pub fn is_timing_key(key: &str) -> bool {
    key == "seconds" || key.ends_with("_seconds") || key.ends_with("_per_second")
}

/// Move every timing key (see [`is_timing_key`]) out of `v`, returning them in the same
/// shape: objects keep their keys (plus `name` where the object has one), arrays keep their
/// positions (`null` for an element without timing); `None` when `v` holds none.
pub fn split_timing(v: &mut Value) -> Option<Value> {
    match v {
        Value::Object(m) => {
            let mut t = Map::new();
            let keys: Vec<String> = m.keys().cloned().collect();
            for k in keys {
                if is_timing_key(&k) {
                    // shift_remove: the keys after it keep their order (remove swaps the last in)
                    if let Some(x) = m.shift_remove(&k) {
                        t.insert(k, x);
                    }
                } else if let Some(sub) = m.get_mut(&k).and_then(split_timing) {
                    t.insert(k, sub);
                }
            }
            if t.is_empty() {
                return None;
            }
            if let Some(name) = m.get("name") {
                t.insert("name".into(), name.clone());
            }
            Some(Value::Object(t))
        }
        Value::Array(a) => {
            let parts: Vec<Value> = a
                .iter_mut()
                .map(|e| split_timing(e).unwrap_or(Value::Null))
                .collect();
            parts
                .iter()
                .any(|p| !p.is_null())
                .then_some(Value::Array(parts))
        }
        _ => None,
    }
}

/// The summary of a finished run, in this order: `schema_version`, `version`, `scene`
/// (`name`, `path`, `fnv1a64`), `seed`, `files` (every file the run writes, `summary.json`
/// last), `removed_files` and `stale_files` (only with an output folder in [`RunInfo`], see
/// [`crate::io::stale`]), `stages` (`name`, `steps`, `converged`), every registered section
/// that returns a value, and `timing`: every time and rate taken out of the above (same
/// shape), plus `threads` and `wall_seconds`. Two runs of one scene and seed give summaries
/// that differ only inside `timing`.
pub fn summary(world: &World, threads: usize, wall_seconds: f64, files: &[&str]) -> Value {
    let mut m = Map::new();
    let info = world.get_resource::<SceneInfo>();
    let run = world.get_resource::<RunInfo>().cloned().unwrap_or_default();
    m.insert("schema_version".into(), json!(SCHEMA_VERSION));
    m.insert("version".into(), version());
    m.insert(
        "scene".into(),
        json!({
            "name": info.map(|i| i.name.clone()),
            "path": run.scene_path,
            "fnv1a64": run.scene_fnv1a64,
        }),
    );
    m.insert(
        "seed".into(),
        json!(world.get_resource::<Seed>().map(|s| s.0)),
    );
    m.insert("files".into(), json!(files));
    if let Some(dir) = &run.out_dir {
        let stale = crate::io::stale::scan(dir, files);
        m.insert("removed_files".into(), json!(stale.removed));
        m.insert("stale_files".into(), json!(stale.stale));
    }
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
    let mut v = Value::Object(m);
    let mut timing = match split_timing(&mut v) {
        Some(Value::Object(t)) => t,
        _ => Map::new(),
    };
    timing.insert("threads".into(), json!(threads));
    timing.insert("wall_seconds".into(), json!(wall_seconds));
    if let Value::Object(m) = &mut v {
        m.insert("timing".into(), Value::Object(timing));
    }
    v
}

/// Every output of a finished run in registration order, then the documents, `summary.json`
/// last, all built in memory (streamed outputs too). Fails on the first output that cannot be
/// built, or when two outputs name the same file.
pub fn collect(world: &World, threads: usize, wall_seconds: f64) -> Result<Files, OutputError> {
    let mut files = Files::new();
    for (name, body) in collect_streamed(world, threads, wall_seconds)? {
        let bytes = match body {
            Body::Bytes(b) => b,
            Body::Stream(f) => {
                let mut b = Vec::new();
                f(&mut b).map_err(|e| OutputError::encode(&name, e))?;
                b
            }
        };
        files.push((name, bytes));
    }
    Ok(files)
}

/// As [`collect`], but the streamed outputs are left as writers for the caller to run into
/// their files (the documents see only the files built in memory). Every check has run when
/// this returns: an error means nothing need be written.
pub fn collect_streamed(
    world: &World,
    threads: usize,
    wall_seconds: f64,
) -> Result<Vec<(String, Body<'_>)>, OutputError> {
    // The files built in memory (what the documents see), and every file in order: an index
    // into `plain` or a writer.
    let mut plain = Files::new();
    let mut order: Vec<(String, Option<WriteFn<'_>>)> = Vec::new();
    let mut owner: Vec<&'static str> = Vec::new();
    let outputs = world
        .get_resource::<OutputRegistry>()
        .map(|r| r.outputs.clone())
        .unwrap_or_default();
    for (name, output) in outputs {
        let built: Vec<(String, Result<Vec<u8>, WriteFn<'_>>)> = match output {
            Output::Files(f) => f(world)?
                .unwrap_or_default()
                .into_iter()
                .map(|(n, b)| (n, Ok(b)))
                .collect(),
            Output::Stream(file, f) => f(world)?
                .map(|w| (file.to_string(), Err(w)))
                .into_iter()
                .collect(),
        };
        for (file, body) in built {
            if let Some(i) = order.iter().position(|(n, _)| *n == file) {
                return Err(OutputError::Duplicate {
                    file,
                    first: owner[i],
                    second: name,
                });
            }
            match body {
                Ok(bytes) => {
                    plain.push((file.clone(), bytes));
                    order.push((file, None));
                }
                Err(w) => order.push((file, Some(w))),
            }
            owner.push(name);
        }
    }
    if order.iter().any(|(n, _)| n == "summary.json") {
        return Err(OutputError::invalid(
            "summary.json",
            "an output may not write the engine's summary file",
        ));
    }
    let documents = world
        .get_resource::<OutputRegistry>()
        .map(|r| r.documents.clone())
        .unwrap_or_default();
    for (name, file, _) in &documents {
        if let Some(i) = order.iter().position(|(n, _)| n == file) {
            return Err(OutputError::Duplicate {
                file: file.to_string(),
                first: owner[i],
                second: name,
            });
        }
    }
    let mut names: Vec<&str> = order.iter().map(|(n, _)| n.as_str()).collect();
    names.extend(documents.iter().map(|(_, file, _)| *file));
    names.push("summary.json");
    let summary = summary(world, threads, wall_seconds, &names);
    let mut built = Vec::new();
    for (_, file, f) in &documents {
        built.push((file.to_string(), Body::Bytes(f(world, &plain, &summary)?)));
    }
    let text = serde_json::to_string_pretty(&summary)?;
    let mut plain = plain.into_iter();
    let mut files: Vec<(String, Body<'_>)> = order
        .into_iter()
        .map(|(name, w)| match w {
            Some(w) => (name, Body::Stream(w)),
            None => {
                let (_, bytes) = plain.next().expect("one plain file per slot");
                (name, Body::Bytes(bytes))
            }
        })
        .collect();
    files.extend(built);
    files.push(("summary.json".into(), Body::Bytes(text.into_bytes())));
    Ok(files)
}
