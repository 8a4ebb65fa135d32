//! Explicit shell solver: patch and material tests, the published benchmarks, decks, pictures,
//! thread independence, the FE model in its world, and the structure stage in scenes and on the command line.

mod bad_decks;
mod benchmarks;
mod cli;
mod deck;
mod lane_pass;
mod material;
mod orientation;
mod patch;
mod render;
mod structure_cli;
mod structure_stage;
mod threads;
mod vtu;
mod world;
