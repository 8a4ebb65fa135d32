//! Scene files: the RON schema, parsing through the system registry, and error reporting.
//!
//! A scene is parsed in one pass: the registry is consulted for every `Name(...)` entry, so
//! unknown names, misspelt fields, wrong types and out-of-range values all come back as a
//! [`SceneError`] with file, line and column. See [`Scene`] for the layout.

mod entry;
mod error;
mod region;
mod schema;

pub use entry::{SpawnEntry, SystemEntry};
pub use error::SceneError;
pub use region::Region;
pub use schema::{RunSpec, Scene, StageSpec};

use crate::sim::registry::{SystemRegistry, suggest};
use std::cell::Cell;
use std::sync::Arc;

/// Default memory budget for the voxel field and its companions: 4 GiB.
pub const DEFAULT_MEMORY_BUDGET: u64 = 4 << 30;

thread_local! {
    static BUDGET: Cell<u64> = const { Cell::new(DEFAULT_MEMORY_BUDGET) };
}

/// The memory budget in force for the scene being parsed (bytes).
pub(crate) fn memory_budget() -> u64 {
    BUDGET.with(Cell::get)
}

/// Parse a scene from `text`; `file` names it in errors.
pub fn parse_scene(
    text: &str,
    file: &str,
    registry: Arc<SystemRegistry>,
    memory_budget: u64,
) -> Result<Scene, SceneError> {
    let options = ron::Options::default().with_default_extension(
        ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES
            | ron::extensions::Extensions::IMPLICIT_SOME,
    );
    let prev = BUDGET.with(|b| b.replace(memory_budget));
    let parsed = entry::with_registry(registry, || options.from_str::<Scene>(text));
    BUDGET.with(|b| b.set(prev));
    let scene = parsed.map_err(|e| {
        let message = describe(&e.code);
        SceneError::at(file, text, e.span.start.line, e.span.start.col, message)
    })?;
    check_scene(&scene, file, text)?;
    Ok(scene)
}

fn describe(code: &ron::Error) -> String {
    match code {
        ron::Error::NoSuchStructField {
            expected,
            found,
            outer,
        } => {
            let hint = suggest(found, expected.iter().copied())
                .map(|s| format!("; did you mean `{s}`?"))
                .unwrap_or_default();
            let owner = outer
                .as_deref()
                .map(|o| format!(" in `{o}`"))
                .unwrap_or_default();
            format!(
                "unknown field `{found}`{owner}{hint} (expected one of: {})",
                expected.join(", ")
            )
        }
        ron::Error::Message(msg) => rewrite_unknown_field(msg).unwrap_or_else(|| msg.clone()),
        other => other.to_string(),
    }
}

/// Errors from inside registered parameter types arrive as text (they pass through a type-erased
/// deserializer); recognise RON's unknown-field message and add the suggestion.
fn rewrite_unknown_field(msg: &str) -> Option<String> {
    let rest = msg.strip_prefix("Unexpected field named `")?;
    let ticks: Vec<&str> = rest.split('`').collect();
    let found = ticks.first()?;
    let expected: Vec<&str> = ticks.iter().skip(2).step_by(2).copied().collect();
    let hint = suggest(found, expected.iter().copied())
        .map(|s| format!("; did you mean `{s}`?"))
        .unwrap_or_default();
    Some(format!(
        "unknown field `{found}`{hint} (expected one of: {})",
        expected.join(", ")
    ))
}

fn check_scene(scene: &Scene, file: &str, text: &str) -> Result<(), SceneError> {
    if scene.stages.is_empty() {
        return Err(SceneError::whole(file, "the scene has no stages"));
    }
    for (i, s) in scene.stages.iter().enumerate() {
        if scene.stages[..i].iter().any(|o| o.name == s.name) {
            let (line, col) = find(text, &format!("\"{}\"", s.name), 2);
            return Err(SceneError::at(
                file,
                text,
                line,
                col,
                format!("stage name `{}` is used twice", s.name),
            ));
        }
        let bad = match s.run {
            RunSpec::Steps(0) => Some("run: Steps(n) needs n >= 1"),
            RunSpec::Until { max_steps: 0 } => Some("run: Until(max_steps) needs max_steps >= 1"),
            _ => None,
        };
        if let Some(msg) = bad {
            let (line, col) = find(text, &format!("\"{}\"", s.name), 1);
            return Err(SceneError::at(
                file,
                text,
                line,
                col,
                format!("stage `{}`: {msg}", s.name),
            ));
        }
    }
    Ok(())
}

/// Line and column (1-based) of the `nth` occurrence of `needle`, or (0, 0).
pub(crate) fn find(text: &str, needle: &str, nth: usize) -> (usize, usize) {
    let Some((off, _)) = text.match_indices(needle).nth(nth - 1) else {
        return (0, 0);
    };
    let before = &text[..off];
    let line = before.matches('\n').count() + 1;
    let col = off - before.rfind('\n').map_or(0, |p| p + 1) + 1;
    (line, col)
}
