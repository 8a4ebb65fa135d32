//! Planes stage: geometry against known surfaces, wrapping constructed curve sets, determinism,
//! bad trajectory input.

#[path = "../support/mod.rs"]
mod support;

mod bad_input;
mod components;
mod determinism;
mod geometry;
mod wrap;
