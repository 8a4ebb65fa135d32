//! Central-difference (leapfrog) integration with a variable step (LS-DYNA Theory Manual, time
//! integration: v(n+1/2) = v(n-1/2) + (dt_old + dt_new) / 2 a(n)), and the
//! per-cycle kernels the ECS systems run: the element loop, the nodal gather, external loads and
//! the nodal update.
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
            let nodes = lanes::Nodes {
                x: s.x,
                v: s.v,
                w: s.w,
            };
            let done = batch.then(|| {
                lanes::batch(
                    &nodes,
                    &conn,
                    p,
                    &rho,
                    dt,
                    &mut ips[k * stride..(k + LANES) * stride],
                    stride,
                    &mut elem[k..k + LANES],
                    &mut out[k..k + LANES],
                )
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

/// Gather element nodal forces into nodal internal forces and moments (fixed order per node).
pub fn gather(s: &mut FeState) {
    let (start, inc, ef) = (&s.incidence_start, &s.incidence, &s.elem_force);
    let node = |i: usize, f: &mut DVec3, m: &mut DVec3| {
        let mut a = DVec3::ZERO;
        let mut b = DVec3::ZERO;
        for &slot in &inc[start[i] as usize..start[i + 1] as usize] {
            let (e, k) = ((slot / 4) as usize, (slot % 4) as usize);
            a += ef[e][k];
            b += ef[e][4 + k];
        }
        *f = a;
        *m = b;
    };
    if s.f_int.len() <= 4 * CHUNK {
        for (i, (f, m)) in s.f_int.iter_mut().zip(s.m_int.iter_mut()).enumerate() {
            node(i, f, m);
        }
    } else {
        s.f_int
            .par_chunks_mut(4 * CHUNK)
            .zip(s.m_int.par_chunks_mut(4 * CHUNK))
            .enumerate()
            .for_each(|(ci, (fs, ms))| {
                for (k, (f, m)) in fs.iter_mut().zip(ms.iter_mut()).enumerate() {
                    node(ci * 4 * CHUNK + k, f, m);
                }
            });
    }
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

fn node_chunk(
    first: usize,
    u: &NodeUpdate,
    x: &mut [DVec3],
    v: &mut [DVec3],
    w: &mut [DVec3],
    ro: &NodeRo,
) -> NodePass {
    let mut p = NodePass::default();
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
    // Four nodes at a time through the lane kernel; the per-node terms are added in node order,
    // as the scalar loop did, so the sums do not depend on the blocking.
    let n = x.len();
    let mut k = 0;
    while k < n {
        let cnt = node_lanes::LANES.min(n - k);
        let i = first + k;
        let pad = |a: &[f64], p: f64| -> [f64; node_lanes::LANES] {
            std::array::from_fn(|l| if l < cnt { a[i + l] } else { p })
        };
        let b = node_lanes::NodeBlock {
            mass: pad(ro.mass, 1.0),
            inertia: pad(ro.inertia, 1.0),
            f_int: node_lanes::load(ro.f_int, i, cnt, 0.0),
            m_int: node_lanes::load(ro.m_int, i, cnt, 0.0),
            f_ext: node_lanes::load(ro.f_ext, i, cnt, 0.0),
            m_ext: node_lanes::load(ro.m_ext, i, cnt, 0.0),
            fixed: std::array::from_fn(|l| if l < cnt { ro.fixed[i + l] } else { 0 }),
        };
        let r = node_lanes::update(
            u,
            dt_avg,
            &b,
            &node_lanes::load(x, k, cnt, 0.0),
            &node_lanes::load(v, k, cnt, 0.0),
            &node_lanes::load(w, k, cnt, 0.0),
        );
        node_lanes::store(x, k, cnt, &r.x);
        node_lanes::store(v, k, cnt, &r.v);
        node_lanes::store(w, k, cnt, &r.w);
        for l in 0..cnt {
            if u.from_rest {
                p.damping_work += r.rest_work[l];
            }
            p.external_work += r.external_work[l];
            p.kinetic += r.kinetic[l];
            if u.damping.is_some() {
                p.damping_work += r.damping_work[l];
            }
            if u.velocity_scale != 1.0 {
                p.damping_work += r.scale_work[l];
            }
            if p.bad_node.is_none() && !r.finite[l] {
                p.bad_node = Some(i + l);
            }
        }
        k += cnt;
    }
    p
}

struct NodeRo<'a> {
    mass: &'a [f64],
    inertia: &'a [f64],
    f_int: &'a [DVec3],
    m_int: &'a [DVec3],
    f_ext: &'a [DVec3],
    m_ext: &'a [DVec3],
    fixed: &'a [u8],
}

/// Leapfrog update of all nodes: v(n+1/2) = v(n-1/2) + (dt_old + dt_new)/2 a(n),
/// x(n+1) = x(n) + dt_new v(n+1/2) (LS-DYNA Theory Manual), with damping and constraints.
pub fn update_nodes(s: &mut FeState, u: &NodeUpdate) -> NodePass {
    let ro = NodeRo {
        mass: &s.mass,
        inertia: &s.inertia,
        f_int: &s.f_int,
        m_int: &s.m_int,
        f_ext: &s.f_ext,
        m_ext: &s.m_ext,
        fixed: &s.fixed,
    };
    let n = s.x.len();
    let block = 4 * CHUNK;
    if n <= block {
        return node_chunk(0, u, &mut s.x, &mut s.v, &mut s.w, &ro);
    }
    let parts: Vec<NodePass> =
        s.x.par_chunks_mut(block)
            .zip(s.v.par_chunks_mut(block))
            .zip(s.w.par_chunks_mut(block))
            .enumerate()
            .map(|(ci, ((x, v), w))| node_chunk(ci * block, u, x, v, w, &ro))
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
