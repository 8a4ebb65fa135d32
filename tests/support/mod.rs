//! Helpers shared by the test suite and the benches: analytic sample clouds, analytic surfaces
//! with curve sets, the FE benchmark models, synthetic trail networks and the fuzzing driver.
//! Benches include single files of it by `#[path]`.
#![allow(dead_code, reason = "each bench includes a subset of the helpers")]

pub mod fe_models;
pub mod fuzz;
pub mod networks;
pub mod samples;
pub mod split_mix;
pub mod surfaces;
