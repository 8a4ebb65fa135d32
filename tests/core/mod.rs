//! Engine core: scene parsing and errors, custom systems, plugin outputs and summary sections,
//! progress reporting, the CLI contract, determinism across thread counts, and the
//! rasteriser's pictures.

mod bad_scenes;
mod cli_terminal;
mod custom_system;
mod determinism;
mod params_doc;
mod plugin_outputs;
mod render_gallery;
mod report_html;
mod scene_errors;
mod scene_needs;
mod scenes_validate;
mod summary;
