//! The local surface of a neighbourhood: a weighted least-squares quadric height field over its
//! tangent plane, the moving least squares projection of point-set surfaces (Levin,
//! "Mesh-independent surface interpolation", 2003; Alexa, Behr, Cohen-Or, Fleishman, Levin and
//! Silva, "Computing and rendering point set surfaces", IEEE TVCG 9(1), 2003).
//!
//! A plane fit alone (or the neighbours' centroid) lies on the chord of a curved surface, so
//! moving onto it is a Laplacian step that shrinks spheres and cylinders by about the mean
//! curvature times the squared neighbourhood radius (Taubin, "A signal processing approach to
//! fair surface design", SIGGRAPH 1995). The quadric
//! `w = a u² + b u v + c v² + d u + e v + f` keeps the curvature, so a sphere stays a sphere.

use crate::geom::symmetric_eigen;
use glam::DVec3;

/// Ridge added to the curvature rows of the normal equations, relative to their mean diagonal:
/// when the points do not fix a curvature term (all on one line across the tangent plane, or
/// on two parallel lines), that term goes to zero instead of the solve failing [-].
const CURVATURE_RIDGE: f64 = 1e-3;
/// Ridge on the slope rows, relative to the total kernel weight `Σ w` (Tikhonov
/// regularisation, Hoerl and Kennard, "Ridge regression", Technometrics 12(1), 1970): a slope
/// whose points spread across the tangent direction by a weighted variance below
/// `SLOPE_RIDGE · radius²` (a single line, with a few unsettled points off it) shrinks toward the
/// frame's tangent plane instead of following those few points; a sheet's spread (about 0.05
/// radius² under the kernel) keeps at least 80 % of its slope, and the slopes in the
/// principal-component frame are small anyway [-].
const SLOPE_RIDGE: f64 = 1e-2;
/// Least second eigenvalue of the frame's covariance, relative to its trace, below which the
/// prior normal `n₀` fills in: `M + max(0, FRAME_PRIOR · tr(M) − λ₁) (I − n₀' n₀'ᵀ)`, `n₀'` the
/// prior with its component along the main axis removed. A sheet, whose second eigenvalue is a
/// quarter to a half of the trace, keeps its own frame untouched; points along a line (their
/// direction fixed, the turn about it not) take the plane through the line nearest to
/// perpendicular to `n₀` [-].
const FRAME_PRIOR: f64 = 0.1;

/// The surface under a query point `o` fitted to its weighted neighbours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalSurface {
    /// Signed offset from `o` to the surface along `normal`, m (the foot is `o + offset normal`).
    pub offset: f64,
    /// Unit surface normal at the foot, on the side of the `up` vector given to [`fit_local_surface`].
    pub normal: DVec3,
}

/// Fit the quadric height field to `points` (position, weight > 0) around `o`, within `radius`.
///
/// The tangent frame is the principal-component frame of the points, each counted with its
/// weight (Hoppe, DeRose, Duchamp,
/// McDonald and Stuetzle, "Surface reconstruction from unorganized points", SIGGRAPH 1992,
/// §3.2), its normal on the side of `up`. `up` (unit) is also the prior normal: where the
/// points' second eigenvalue is thin it tops it up across `up` (see [`FRAME_PRIOR`]), so it
/// fixes the frame where the points do not (points along one line, with at most a thin scatter off it, give the plane
/// through the line that is closest to perpendicular to `up`). The coordinates are taken from `o` and the tangent
/// ones scaled by `radius`, so the six unknowns are of one size. Each point's weight is
/// multiplied by Wendland's compactly supported kernel `(1 − r)⁴ (4 r + 1)`, `r = |p − o| /
/// radius` (Wendland, "Piecewise polynomial, positive definite and compactly supported radial
/// functions of minimal degree", Adv. Comput. Math. 4, 1995); the curvature and slope rows
/// carry small ridges ([`CURVATURE_RIDGE`], [`SLOPE_RIDGE`]) so terms the points do not support
/// go to the frame's tangent plane. `None` with fewer than six points, points at one spot or
/// along `up`'s line, or a singular system.
#[allow(
    clippy::needless_range_loop,
    reason = "the subscripts are the normal equations' row and column"
)]
pub fn fit_local_surface(
    o: DVec3,
    up: DVec3,
    radius: f64,
    points: &[(DVec3, f64)],
) -> Option<LocalSurface> {
    if points.len() < 6 {
        return None;
    }
    let (n, t1) = weighted_frame(points, up)?;
    let n = if n.dot(up) < 0.0 { -n } else { n };
    let t2 = n.cross(t1);
    // Normal equations (Σ w φ φᵀ) c = Σ w φ h of φ = (u², uv, v², u, v, 1).
    let mut a = [[0.0f64; 6]; 6];
    let mut b = [0.0f64; 6];
    for &(p, weight) in points {
        let d = p - o;
        let r = d.length() / radius;
        if r >= 1.0 {
            continue;
        }
        let w = weight * (1.0 - r).powi(4) * (4.0 * r + 1.0);
        let (u, v, h) = (d.dot(t1) / radius, d.dot(t2) / radius, d.dot(n));
        let phi = [u * u, u * v, v * v, u, v, 1.0];
        for i in 0..6 {
            b[i] += w * phi[i] * h;
            for j in i..6 {
                a[i][j] += w * phi[i] * phi[j];
            }
        }
    }
    for i in 0..6 {
        for j in 0..i {
            a[i][j] = a[j][i];
        }
    }
    let scale = (0..6).map(|i| a[i][i]).sum::<f64>() / 6.0;
    if scale.is_nan() || scale <= 0.0 {
        return None;
    }
    let total = a[5][5];
    for (i, row) in a.iter_mut().enumerate().take(5) {
        row[i] += if i < 3 {
            scale * CURVATURE_RIDGE
        } else {
            total * SLOPE_RIDGE
        };
    }
    let c = cholesky_solve(a, b)?;
    // Slopes of h over the unscaled tangent coordinates at the origin: ∂h/∂u = d / radius.
    let (gu, gv) = (c[3] / radius, c[4] / radius);
    let normal = (n - t1 * gu - t2 * gv).normalize();
    // The foot along the surface normal: the height c[5] straight above o, projected on it.
    let offset = c[5] * normal.dot(n);
    (offset.is_finite() && normal.is_finite()).then_some(LocalSurface { offset, normal })
}

