//! Planes stage: geometry against known surfaces, wrapping constructed curve sets, determinism,
//! the drift budget, bad trajectory input.
//!
//! The kernels' own tests: the local quadric fit, trajectories and OBJ curve input.

mod bad_input;
mod components;
mod determinism;
mod drift_budget;
mod geometry;
mod local_quadric;
mod obj_curves;
mod trajectories;
mod wrap;
