//! The nodal central-difference update for four nodes at once, laid out lane-wise (one array of
//! four per component), so that the compiler turns it into 4-wide SIMD (AVX2 when the CPU has
//! it, chosen at run time; SSE2 otherwise).
//!
//! The formulas are those of the scalar update that stood in `integrator::node_chunk`: the
//! leapfrog step v(n+1/2) = v(n-1/2) + (dt_old + dt_new) / 2 a(n), x(n+1) = x(n) + dt_new
//! v(n+1/2) (LS-DYNA Theory Manual, time integration), the damped form of
//! [`super::damping::damped_velocity`], the constraints of [`super::constraints::apply`] and the
//! trapezoidal energy terms, evaluated per component with the same operations in the same order.
//! The per-node energy terms are returned lane by lane; the caller adds them in node order, so
//! the sums are those of the scalar loop bit for bit.

#![allow(
    clippy::needless_range_loop,
    reason = "component and lane indices address several arrays at once, as in the formulas"
)]

use super::constraints;
use super::damping::damped_velocity;
use super::integrator::NodeUpdate;
use glam::DVec3;
use std::array::from_fn;

/// Nodes per block.
pub const LANES: usize = 4;

type L = [f64; LANES];

/// Three components of four nodes: `[component][lane]`.
pub type Lanes3 = [L; 3];

/// Loads `n <= LANES` vectors from `a[first..]` into lanes; missing lanes are `pad`.
#[inline(always)]
pub fn load(a: &[DVec3], first: usize, n: usize, pad: f64) -> Lanes3 {
    let mut r = [[pad; LANES]; 3];
    for l in 0..n.min(LANES) {
        let v = a[first + l];
        (r[0][l], r[1][l], r[2][l]) = (v.x, v.y, v.z);
    }
    r
}

/// Stores the first `n` lanes into `a[first..]`.
#[inline(always)]
pub fn store(a: &mut [DVec3], first: usize, n: usize, v: &Lanes3) {
    for l in 0..n {
        a[first + l] = DVec3::new(v[0][l], v[1][l], v[2][l]);
    }
}

/// Inputs of one block of four nodes.
pub struct NodeBlock {
    /// Nodal mass in kg.
    pub mass: L,
    /// Rotary inertia in kg m^2.
    pub inertia: L,
    /// Internal forces in N.
    pub f_int: Lanes3,
    /// Internal moments in N m.
    pub m_int: Lanes3,
    /// External forces in N.
    pub f_ext: Lanes3,
    /// External moments in N m.
    pub m_ext: Lanes3,
    /// Fixed-DOF masks.
    pub fixed: [u8; LANES],
}

/// Results of one block: new state and per-node energy terms (in J) to be added in node order.
pub struct NodeBlockOut {
    /// Positions after the step in m.
    pub x: Lanes3,
    /// Velocities at the new half step in m/s.
    pub v: Lanes3,
    /// Angular velocities at the new half step in rad/s.
    pub w: Lanes3,
    /// Kinetic energy at the whole step.
    pub kinetic: L,
    /// External work increment.
    pub external_work: L,
    /// Kinetic energy removed by the start from rest.
    pub rest_work: L,
    /// Energy taken out by global damping.
    pub damping_work: L,
    /// Energy taken out by the velocity scale.
    pub scale_work: L,
    /// The node's motion is finite.
    pub finite: [bool; LANES],
}

crate::cpu::avx2_dispatch! {
    /// Leapfrog update of four nodes (formulas in the module docs). `dt_avg` is the velocity
    /// step (half of dt_new from rest, else the mean of the two steps).
    pub fn update(
        u: &NodeUpdate,
        dt_avg: f64,
        b: &NodeBlock,
        x: &Lanes3,
        v: &Lanes3,
        w: &Lanes3,
    ) -> NodeBlockOut => update_lanes, if crate::cpu::has_avx2()
}

/// x x + y y + z z per lane (glam's `length_squared` order).
#[inline(always)]
fn len2(a: &Lanes3) -> L {
    from_fn(|l| a[0][l] * a[0][l] + a[1][l] * a[1][l] + a[2][l] * a[2][l])
}

/// (a . b) per lane in glam's `dot` order.
#[inline(always)]
fn dot(a: &Lanes3, b: &Lanes3) -> L {
    from_fn(|l| a[0][l] * b[0][l] + a[1][l] * b[1][l] + a[2][l] * b[2][l])
}

/// v0 + dt a per component, or the damped form with the scales of DOFs `dof..dof + 3`.
///
/// Plain loops in a function, not a closure: a closure is compiled without the caller's AVX2
/// when it is not inlined.
#[inline(always)]
fn step(u: &NodeUpdate, dt_avg: f64, v0: &Lanes3, a: &Lanes3, dof: usize) -> Lanes3 {
    let mut r = [[0.0; LANES]; 3];
    for c in 0..3 {
        match u.damping {
            None => {
                for l in 0..LANES {
                    r[c][l] = v0[c][l] + dt_avg * a[c][l];
                }
            }
            Some((d, sc)) => {
                let dc = d * sc[dof + c];
                for l in 0..LANES {
                    r[c][l] = damped_velocity(v0[c][l], a[c][l], dt_avg, dc);
                }
            }
        }
    }
    r
}

