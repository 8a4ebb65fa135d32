//! # Deep Trails
//!
//! An engine for the computational design of fibre-composite surface structures, after
//! Casalnuovo & Erioli, "Deep Trails". See the README for getting started.
//!
//! Module tree (folders by domain):
//! - [`sim`]: simulation, stages, phases, registry, stable ids, per-entity random streams
//! - [`scene`]: RON scene schema, loading, validation and error reporting
//! - [`field`]: the voxel field of chemo-attractant, diffusion and evaporation
//! - [`trails`]: physarum agents, cues, sensing, deposition, trails, network analysis
//! - [`geom`]: geometry kernels (k-d tree, 3x3 eigen solver, normal estimation and
//!   orientation, union-find) shared by every domain
//! - [`planes`]: agent planes wrapping the trails into an implicit surface, oriented point cloud
//! - [`mesh`]: meshes, ball pivoting, cleaning, quad remeshing, metrics
//! - [`fe`]: explicit Belytschko-Tsay shell solver and LS-DYNA keyword decks
//! - [`bodies`]: agent bodies with tentacles on a shell, the ornament network of carbon ribs
//! - [`io`]: writers and readers
//! - [`render`]: PNG pictures
//! - [`study`]: the design study (cue layouts, filter, criteria, ranking, sharding)
//! - [`cli`]: the command line

pub mod bodies;
pub mod cli;
pub mod cpu;
pub mod fe;
pub mod field;
pub mod geom;
pub mod io;
pub mod mesh;
pub mod planes;
pub mod plugins;
pub mod prelude;
pub mod render;
pub mod report;
pub mod scene;
pub mod sim;
pub mod study;
pub mod trails;
