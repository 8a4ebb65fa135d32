//! Helpers shared by the test suite and the benches: analytic sample clouds, analytic surfaces
//! with curve sets, hand-built quad meshes, the FE benchmark models, synthetic trail networks,
//! the fuzzing driver and the bad-input check of the command line.
//! Benches include single files of it by `#[path]`.
#![allow(dead_code, reason = "each bench includes a subset of the helpers")]

pub mod cli;
pub mod fe_models;
pub mod fuzz;
pub mod meshes;
pub mod networks;
pub mod samples;
pub mod split_mix;
pub mod surfaces;
