//! Central-difference (leapfrog) integration with a variable step (LS-DYNA Theory Manual, time
//! integration: v(n+1/2) = v(n-1/2) + (dt_old + dt_new) / 2 a(n)), and the
//! per-cycle kernels the ECS systems run: the element loop, external loads and the nodal update
//! (which gathers the element forces first, node block by node block).
//!
//! Inside a chunk, runs of four quads of one part go through the lane kernel [`super::lanes`]
//! (bit-identical to [`super::shell::element_forces`], which takes the rest).
//!
//! Parallelism is data parallelism inside each kernel (rayon) over fixed-size chunks; per-element
//! results do not depend on the chunking, nodal forces are gathered per node in element order, and
//! energy sums are formed per chunk and added in chunk order. Results are therefore bit-identical
//! for any thread count.

use super::lanes::{self, LANES};
use super::node_lanes;
use super::shell::{self, ElementFailure};
use super::state::{CHUNK, FeLoads, FeState};
use glam::DVec3;
use rayon::prelude::*;

/// Sums from one element pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementPass {
    /// Internal work increment in J.
    pub internal_work: f64,
    /// Hourglass work increment in J.
    pub hourglass_work: f64,
    /// Smallest element step L_s / c in s, and the element index that has it.
    pub min_step: (f64, usize),
    /// Newly eroded elements.
    pub eroded: usize,
}

/// A failed element: index and why.
pub type ElementError = (usize, ElementFailure);

/// Which element kernel a pass uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// Runs of four quads of one part through the lane kernel [`super::lanes`], the rest
    /// through the scalar one (the solver's choice).
    Lanes,
    /// Every element through the scalar reference kernel [`super::shell::element_forces`], the
    /// oracle the lane kernel is tested against (bit for bit) and its benchmark baseline.
    Scalar,
}

fn element_chunk(
    s: &FeStateView,
    kernel: Kernel,
    first: usize,
    elem: &mut [shell::ElementState],
    ips: &mut [super::material::IpState],
    out: &mut [[DVec3; 8]],
    dt: f64,
) -> Result<ElementPass, ElementError> {
    let mut pass = ElementPass {
        internal_work: 0.0,
        hourglass_work: 0.0,
        min_step: (f64::INFINITY, first),
        eroded: 0,
    };
    let stride = s.nip_stride;
    let book = |pass: &mut ElementPass, e: usize, was: bool, now: bool, r: &shell::ElementStep| {
        if now && !was {
            pass.eroded += 1;
        }
        pass.internal_work += r.internal_work;
        pass.hourglass_work += r.hourglass_work;
        let step = r.length / s.wave_speed[e];
        if !was && step < pass.min_step.0 {
            pass.min_step = (step, e);
        }
    };
    let n = elem.len();
    let wide = crate::cpu::has_avx2();
    let mut k = 0;
    while k < n {
        // Four quads of one part that are not eroded go through the lane kernel; the sums are
        // booked in element order either way, so the result does not depend on the batching.
        if kernel == Kernel::Lanes && k + LANES <= n {
            let e0 = first + k;
            let part = s.elem_part[e0];
            let batch = (e0..e0 + LANES).all(|e| s.elem_part[e] == part && !s.triangle[e])
                && elem[k..k + LANES].iter().all(|st| !st.eroded);
            let conn: [[u32; 4]; LANES] = std::array::from_fn(|l| s.conn[e0 + l]);
            let p = &s.parts[part as usize];
            let rho = std::array::from_fn(|l| s.rho[e0 + l]);
            let done = batch.then(|| {
                let mut b = lanes::Batch {
                    nodes: lanes::Nodes {
                        x: s.x,
                        v: s.v,
                        w: s.w,
                    },
                    conn: &conn,
                    p,
                    rho: &rho,
                    dt,
                    ips: &mut ips[k * stride..(k + LANES) * stride],
                    stride,
                    st: &mut elem[k..k + LANES],
                    out: &mut out[k..k + LANES],
                };
                lanes::batch(&mut b, wide)
            });
            if let Some(steps) = done.flatten() {
                let steps = steps.map_err(|(l, f)| (e0 + l, f))?;
                for (l, r) in steps.iter().enumerate() {
                    book(&mut pass, e0 + l, false, elem[k + l].eroded, r);
                }
                k += LANES;
                continue;
            }
        }
        let e = first + k;
        let st = &mut elem[k];
        let c = s.conn[e];
        let x: [DVec3; 4] = std::array::from_fn(|i| s.x[c[i] as usize]);
        let v: [DVec3; 4] = std::array::from_fn(|i| s.v[c[i] as usize]);
        let w: [DVec3; 4] = std::array::from_fn(|i| s.w[c[i] as usize]);
        let p = &s.parts[s.elem_part[e] as usize];
        let was = st.eroded;
        let r = shell::element_forces(
            &x,
            &v,
            &w,
            p,
            s.rho[e],
            dt,
            s.triangle[e],
            &mut ips[k * stride..(k + 1) * stride],
            st,
            &mut out[k],
        )
        .map_err(|f| (e, f))?;
        let now = st.eroded;
        book(&mut pass, e, was, now, &r);
        k += 1;
    }
    Ok(pass)
}

