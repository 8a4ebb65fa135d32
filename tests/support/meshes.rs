//! Quad meshes built by hand for the tests: structured grids on a map of the unit square, flat
//! plates and strips, a grid wrapped on a cylinder, and the `ShellMesh` resource a scene's
//! structure and bodies stages start from.

use deep_trails::mesh::load::measure;
use deep_trails::mesh::{MeshParams, PolyMesh, ShellMesh};
use glam::DVec3;

/// `mesh` as the shell a stage reads (`ShellMesh`), measured with the default mesh parameters.
pub fn shell(mesh: PolyMesh) -> ShellMesh {
    let p = MeshParams::default();
    ShellMesh {
        report: measure(&mesh, &p),
        mesh,
        quality: p.quality,
    }
}

/// An `nx` x `ny` grid of quads, vertex (i, j) at index j (nx + 1) + i placed at
/// `at(i / nx, j / ny)`, each quad counter-clockwise in (i, j).
pub fn grid(nx: usize, ny: usize, at: impl Fn(f64, f64) -> DVec3) -> PolyMesh {
    let mut positions = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            positions.push(at(i as f64 / nx as f64, j as f64 / ny as f64));
        }
    }
    let v = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut quads = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            quads.push([v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    PolyMesh {
        positions,
        triangles: Vec::new(),
        quads,
    }
}

/// The flat plate (or strip) [0, lx] x [0, ly] at z = 0 as `nx` x `ny` quads [m].
pub fn plate(nx: usize, ny: usize, lx: f64, ly: f64) -> PolyMesh {
    grid(nx, ny, |u, v| DVec3::new(lx * u, ly * v, 0.0))
}

/// The `n` x `n` grid of [-h, h]^2 wrapped on a cylinder of `radius` about the y axis, touching
/// z = 0 along x = 0 and bending towards -z: the x coordinate becomes arc length [m].
pub fn cylinder(n: usize, h: f64, radius: f64) -> PolyMesh {
    grid(n, n, |u, v| {
        let (s, y) = (-h + 2.0 * h * u, -h + 2.0 * h * v);
        DVec3::new(
            radius * (s / radius).sin(),
            y,
            radius * (s / radius).cos() - radius,
        )
    })
}
