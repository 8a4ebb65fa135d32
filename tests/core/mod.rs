//! Engine core: scene parsing and errors, custom systems, plugin outputs and summary sections,
//! progress reporting, the CLI contract, determinism across thread counts, and the
//! rasteriser's pictures.
//!
//! The kernels' own tests, one file per library module: geometry (`closest_point`, `eigen`,
//! `normal`, `orient`, `point_index`, `surface_nets`, `union_find`), rendering (`camera`,
//! `colormap`, `font`, `heatmap`, `overlay`, `plot`, `raster`, `ticks`), formats (`atomic`,
//! `ply_format`, `polyline_obj`, `vti`), scene messages, the seeded generator (`rng`) and the
//! in-order pipeline (`in_order`).

mod atomic;
mod bad_scenes;
mod camera;
mod cli_terminal;
mod closest_point;
mod colormap;
mod custom_system;
mod determinism;
mod eigen;
mod font;
mod heatmap;
mod in_order;
mod normal;
mod orient;
mod overlay;
mod params_doc;
mod plot;
mod plugin_outputs;
mod ply_format;
mod point_index;
mod polyline_obj;
mod raster;
mod render_gallery;
mod report_html;
mod rng;
mod scene_errors;
mod scene_message;
mod scene_needs;
mod scenes_validate;
mod summary;
mod surface_nets;
mod ticks;
mod union_find;
mod vti;
