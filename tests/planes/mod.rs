//! Planes stage: geometry against known surfaces, wrapping constructed curve sets, determinism,
//! bad trajectory input.

mod bad_input;
mod components;
mod determinism;
mod geometry;
mod wrap;