#[inline(always)]
fn update_lanes(
    u: &NodeUpdate,
    dt_avg: f64,
    b: &NodeBlock,
    x: &Lanes3,
    v: &Lanes3,
    w: &Lanes3,
) -> NodeBlockOut {
    let (m, inertia) = (b.mass, b.inertia);
    let a: Lanes3 = from_fn(|c| from_fn(|l| (b.f_ext[c][l] - b.f_int[c][l]) / m[l]));
    let al: Lanes3 = from_fn(|c| from_fn(|l| (b.m_ext[c][l] - b.m_int[c][l]) / inertia[l]));
    let zero: Lanes3 = [[0.0; LANES]; 3];
    let rest_work: L = if u.from_rest {
        let (v2, w2) = (len2(v), len2(w));
        from_fn(|l| 0.5 * (m[l] * v2[l] + inertia[l] * w2[l]))
    } else {
        [0.0; LANES]
    };
    let (v0, w0) = if u.from_rest { (zero, zero) } else { (*v, *w) };
    let mut v1 = step(u, dt_avg, &v0, &a, 0);
    let mut w1 = step(u, dt_avg, &w0, &al, 3);
    for c in 0..3 {
        let (tm, rm) = (constraints::translation(c), constraints::rotation(c));
        v1[c] = from_fn(|l| if b.fixed[l] & tm != 0 { 0.0 } else { v1[c][l] });
        w1[c] = from_fn(|l| if b.fixed[l] & rm != 0 { 0.0 } else { w1[c][l] });
    }
    // Work and energy at the whole step n (trapezoid over the two half steps).
    let vm: Lanes3 = from_fn(|c| from_fn(|l| 0.5 * (v0[c][l] + v1[c][l])));
    let wm: Lanes3 = from_fn(|c| from_fn(|l| 0.5 * (w0[c][l] + w1[c][l])));
    let dx: Lanes3 = from_fn(|c| from_fn(|l| u.dt_old * v0[c][l] + u.dt_new * v1[c][l]));
    let dr: Lanes3 = from_fn(|c| from_fn(|l| u.dt_old * w0[c][l] + u.dt_new * w1[c][l]));
    let (fdx, mdr) = (dot(&b.f_ext, &dx), dot(&b.m_ext, &dr));
    let external_work = from_fn(|l| 0.5 * (fdx[l] + mdr[l]));
    let (vm2, wm2) = (len2(&vm), len2(&wm));
    let kinetic = from_fn(|l| 0.5 * (m[l] * vm2[l] + inertia[l] * wm2[l]));
    let damping_work = match u.damping {
        None => [0.0; LANES],
        Some((d, sc)) => {
            let sq = |s: f64, a: &L| -> L { from_fn(|l| s * a[l] * a[l]) };
            let dv: Lanes3 = from_fn(|c| sq(sc[c], &vm[c]));
            let dw: Lanes3 = from_fn(|c| sq(sc[3 + c], &wm[c]));
            from_fn(|l| {
                d * dt_avg
                    * (m[l] * (dv[0][l] + dv[1][l] + dv[2][l])
                        + inertia[l] * (dw[0][l] + dw[1][l] + dw[2][l]))
            })
        }
    };
    let scale_work = if u.velocity_scale != 1.0 {
        let s = u.velocity_scale;
        let (v2, w2) = (len2(&v1), len2(&w1));
        let ke1: L = from_fn(|l| 0.5 * (m[l] * v2[l] + inertia[l] * w2[l]));
        v1 = from_fn(|c| from_fn(|l| v1[c][l] * s));
        w1 = from_fn(|c| from_fn(|l| w1[c][l] * s));
        let (v2, w2) = (len2(&v1), len2(&w1));
        let ke2: L = from_fn(|l| 0.5 * (m[l] * v2[l] + inertia[l] * w2[l]));
        from_fn(|l| ke1[l] - ke2[l])
    } else {
        [0.0; LANES]
    };
    let x1: Lanes3 = from_fn(|c| from_fn(|l| x[c][l] + u.dt_new * v1[c][l]));
    let mut finite = [true; LANES];
    for l in 0..LANES {
        for c in 0..3 {
            finite[l] &= x1[c][l].is_finite() && v1[c][l].is_finite() && w1[c][l].is_finite();
        }
    }
    NodeBlockOut {
        x: x1,
        v: v1,
        w: w1,
        kinetic,
        external_work,
        rest_work,
        damping_work,
        scale_work,
        finite,
    }
}
