//! Mesh stage: ball pivoting, normals, holes, quads, metrics, the .glb writer and the `mesh` command.

mod bad_meshes;
mod ball_pivot;
mod cli;
mod glb;
mod holes;
mod isomesh;
mod metrics;
mod normals;
mod ply;
mod quads;
mod radius;
