//! Warping correction for the flat one-point shell on a warped quad (Belytschko-Wong-Chiang warping, LS-DYNA
//! *CONTROL_SHELL BWC = 1: nodal velocities and forces projected onto the flat element).
//!
//! A rigid rotation of a warped element about its in-plane axes moves the out-of-plane-offset nodes
//! in the element plane, which the flat element reads as (hourglass) deformation, and forces in the
//! flat plane acting at warped nodes are not in moment equilibrium. Following the rigid-body
//! projection of Belytschko, Wong & Chiang (CMAME 96, 1992) and Belytschko & Leviathan (CMAME 115,
//! 1994), the in-plane velocity induced by the element's rigid rotation (omega_x = B2.v_z,
//! omega_y = -B1.v_z) acting on the warp heights z_I is removed before the strain rates, and the
//! forces are mapped back with the transpose of that projection. Power is preserved exactly.

/// Remove the warp-induced in-plane velocity: v_x,I += z_I B1.v_z, v_y,I += z_I B2.v_z.
#[inline]
pub fn project_velocities(z: &[f64; 4], b1: &[f64; 4], b2: &[f64; 4], v: &mut [[f64; 4]; 3]) {
    let a = b1[0] * v[2][0] + b1[1] * v[2][1] + b1[2] * v[2][2] + b1[3] * v[2][3];
    let b = b2[0] * v[2][0] + b2[1] * v[2][1] + b2[2] * v[2][2] + b2[3] * v[2][3];
    for i in 0..4 {
        v[0][i] += z[i] * a;
        v[1][i] += z[i] * b;
    }
}

/// Transpose of [`project_velocities`] applied to local forces: f_z,J += B1_J sum z f_x + B2_J sum z f_y.
#[inline]
pub fn project_forces(z: &[f64; 4], b1: &[f64; 4], b2: &[f64; 4], f: &mut [[f64; 4]; 3]) {
    let sx = z[0] * f[0][0] + z[1] * f[0][1] + z[2] * f[0][2] + z[3] * f[0][3];
    let sy = z[0] * f[1][0] + z[1] * f[1][1] + z[2] * f[1][2] + z[3] * f[1][3];
    for j in 0..4 {
        f[2][j] += b1[j] * sx + b2[j] * sy;
    }
}
