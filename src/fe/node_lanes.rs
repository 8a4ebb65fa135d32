//! The nodal central-difference update for four nodes at once, laid out lane-wise (one array of
//! four per component), so that the compiler turns it into 4-wide SIMD (AVX2 when the CPU has
//! it, chosen at run time; SSE2 otherwise). [`update_chunk`] runs a whole chunk of nodes in one
//! SIMD-compiled function: per block of four, the gather of the element nodal forces into f_int
//! and m_int (per node over its element slots in element order, so the sums do not depend on
//! the thread count), the load of the nodal state into lanes, the update, the store and the
//! energy sums.
//!
//! The formulas are those of the scalar update that stood in `integrator::node_chunk`: the
//! leapfrog step v(n+1/2) = v(n-1/2) + (dt_old + dt_new) / 2 a(n), x(n+1) = x(n) + dt_new
//! v(n+1/2) (LS-DYNA Theory Manual, time integration), the damped form of
//! [`super::damping::damped_velocity`], the constraints of [`super::constraints::apply`] and the
//! trapezoidal energy terms, evaluated per component with the same operations in the same order.
//! The per-node energy terms are added in node order, so the sums are those of the scalar loop
//! bit for bit.

#![allow(
    clippy::needless_range_loop,
    reason = "component and lane indices address several arrays at once, as in the formulas"
)]

use super::constraints;
use super::damping::damped_velocity;
use super::integrator::{NodePass, NodeUpdate};
use glam::DVec3;
use std::array::from_fn;

/// Nodes per block.
pub const LANES: usize = 4;

type L = [f64; LANES];

/// Three components of four nodes: `[component][lane]`.
type Lanes3 = [L; 3];

/// Loads `n <= LANES` vectors from `a[first..]` into lanes; missing lanes are `pad`.
#[inline(always)]
fn load(a: &[DVec3], first: usize, n: usize, pad: f64) -> Lanes3 {
    let mut r = [[pad; LANES]; 3];
    // One bounds check for the block (n is a constant in full blocks), none per lane.
    let a = &a[first..first + n.min(LANES)];
    for l in 0..a.len() {
        let v = a[l];
        (r[0][l], r[1][l], r[2][l]) = (v.x, v.y, v.z);
    }
    r
}

/// Stores the first `n` lanes into `a[first..]`.
#[inline(always)]
fn store(a: &mut [DVec3], first: usize, n: usize, v: &Lanes3) {
    let a = &mut a[first..first + n.min(LANES)];
    for l in 0..a.len() {
        a[l] = DVec3::new(v[0][l], v[1][l], v[2][l]);
    }
}

/// Inputs of one block of four nodes.
struct NodeBlock {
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
struct NodeBlockOut {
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

/// The arrays a nodal update reads: per-node constants and loads, and the element nodal forces
/// with the node -> element-slot incidence they are gathered through (see
/// [`super::state::FeState`], whose fields these are).
pub struct NodeInputs<'a> {
    /// Nodal mass in kg.
    pub mass: &'a [f64],
    /// Rotary inertia in kg m^2.
    pub inertia: &'a [f64],
    /// External forces in N.
    pub f_ext: &'a [DVec3],
    /// External moments in N m.
    pub m_ext: &'a [DVec3],
    /// Fixed-DOF masks.
    pub fixed: &'a [u8],
    /// CSR offsets into `incidence` per node.
    pub incidence_start: &'a [u32],
    /// Node -> incident (element * 4 + slot) entries, in element order.
    pub incidence: &'a [u32],
    /// Element nodal forces in N (slots 0..4) and moments in N m (slots 4..8).
    pub elem_force: &'a [[DVec3; 8]],
}

/// The arrays of one chunk of nodes, from node index `first`, that a nodal update writes.
pub struct NodeChunk<'a> {
    /// Index of the chunk's first node.
    pub first: usize,
    /// Positions in m.
    pub x: &'a mut [DVec3],
    /// Velocities in m/s.
    pub v: &'a mut [DVec3],
    /// Angular velocities in rad/s.
    pub w: &'a mut [DVec3],
    /// Internal forces in N (written by the gather).
    pub f_int: &'a mut [DVec3],
    /// Internal moments in N m (written by the gather).
    pub m_int: &'a mut [DVec3],
}

crate::cpu::avx2_dispatch! {
    /// Gather and leapfrog update of the nodes of chunk `c`, four at a time (formulas in the
    /// module docs). `dt_avg` is the velocity step (half of dt_new from rest, else the mean of
    /// the two steps). The energy terms are summed in node order.
    pub fn update_chunk(
        u: &NodeUpdate,
        dt_avg: f64,
        ro: &NodeInputs,
        c: &mut NodeChunk,
    ) -> NodePass => chunk_lanes, if crate::cpu::has_avx2()
}

#[inline(always)]
fn chunk_lanes(u: &NodeUpdate, dt_avg: f64, ro: &NodeInputs, c: &mut NodeChunk) -> NodePass {
    // The plain update (no start from rest, no global damping, no velocity scale: every
    // transient cycle without damping) compiled on its own, without the other terms' branches
    // and values; the same operations as the general build in that case.
    if !u.from_rest && u.damping.is_none() && u.velocity_scale == 1.0 {
        chunk_with::<true>(u, dt_avg, ro, c)
    } else {
        chunk_with::<false>(u, dt_avg, ro, c)
    }
}

