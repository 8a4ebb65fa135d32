//! Planes stage: geometry against known surfaces, determinism, bad trajectory input.

#[path = "../support/mod.rs"]
mod support;

mod bad_input;
mod determinism;
mod components;
mod geometry;