/// The read-only part of the state the element loop needs.
struct FeStateView<'a> {
    conn: &'a [[u32; 4]],
    x: &'a [DVec3],
    v: &'a [DVec3],
    w: &'a [DVec3],
    parts: &'a [shell::ShellProps],
    elem_part: &'a [u32],
    rho: &'a [f64],
    wave_speed: &'a [f64],
    triangle: &'a [bool],
    nip_stride: usize,
}

/// Element loop: update stresses over `dt` (the step the current velocities were integrated
/// with) and write each element's nodal forces.
pub fn element_pass(s: &mut FeState, dt: f64) -> Result<ElementPass, ElementError> {
    element_pass_with(s, dt, Kernel::Lanes)
}

/// [`element_pass`] with a chosen element kernel; both give the same bits.
pub fn element_pass_with(
    s: &mut FeState,
    dt: f64,
    kernel: Kernel,
) -> Result<ElementPass, ElementError> {
    let view = FeStateView {
        conn: &s.conn,
        x: &s.x,
        v: &s.v,
        w: &s.w,
        parts: &s.parts,
        elem_part: &s.elem_part,
        rho: &s.rho,
        wave_speed: &s.wave_speed,
        triangle: &s.triangle,
        nip_stride: s.nip_stride,
    };
    let stride = s.nip_stride;
    let merge = |a: ElementPass, b: ElementPass| ElementPass {
        internal_work: a.internal_work + b.internal_work,
        hourglass_work: a.hourglass_work + b.hourglass_work,
        min_step: if b.min_step.0 < a.min_step.0 {
            b.min_step
        } else {
            a.min_step
        },
        eroded: a.eroded + b.eroded,
    };
    let ne = s.elem.len();
    if ne <= CHUNK {
        return element_chunk(
            &view,
            kernel,
            0,
            &mut s.elem,
            &mut s.ips,
            &mut s.elem_force,
            dt,
        );
    }
    let parts: Vec<Result<ElementPass, ElementError>> = s
        .elem
        .par_chunks_mut(CHUNK)
        .zip(s.ips.par_chunks_mut(CHUNK * stride))
        .zip(s.elem_force.par_chunks_mut(CHUNK))
        .enumerate()
        .map(|(ci, ((elem, ips), out))| {
            element_chunk(&view, kernel, ci * CHUNK, elem, ips, out, dt)
        })
        .collect();
    let mut total: Option<ElementPass> = None;
    for p in parts {
        let p = p?;
        total = Some(match total {
            None => p,
            Some(t) => merge(t, p),
        });
    }
    Ok(total.expect("at least one element"))
}

/// External forces at time `t`: body loads on the physical nodal mass and point loads.
/// `dr` selects the dynamic-relaxation curves.
pub fn external_forces(s: &mut FeState, loads: &FeLoads, t: f64, dr: bool) {
    let a = loads.body_accel(t, dr);
    let body = |f: &mut [DVec3], m: &[f64]| {
        for (f, &m) in f.iter_mut().zip(m) {
            *f = a * m;
        }
    };
    let block = 4 * CHUNK;
    if s.f_ext.len() <= block {
        body(&mut s.f_ext, &s.physical_mass);
    } else {
        s.f_ext
            .par_chunks_mut(block)
            .zip(s.physical_mass.par_chunks(block))
            .for_each(|(f, m)| body(f, m));
    }
    s.m_ext.fill(DVec3::ZERO);
    for &(node, is_m, axis, curve, sf) in &loads.point {
        let active = if dr {
            loads.curves.iter().any(|c| c.id == curve && c.sidr >= 1) || curve == 0
        } else {
            true
        };
        if !active {
            continue;
        }
        let v = sf * super::loads::curve_value(&loads.curves, curve, t);
        if is_m {
            s.m_ext[node][axis] += v;
        } else {
            s.f_ext[node][axis] += v;
        }
    }
}

/// Settings of one nodal update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeUpdate {
    /// Step the current velocities were integrated with (0 at the start), s.
    pub dt_old: f64,
    /// Step to the next position, s.
    pub dt_new: f64,
    /// Mass-proportional damping D in 1/s and per-DOF scales.
    pub damping: Option<(f64, [f64; 6])>,
    /// Velocity scale applied after the update (dynamic relaxation factor; 1 otherwise).
    pub velocity_scale: f64,
    /// Start this update from rest (kinetic-energy damping reset, end of relaxation). The
    /// velocities are zeroed here, after the element pass has turned them into the strain
    /// increment of the step they moved the nodes over, so geometry and stress stay consistent.
    pub from_rest: bool,
}

/// Energy sums of one nodal update.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NodePass {
    /// Kinetic energy at the whole step (mean of the two half-step velocities) in J.
    pub kinetic: f64,
    /// External work increment (trapezoidal) in J.
    pub external_work: f64,
    /// Energy taken out by damping in J.
    pub damping_work: f64,
    /// First node whose motion went non-finite.
    pub bad_node: Option<usize>,
}