/// [`chunk_lanes`] with `PLAIN` true only where the update has no start from rest, damping or
/// velocity scale.
#[inline(always)]
fn chunk_with<const PLAIN: bool>(
    u: &NodeUpdate,
    dt_avg: f64,
    ro: &NodeInputs,
    c: &mut NodeChunk,
) -> NodePass {
    let mut p = NodePass::default();
    let n = c.x.len();
    let mut k = 0;
    while k < n {
        // A full block with a constant count, so that its loops are unrolled into lanes; the
        // last, short block with its own count.
        if n - k >= LANES {
            block::<PLAIN>(u, dt_avg, ro, c, k, LANES, &mut p);
            k += LANES;
        } else {
            block::<PLAIN>(u, dt_avg, ro, c, k, n - k, &mut p);
            k = n;
        }
    }
    p
}

/// Internal force and moment of node `i`: its element nodal forces summed in element order.
#[inline(always)]
fn gather(ro: &NodeInputs, i: usize) -> (DVec3, DVec3) {
    let mut f = DVec3::ZERO;
    let mut m = DVec3::ZERO;
    let slots = &ro.incidence[ro.incidence_start[i] as usize..ro.incidence_start[i + 1] as usize];
    // Element e's force at slot s is entry 8 e + s of the flat array, its moment 8 e + 4 + s;
    // 8 e + s = 2 (4 e + s) - s.
    let flat = ro.elem_force.as_flattened();
    for &slot in slots {
        let slot = slot as usize;
        let at = 2 * slot - (slot & 3);
        let fm = &flat[at..at + 5];
        f += fm[0];
        m += fm[4];
    }
    (f, m)
}

/// The `cnt <= LANES` nodes of chunk `c` from its node `k`: gather, update, store, sums.
#[inline(always)]
fn block<const PLAIN: bool>(
    u: &NodeUpdate,
    dt_avg: f64,
    ro: &NodeInputs,
    c: &mut NodeChunk,
    k: usize,
    cnt: usize,
    p: &mut NodePass,
) {
    let i = c.first + k;
    let mut b = NodeBlock {
        mass: [1.0; LANES],
        inertia: [1.0; LANES],
        f_int: [[0.0; LANES]; 3],
        m_int: [[0.0; LANES]; 3],
        f_ext: load(ro.f_ext, i, cnt, 0.0),
        m_ext: load(ro.m_ext, i, cnt, 0.0),
        fixed: [0; LANES],
    };
    let cnt = cnt.min(LANES);
    let (f_int, m_int) = (&mut c.f_int[k..k + cnt], &mut c.m_int[k..k + cnt]);
    let (mass, inertia, fixed) = (
        &ro.mass[i..i + cnt],
        &ro.inertia[i..i + cnt],
        &ro.fixed[i..i + cnt],
    );
    for l in 0..cnt {
        let (f, m) = gather(ro, i + l);
        f_int[l] = f;
        m_int[l] = m;
        (b.f_int[0][l], b.f_int[1][l], b.f_int[2][l]) = (f.x, f.y, f.z);
        (b.m_int[0][l], b.m_int[1][l], b.m_int[2][l]) = (m.x, m.y, m.z);
        b.mass[l] = mass[l];
        b.inertia[l] = inertia[l];
        b.fixed[l] = fixed[l];
    }
    let r = update_lanes::<PLAIN>(
        u,
        dt_avg,
        &b,
        &load(c.x, k, cnt, 0.0),
        &load(c.v, k, cnt, 0.0),
        &load(c.w, k, cnt, 0.0),
    );
    store(c.x, k, cnt, &r.x);
    store(c.v, k, cnt, &r.v);
    store(c.w, k, cnt, &r.w);
    for l in 0..cnt {
        if !PLAIN && u.from_rest {
            p.damping_work += r.rest_work[l];
        }
        p.external_work += r.external_work[l];
        p.kinetic += r.kinetic[l];
        if !PLAIN && u.damping.is_some() {
            p.damping_work += r.damping_work[l];
        }
        if !PLAIN && u.velocity_scale != 1.0 {
            p.damping_work += r.scale_work[l];
        }
    }
    // `&`, not `&&`: one branch per block on the vector compare.
    let mut all_finite = true;
    for l in 0..cnt {
        all_finite &= r.finite[l];
    }
    if !all_finite && p.bad_node.is_none() {
        p.bad_node = (0..cnt).find(|&l| !r.finite[l]).map(|l| i + l);
    }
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
fn step<const PLAIN: bool>(
    u: &NodeUpdate,
    dt_avg: f64,
    v0: &Lanes3,
    a: &Lanes3,
    dof: usize,
) -> Lanes3 {
    let mut r = [[0.0; LANES]; 3];
    let damping = if PLAIN { None } else { u.damping };
    for c in 0..3 {
        match damping {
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
fn update_lanes<const PLAIN: bool>(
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
    let from_rest = !PLAIN && u.from_rest;
    let rest_work: L = if from_rest {
        let (v2, w2) = (len2(v), len2(w));
        from_fn(|l| 0.5 * (m[l] * v2[l] + inertia[l] * w2[l]))
    } else {
        [0.0; LANES]
    };
    let (v0, w0) = if from_rest { (zero, zero) } else { (*v, *w) };
    let mut v1 = step::<PLAIN>(u, dt_avg, &v0, &a, 0);
    let mut w1 = step::<PLAIN>(u, dt_avg, &w0, &al, 3);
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
    let damping_work = match if PLAIN { None } else { u.damping } {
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
    let scale_work = if !PLAIN && u.velocity_scale != 1.0 {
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
            // `&`, not `&&`: without the short-circuit branches this compiles to vector compares.
            finite[l] &= x1[c][l].is_finite() & v1[c][l].is_finite() & w1[c][l].is_finite();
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
