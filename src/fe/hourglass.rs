//! Hourglass control of the one-point Belytschko-Tsay shell (LS-DYNA Theory Manual, Belytschko-Tsay shell hourglass control;
//! Belytschko, Lin & Tsay 1984).
//!
//! The Flanagan-Belytschko projection gamma_I = 1/4 [h_I - (h.x) B1_I - (h.y) B2_I], with
//! h = (1, -1, 1, -1), is orthogonal to every linear field, so hourglass forces vanish for rigid
//! motion and constant strain. Five modes are resisted: in-plane x, y (membrane), w (out of plane)
//! and the two in-plane rotations.

use crate::fe::model::HourglassForm;

/// Hourglass shape vector h.
pub const H: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// Prepared hourglass constants of a part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HourglassProps {
    /// Viscous or stiffness form.
    pub form: HourglassForm,
    /// Coefficient QM.
    pub qm: f64,
}

/// Flanagan-Belytschko gamma vectors (Belytschko-Tsay shell section of the LS-DYNA Theory Manual).
#[inline]
pub fn gamma(x: &[f64; 4], y: &[f64; 4], b1: &[f64; 4], b2: &[f64; 4]) -> [f64; 4] {
    let hx = H[0] * x[0] + H[1] * x[1] + H[2] * x[2] + H[3] * x[3];
    let hy = H[0] * y[0] + H[1] * y[1] + H[2] * y[2] + H[3] * y[3];
    std::array::from_fn(|i| 0.25 * (H[i] - hx * b1[i] - hy * b2[i]))
}

/// Element data the hourglass forces need.
pub struct HourglassInput<'a> {
    /// Gamma vectors.
    pub gamma: &'a [f64; 4],
    /// Local velocities per component [x, y, z][node].
    pub v: &'a [[f64; 4]; 3],
    /// Local angular velocities per component [x, y, z][node].
    pub w: &'a [[f64; 4]; 3],
    /// B1.B1 + B2.B2 in 1/m^2.
    pub bb: f64,
    /// Area in m^2.
    pub area: f64,
}

/// Material data the hourglass forces need.
pub struct HourglassMaterial {
    /// Young's modulus in Pa.
    pub e: f64,
    /// Shear modulus in Pa.
    pub g: f64,
    /// Density used for the mass (possibly mass-scaled) in kg/m^3.
    pub rho: f64,
    /// Thickness in m.
    pub t: f64,
    /// Shear factor.
    pub shrf: f64,
}

/// Add hourglass forces and moments to the local nodal arrays; returns the hourglass work
/// increment over `dt` in J.
///
/// Stiffness form (IHQ 4-5): Q += dt C qdot with C_M = QM E t A/8 B.B, C_w = QM k G t^3/12 B.B,
/// C_theta = QM E t^3 A/192 B.B (LS-DYNA Theory Manual, BT shell hourglass). Viscous form
/// (IHQ 1-3, our reading: the manual does not spell the viscous shell form out): Q = 2 QM sqrt(C m) qdot with the same C at
/// QM = 1 and m the nodal mass (or rotary inertia) of the element: QM is the fraction of critical
/// damping of each hourglass mode.
#[inline]
pub fn add_forces(
    inp: &HourglassInput,
    mat: &HourglassMaterial,
    props: &HourglassProps,
    dt: f64,
    q: &mut [f64; 5],
    f: &mut [[f64; 4]; 3],
    m: &mut [[f64; 4]; 3],
) -> f64 {
    let g = inp.gamma;
    let dot = |a: &[f64; 4]| g[0] * a[0] + g[1] * a[1] + g[2] * a[2] + g[3] * a[3];
    // Rates: membrane x, y; w; rotation x, y.
    let qdot = [
        dot(&inp.v[0]),
        dot(&inp.v[1]),
        dot(&inp.v[2]),
        dot(&inp.w[0]),
        dot(&inp.w[1]),
    ];
    let t = mat.t;
    let km = mat.e * t * inp.area / 8.0 * inp.bb;
    let kw = mat.shrf * mat.g * t * t * t / 12.0 * inp.bb;
    let kr = mat.e * t * t * t * inp.area / 192.0 * inp.bb;
    let k = [km, km, kw, kr, kr];
    let mut work = 0.0;
    match props.form {
        HourglassForm::Stiffness => {
            for i in 0..5 {
                let old = q[i];
                q[i] += dt * props.qm * k[i] * qdot[i];
                work += dt * 0.5 * (old + q[i]) * qdot[i];
            }
        }
        HourglassForm::Viscous => {
            let mass = mat.rho * t * inp.area / 4.0;
            let inertia = crate::fe::mass::rotary_inertia(mass, inp.area, t, 1.0 / 9.0);
            let mm = [mass, mass, mass, inertia, inertia];
            for i in 0..5 {
                q[i] = 2.0 * props.qm * (k[i] * mm[i]).sqrt() * qdot[i];
                work += dt * q[i] * qdot[i];
            }
        }
    }
    for n in 0..4 {
        f[0][n] += g[n] * q[0];
        f[1][n] += g[n] * q[1];
        f[2][n] += g[n] * q[2];
        m[0][n] += g[n] * q[3];
        m[1][n] += g[n] * q[4];
    }
    work
}
