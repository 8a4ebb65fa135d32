//! Trails stage: agents, sensing and motion rules, the network analysis on synthetic fields, and
//! Steiner-tree convergence of whole scenes.

mod agents;
mod convergence;
mod kernels;
mod network_steiner;
mod network_synthetic;
mod steiner;
mod trails_picture;
mod user_edits;
