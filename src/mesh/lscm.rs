//! Least-squares conformal map of a triangle mesh onto the plane (Lévy, Petitjean, Ray, Maillot,
//! "Least Squares Conformal Maps for Automatic Texture Atlas Generation", SIGGRAPH 2002).
//!
//! Each triangle's linear map to the plane should satisfy the Cauchy-Riemann equations
//! u_x = v_y, u_y = -v_x in the triangle's own frame; the map minimising the area-weighted sum of
//! their squares, with two vertices pinned, is conformal where the surface is developable and as
//! near conformal as it can be elsewhere (a sphere cap maps close to a stereographic
//! projection). The boundary is free, so a sheet that folds over any plane (a tube, a closed
//! dome) unrolls without overlap. Orientation is kept: a triangle counter-clockwise about its
//! normal stays counter-clockwise in (u, v).
//!
//! The normal equations are solved by conjugate gradients with a Jacobi preconditioner,
//! matrix-free (each iteration applies the per-triangle rows twice). Written by hand: the
//! system is one sparse symmetric positive definite solve, and a sparse linear-algebra crate
//! would cost more build time than these lines.

use super::TriMesh;
use glam::DVec3;

/// Most conjugate-gradient iterations.
const MAX_ITERATIONS: usize = 20_000;

/// Stop when the preconditioned residual has fallen by this factor (node positions need far
/// less: a 1e-8 relative error is a few nanometres on a metre-sized sheet).
const TOLERANCE: f64 = 1e-8;

/// What one map did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LscmStats {
    /// Conjugate-gradient iterations run.
    pub iterations: usize,
    /// Whether the residual reached the tolerance.
    pub converged: bool,
}

/// One Cauchy-Riemann residual row: coefficients of (u, v) at the triangle's three vertices.
struct Row {
    vertices: [u32; 3],
    u: [f64; 3],
    v: [f64; 3],
}

/// The conformal map of a connected triangle mesh: (u, v) per vertex, in the mesh's units.
/// Vertices `pins` keep the given (u, v). Unused vertices keep `start`, the starting guess (for
/// example the projection on the principal plane).
pub fn lscm(
    mesh: &TriMesh,
    start: &[[f64; 2]],
    pins: [(u32, [f64; 2]); 2],
) -> (Vec<[f64; 2]>, LscmStats) {
    let n = mesh.positions.len();
    let rows = rows(mesh);
    let pinned = |i: usize| pins.iter().any(|p| p.0 as usize == i % n);
    // unknowns [u_0 .. u_n-1, v_0 .. v_n-1]
    let mut x = vec![0.0; 2 * n];
    for (i, s) in start.iter().enumerate() {
        x[i] = s[0];
        x[n + i] = s[1];
    }
    for &(i, uv) in &pins {
        x[i as usize] = uv[0];
        x[n + i as usize] = uv[1];
    }
    // y = A^T A x over all unknowns
    let apply = |x: &[f64], y: &mut [f64]| {
        y.iter_mut().for_each(|v| *v = 0.0);
        for r in &rows {
            let val = |c: &[f64; 3], off: usize| -> f64 {
                (0..3).map(|k| c[k] * x[off + r.vertices[k] as usize]).sum()
            };
            // the two Cauchy-Riemann rows of this triangle: (u, v) coefficients (a, b) and
            // (-b, a) rotated
            let r1 = val(&r.u, 0) + val(&r.v, n);
            let r2 = -val(&r.v, 0) + val(&r.u, n);
            for k in 0..3 {
                let i = r.vertices[k] as usize;
                y[i] += r.u[k] * r1 - r.v[k] * r2;
                y[n + i] += r.v[k] * r1 + r.u[k] * r2;
            }
        }
    };
    let mut diag = vec![0.0; 2 * n];
    for r in &rows {
        for k in 0..3 {
            let i = r.vertices[k] as usize;
            let d = r.u[k] * r.u[k] + r.v[k] * r.v[k];
            diag[i] += d;
            diag[n + i] += d;
        }
    }
    let free: Vec<bool> = (0..2 * n).map(|i| !pinned(i) && diag[i] > 0.0).collect();
    // residual of the free unknowns: r = -(A^T A x) on them
    let mut ax = vec![0.0; 2 * n];
    apply(&x, &mut ax);
    let mut r: Vec<f64> = (0..2 * n)
        .map(|i| if free[i] { -ax[i] } else { 0.0 })
        .collect();
    let precondition = |r: &[f64]| -> Vec<f64> {
        (0..2 * n)
            .map(|i| if free[i] { r[i] / diag[i] } else { 0.0 })
            .collect()
    };
    let mut z = precondition(&r);
    let mut p = z.clone();
    let mut rz: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
    let rz0 = rz.max(f64::MIN_POSITIVE);
    let mut stats = LscmStats::default();
    let mut ap = vec![0.0; 2 * n];
    while stats.iterations < MAX_ITERATIONS {
        if rz <= TOLERANCE * TOLERANCE * rz0 {
            stats.converged = true;
            break;
        }
        apply(&p, &mut ap);
        for (i, v) in ap.iter_mut().enumerate() {
            if !free[i] {
                *v = 0.0;
            }
        }
        let pap: f64 = p.iter().zip(&ap).map(|(a, b)| a * b).sum();
        if pap <= 0.0 {
            break;
        }
        let alpha = rz / pap;
        for i in 0..2 * n {
            x[i] += alpha * p[i];
            r[i] -= alpha * ap[i];
        }
        z = precondition(&r);
        let rz_next: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
        let beta = rz_next / rz;
        rz = rz_next;
        for i in 0..2 * n {
            p[i] = z[i] + beta * p[i];
        }
        stats.iterations += 1;
    }
    let uv = (0..n).map(|i| [x[i], x[n + i]]).collect();
    (uv, stats)
}

