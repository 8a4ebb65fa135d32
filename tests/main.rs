//! The integration test suite: one binary with a module per area, so the crate's generic code is
//! instantiated and linked once for all of them and one pool of test threads balances the long
//! tests of every area. Filter by area with the module path: `cargo test --test suite fe::`.
//!
//! Areas: `core` (scene parsing and errors, custom systems, plugin outputs, the CLI contract,
//! determinism, pictures, the run report), `trails`, `planes`, `mesh`, `fe`, `chain` (cues to an
//! analysed shell), `study` (the design study) and `bodies` (agent bodies and the ornament).
//! Shared helpers live in `support`.

mod support;

mod bodies;
mod chain;
mod core;
mod fe;
mod mesh;
mod planes;
mod study;
mod trails;
