//! Physarum agents, cues, sensing, deposition, trail recording and network analysis.
pub mod network;