/// The residual rows of every non-degenerate triangle. In the triangle's frame (x, y) the
/// gradient of the hat function of vertex j is R90(e_j) / (2 A), e_j the edge opposite j, R90
/// the quarter turn; u_x - v_y and u_y + v_x, weighted by sqrt(A) so their squares sum to the
/// conformal energy's integral, are linear in the vertices' (u, v). Both rows share the
/// coefficients (a_j, b_j) = (-e_j.y, -e_j.x) / (2 sqrt A): row 1 = sum a u + b v, row 2 =
/// sum -b u + a v.
fn rows(mesh: &TriMesh) -> Vec<Row> {
    let scale = mesh.total_area() / mesh.triangles.len().max(1) as f64;
    mesh.triangles
        .iter()
        .enumerate()
        .filter_map(|(t, tri)| {
            let [p0, p1, p2] = mesh.corners(t);
            let normal = (p1 - p0).cross(p2 - p0);
            let area = 0.5 * normal.length();
            if area.is_nan() || area <= 1e-9 * scale {
                return None;
            }
            let ex = (p1 - p0).normalize();
            let ey = normal.normalize().cross(ex);
            let local = |p: DVec3| [(p - p0).dot(ex), (p - p0).dot(ey)];
            let q = [local(p0), local(p1), local(p2)];
            let s = 1.0 / (2.0 * area.sqrt());
            let mut u = [0.0; 3];
            let mut v = [0.0; 3];
            for j in 0..3 {
                let (a, b) = (q[(j + 1) % 3], q[(j + 2) % 3]);
                let e = [b[0] - a[0], b[1] - a[1]];
                // u_x coefficient -e.y / 2A; v_y coefficient e.x / 2A enters u_x - v_y as -e.x
                u[j] = -e[1] * s;
                v[j] = -e[0] * s;
            }
            Some(Row {
                vertices: *tri,
                u,
                v,
            })
        })
        .collect()
}
