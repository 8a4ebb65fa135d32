//! The structure stage's outputs, all in the `fe/` folder: the result files of
//! [`FeResults::files`](super::FeResults::files), the keyword deck `structure.k`,
//! `deformed.png`, `history.png` (when nodes were traced), and the `fe` summary section.

use super::StructureResults;
use super::render::{DeformedOptions, HistoryOptions, deformed_png, history_png};
use crate::sim::outputs::{Files, OutputError};
use bevy_ecs::prelude::*;
use serde_json::Value;

/// Every file of the `fe/` folder.
pub fn fe_files(world: &World) -> Result<Option<Files>, OutputError> {
    let Some(st) = world.get_resource::<StructureResults>() else {
        return Ok(None);
    };
    let mut files: Files = st
        .results
        .files("fe")
        .map_err(|e| OutputError::invalid("fe/", e))?
        .into_iter()
        .map(|(n, b)| (format!("fe/{n}"), b))
        .collect();
    files.push((
        "fe/structure.k".into(),
        super::deck::write_deck(&st.model).into_bytes(),
    ));
    let png = deformed_png(&st.results, &DeformedOptions::default())
        .map_err(|e| OutputError::invalid("fe/deformed.png", e))?;
    files.push(("fe/deformed.png".into(), png));
    if !st.results.nodout.is_empty() {
        let png = history_png(&st.results, &HistoryOptions::default())
            .map_err(|e| OutputError::invalid("fe/history.png", e))?;
        files.push(("fe/history.png".into(), png));
    }
    Ok(Some(files))
}

/// The `fe` section ([`StructureResults::section`]).
pub fn fe_section(world: &World) -> Option<Value> {
    Some(world.get_resource::<StructureResults>()?.section())
}
