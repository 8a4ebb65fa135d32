//! Trails stage: agents, sensing and motion rules, the network analysis on synthetic fields, and
//! Steiner-tree convergence of whole scenes.
//!
//! The kernels' own tests, one file per library module: sensing, motion and deposits, field
//! diffusion, cue layouts, and each step of the network analysis (threshold, mask, thinning,
//! simple points, graph, pruning, simplification, angles, minimum spanning and Steiner trees).

mod agents;
mod angles;
mod convergence;
mod cue_emission;
mod deposit;
mod field_diffuse;
mod kernels;
mod lattice_orientation;
mod layout;
mod mask;
mod motor;
mod mst;
mod network_analyse;
mod network_graph;
mod network_grid;
mod network_params;
mod network_scale;
mod network_steiner;
mod network_synthetic;
mod prune;
mod sense;
mod sensor;
mod simple_point;
mod simplify;
mod steiner;
mod steiner_kernels;
mod thinning;
mod threshold;
mod trails_picture;
mod user_edits;
