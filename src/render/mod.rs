//! PNG pictures: colour maps, projections, mesh rasteriser, plots.
//!
//! Everything is rendered in software, deterministically (same inputs, same bytes):
//! - [`camera`]: orthographic [`Camera`] fitted to a bounding box for a [`View`];
//! - [`raster`]: the z-buffered [`Canvas`] (triangles, quads, polygons, lines, discs, oriented
//!   squares) and PNG output;
//! - [`overlay`]: 2D drawing on a canvas (lines, rectangles, markers, text, colour bars);
//! - [`font`]: the built-in 5x7 bitmap font;
//! - [`ticks`]: "nice" axis ticks;
//! - [`plot`]: [`LinePlot`] charts of histories;
//! - [`heatmap`]: [`Heatmap`] pictures of 2D scalar arrays and maximum-intensity projections.
//!
//! ```
//! use deep_trails::render::{Camera, Canvas, Shading, View};
//! use glam::Vec3;
//! let cam = Camera::fit(Vec3::ZERO, Vec3::ONE, View::Iso, 64, 64);
//! let mut canvas = Canvas::new(64, 64, [255, 255, 255]).with_shading(Shading::LAMBERT);
//! canvas.triangle(&cam, [Vec3::ZERO, Vec3::X, Vec3::Y], [200, 80, 40]);
//! canvas.text(2, 2, "hello", [0, 0, 0], 1);
//! let png = canvas.to_png_bytes();
//! assert!(png.starts_with(b"\x89PNG"));
//! ```
pub mod camera;
pub mod colormap;
pub mod font;
pub mod heatmap;
pub mod overlay;
pub mod plot;
pub mod raster;
pub mod ticks;
pub use camera::{Camera, View};
pub use colormap::Colormap;
pub use heatmap::{Heatmap, HeatmapError, Scale, max_intensity_projection};
pub use overlay::Marker;
pub use plot::LinePlot;
pub use raster::{Canvas, Shading};
