//! The design study: the layout filter, the criteria, the ranking maths, the variant scenes,
//! and whole (tiny) studies run once, in shards, killed and resumed, at 1 and 2 threads.

mod cli;
mod criteria;
mod filter;
mod orientations;
mod ranking;
mod resume;
mod scene_text;
