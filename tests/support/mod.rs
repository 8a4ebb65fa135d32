//! Helpers shared by the test binaries: analytic sample clouds, analytic surfaces with curve
//! sets, the FE benchmark models and synthetic trail networks. Each binary includes this module and uses a subset of it.
#![allow(dead_code, reason = "each test binary uses a subset of the helpers")]

pub mod fe_models;
pub mod fuzz;
pub mod networks;
pub mod samples;
pub mod split_mix;
pub mod surfaces;
