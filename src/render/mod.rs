//! PNG pictures: colour maps, projections, mesh rasteriser, plots.
pub mod colormap;
pub use colormap::Colormap;
