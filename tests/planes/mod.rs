//! Planes stage: geometry against known surfaces, determinism, bad trajectory input.

mod bad_input;
mod components;
mod determinism;
mod geometry;