/// Normal and first tangent of the weighted points' principal-component frame (Hoppe et al.
/// 1992, §3.2: the normal is the eigenvector of the smallest eigenvalue of the covariance), the
/// covariance's second eigenvalue topped up to [`FRAME_PRIOR`] of its trace across the prior
/// normal `up`; `None`
/// when even so the two smallest eigenvalues are within a factor 2 (as
/// [`crate::geom::PlaneFit::is_line_like`]: points at one spot, or along `up`).
fn weighted_frame(points: &[(DVec3, f64)], up: DVec3) -> Option<(DVec3, DVec3)> {
    let (sw, sum) = points
        .iter()
        .fold((0.0, DVec3::ZERO), |(w, s), &(p, pw)| (w + pw, s + p * pw));
    if sw.is_nan() || sw <= 0.0 {
        return None;
    }
    let c = sum / sw;
    let mut m = [[0.0f64; 3]; 3];
    for &(p, w) in points {
        let d = (p - c).to_array();
        for (i, row) in m.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x += w * d[i] * d[j];
            }
        }
    }
    let (mut l, mut axes) = symmetric_eigen(m);
    let prior = FRAME_PRIOR * (m[0][0] + m[1][1] + m[2][2]) - l[1];
    if prior > 0.0 {
        let u = (up - axes[2] * up.dot(axes[2]))
            .normalize_or_zero()
            .to_array();
        for (i, row) in m.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x += prior * (f64::from(u8::from(i == j)) - u[i] * u[j]);
            }
        }
        (l, axes) = symmetric_eigen(m);
    }
    let [l0, l1, l2] = l;
    if l1.is_nan() || l1 <= 2.0 * l0.max(0.0) || l1 <= 1e-6 * l2 {
        return None;
    }
    Some((axes[0], axes[2]))
}

/// Solve the symmetric positive definite 6×6 system `a x = b` by Cholesky factorisation
/// (Golub and Van Loan, "Matrix Computations", 4th ed., 2013, Algorithm 4.2.1); `None` when a
/// pivot is not positive. Written out because one fixed-size solve per plane and step does not
/// justify a linear-algebra crate beside glam.
#[allow(
    clippy::needless_range_loop,
    reason = "the subscripts follow Golub and Van Loan's algorithm"
)]
fn cholesky_solve(mut a: [[f64; 6]; 6], mut b: [f64; 6]) -> Option<[f64; 6]> {
    for j in 0..6 {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let l = d.sqrt();
        a[j][j] = l;
        for i in j + 1..6 {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / l;
        }
    }
    for i in 0..6 {
        for k in 0..i {
            b[i] -= a[i][k] * b[k];
        }
        b[i] /= a[i][i];
    }
    for i in (0..6).rev() {
        for k in i + 1..6 {
            b[i] -= a[k][i] * b[k];
        }
        b[i] /= a[i][i];
    }
    Some(b)
}