/// Gather and leapfrog update of one chunk of nodes (see [`node_lanes::update_chunk`]).
fn node_chunk(
    u: &NodeUpdate,
    ro: &node_lanes::NodeInputs,
    c: &mut node_lanes::NodeChunk,
) -> NodePass {
    // From rest the first half step is dt/2 (the central-difference start v(1/2) = v(0) +
    // dt/2 a(0), Belytschko, Liu & Moran, *Nonlinear Finite Elements*, §6.2.1), so that the
    // velocity at the whole step is zero. A full dt_avg here, as before, left the whole-step
    // velocity at dt a / 2, and kinetic-energy damping resetting every other cycle near the
    // static state then amplified every mode with 1 < omega dt < sqrt(2) (per two cycles
    // x -> ((1 - h^2)^2 - h^2) x, h = omega dt): the cantilever strip blew up at t = 0.138 s.
    // With dt/2 the two-cycle factor is h^4/2 - 2 h^2 + 1, bounded by 1 up to omega dt = 2 like
    // the undamped scheme.
    let dt_avg = if u.from_rest {
        0.5 * u.dt_new
    } else {
        0.5 * (u.dt_old + u.dt_new)
    };
    node_lanes::update_chunk(u, dt_avg, ro, c)
}

/// Gather of the element nodal forces into the nodal internal forces and moments f_int, m_int
/// (per node in element order, so the sums do not depend on the thread count), then the
/// leapfrog update of all nodes: v(n+1/2) = v(n-1/2) + (dt_old + dt_new)/2 a(n),
/// x(n+1) = x(n) + dt_new v(n+1/2) (LS-DYNA Theory Manual), with damping and constraints.
/// Reads the external forces of this cycle.
pub fn update_nodes(s: &mut FeState, u: &NodeUpdate) -> NodePass {
    let ro = node_lanes::NodeInputs {
        mass: &s.mass,
        inertia: &s.inertia,
        f_ext: &s.f_ext,
        m_ext: &s.m_ext,
        fixed: &s.fixed,
        incidence_start: &s.incidence_start,
        incidence: &s.incidence,
        elem_force: &s.elem_force,
    };
    let n = s.x.len();
    let block = 4 * CHUNK;
    if n <= block {
        let mut c = node_lanes::NodeChunk {
            first: 0,
            x: &mut s.x,
            v: &mut s.v,
            w: &mut s.w,
            f_int: &mut s.f_int,
            m_int: &mut s.m_int,
        };
        return node_chunk(u, &ro, &mut c);
    }
    let parts: Vec<NodePass> =
        s.x.par_chunks_mut(block)
            .zip(s.v.par_chunks_mut(block))
            .zip(s.w.par_chunks_mut(block))
            .zip(s.f_int.par_chunks_mut(block))
            .zip(s.m_int.par_chunks_mut(block))
            .enumerate()
            .map(|(ci, ((((x, v), w), f_int), m_int))| {
                let mut c = node_lanes::NodeChunk {
                    first: ci * block,
                    x,
                    v,
                    w,
                    f_int,
                    m_int,
                };
                node_chunk(u, &ro, &mut c)
            })
            .collect();
    parts
        .into_iter()
        .fold(NodePass::default(), |a, b| NodePass {
            kinetic: a.kinetic + b.kinetic,
            external_work: a.external_work + b.external_work,
            damping_work: a.damping_work + b.damping_work,
            bad_node: a.bad_node.or(b.bad_node),
        })
}

/// Out-of-balance force ratio |f_ext - f_int| / |f_ext| over the free translational DOFs (the
/// residual-force convergence measure of dynamic relaxation, Underwood, "Dynamic relaxation", in
/// *Computational Methods for Transient Analysis*, 1983). Summed in node order. When there is no
/// external force the internal force norm is the scale; 0 when both vanish.
pub fn residual_ratio(s: &FeState) -> f64 {
    let (mut r2, mut f2, mut i2) = (0.0, 0.0, 0.0);
    for i in 0..s.x.len() {
        let (fe, fi) = (s.f_ext[i], s.f_int[i]);
        for c in 0..3 {
            if s.fixed[i] & (1 << c) == 0 {
                r2 += (fe[c] - fi[c]) * (fe[c] - fi[c]);
                f2 += fe[c] * fe[c];
                i2 += fi[c] * fi[c];
            }
        }
    }
    let scale = if f2 > 0.0 { f2 } else { i2 };
    if scale > 0.0 {
        (r2 / scale).sqrt()
    } else {
        0.0
    }
}

/// Zero all velocities (kinetic-energy damping reset); returns the kinetic energy removed in J.
pub fn zero_velocities(s: &mut FeState) -> f64 {
    let mut ke = 0.0;
    for i in 0..s.v.len() {
        ke += 0.5 * (s.mass[i] * s.v[i].length_squared() + s.inertia[i] * s.w[i].length_squared());
    }
    s.v.fill(DVec3::ZERO);
    s.w.fill(DVec3::ZERO);
    ke
}
