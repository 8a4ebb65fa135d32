//! Mesh stage: ball pivoting, normals, holes, quads, metrics, the .glb writer and the `mesh` command.
//!
//! The kernels' own tests, one file per library module: the pivoting ball and its grid, cells,
//! edges, hole patches, quality, vertex faces, the mesh picture and the isomesh's smooth minimum.

mod bad_meshes;
mod ball_pivot;
mod cells;
mod clean;
mod cli;
mod edges;
mod glb;
mod hole_patch;
mod holes;
mod isomesh;
mod mesh_render;
mod metrics;
mod normals;
mod pivot_ball;
mod pivot_grid;
mod pivot_out_edges;
mod pivot_step;
mod ply;
mod quads;
mod quality;
mod radius;
mod smooth_min;
mod vertex_faces;
