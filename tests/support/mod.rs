//! Helpers shared by the test suite and the benches: analytic sample clouds, the FE benchmark
//! models and synthetic trail networks. Benches include single files of it by `#[path]`.
#![allow(dead_code, reason = "each bench includes a subset of the helpers")]

pub mod fe_models;
pub mod networks;
pub mod samples;
pub mod split_mix;
