//! The Belytschko-Tsay element cycle of [`super::shell::element_forces`] for four elements at
//! once, laid out lane-wise (structure of arrays over the four elements) end to end: [`batch`]
//! gathers the nodal positions and velocities of four elements straight into lanes, and the
//! geometry, kinematics, material update, resultants, hourglass, drilling and rotation
//! arithmetic runs on [`F64x4`] values, four elements per instruction: one 256-bit AVX
//! register per value where the CPU has AVX2 (chosen at run time), an array and a loop
//! otherwise.
//!
//! The formulas are those of `shell.rs` (Belytschko, Lin & Tsay,
//! CMAME 42 (1984)), evaluated in the same order with the same operations. No operation here
//! is a fused multiply-add and IEEE square root and division are correctly rounded, so every
//! lane is bit-identical to the scalar kernel (tested in `tests/fe/patch.rs` on four elements
//! with both builds and in `tests/fe/lane_pass.rs` on a whole mesh), the plastic return map
//! included (lane-wise under masks). Four elements go through here only when they are all
//! quads, not eroded and of one part; the caller falls back to the scalar kernel otherwise and
//! whenever the geometry of one of them is collapsed.

#![allow(
    clippy::needless_range_loop,
    reason = "node and lane indices address several arrays at once, as in the formulas"
)]

use super::f64x4::{F64x4, Mask, Portable};
use super::hourglass::H;
use super::material::{IpState, Material};
use super::model::HourglassForm;
use super::shell::{ElementFailure, ElementState, ElementStep, ShellProps};
use glam::DVec3;

/// Elements per batch.
pub const LANES: usize = 4;

/// Three lane values: one 3-vector per element.
#[derive(Clone, Copy)]
struct V<F> {
    x: F,
    y: F,
    z: F,
}

impl<F: F64x4> V<F> {
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        V {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        V {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    /// glam `dot`: (x x') + (y y') + (z z').
    #[inline(always)]
    fn dot(self, o: Self) -> F {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// glam `cross`.
    #[inline(always)]
    fn cross(self, o: Self) -> Self {
        V {
            x: self.y * o.z - o.y * self.z,
            y: self.z * o.x - o.z * self.x,
            z: self.x * o.y - o.x * self.y,
        }
    }
    /// s * v, component-wise as glam's `f64 * DVec3`.
    #[inline(always)]
    fn scale(self, s: F) -> Self {
        V {
            x: s * self.x,
            y: s * self.y,
            z: s * self.z,
        }
    }
    /// v / s, component-wise as glam's `DVec3 / f64`.
    #[inline(always)]
    fn div(self, s: F) -> Self {
        V {
            x: self.x / s,
            y: self.y / s,
            z: self.z / s,
        }
    }
}

/// Co-rotational frame, local coordinates, B operators and characteristic length of four
/// elements (Belytschko, Lin & Tsay 1984; LS-DYNA time step control).
struct Geometry<F> {
    r: [V<F>; 3],
    x: [F; 4],
    y: [F; 4],
    z: [F; 4],
    area: F,
    b1: [F; 4],
    b2: [F; 4],
    length: F,
}

/// Frames and B operators of the four quads with nodes `p[node]` in lane layout, as
/// [`super::shell::local_geometry`] and [`super::shell::characteristic_length`] compute them;
/// `None` when any of them is collapsed or inverted.
#[inline(always)]
fn geometry<F: F64x4>(p: &[V<F>; 4], isdo: i32) -> Option<Geometry<F>> {
    let n = p[2].sub(p[0]).cross(p[3].sub(p[1]));
    let nl = n.dot(n).sqrt();
    let e3 = n.div(nl);
    let r21 = p[1].sub(p[0]);
    let e1 = r21.sub(e3.scale(r21.dot(e3)));
    let l1 = e1.dot(e1).sqrt();
    let e1 = e1.div(l1);
    let e2 = e3.cross(e1);
    let c = p[0].add(p[1]).add(p[2]).add(p[3]).scale(F::splat(0.25));
    let zero = F::splat(0.0);
    let (mut lx, mut ly, mut lz) = ([zero; 4], [zero; 4], [zero; 4]);
    for i in 0..4 {
        let d = p[i].sub(c);
        (lx[i], ly[i], lz[i]) = (e1.dot(d), e2.dot(d), e3.dot(d));
    }
    let area =
        F::splat(0.5) * ((lx[2] - lx[0]) * (ly[3] - ly[1]) + (lx[1] - lx[3]) * (ly[2] - ly[0]));
    if !(nl.gt(zero) & l1.gt(zero) & area.gt(zero)).all() {
        return None;
    }
    let s = F::splat(0.5) / area;
    let b1 = [
        s * (ly[1] - ly[3]),
        s * (ly[2] - ly[0]),
        s * (ly[3] - ly[1]),
        s * (ly[0] - ly[2]),
    ];
    let b2 = [
        s * (lx[3] - lx[1]),
        s * (lx[0] - lx[2]),
        s * (lx[1] - lx[3]),
        s * (lx[2] - lx[0]),
    ];
    // L_s = A / max(side) (ISDO 0) or A / max(diagonal) (ISDO 1), quads (LS-DYNA Theory
    // Manual). Squared lengths are never NaN here (the checks above reject NaN coordinates).
    let l2 = if isdo == 1 {
        let d1 = p[2].sub(p[0]);
        let d2 = p[3].sub(p[1]);
        d1.dot(d1).max(d2.dot(d2))
    } else {
        let mut m = zero;
        for i in 0..4 {
            let e = p[(i + 1) % 4].sub(p[i]);
            m = m.max(e.dot(e));
        }
        m
    };
    // The scalar kernel's 1.0 * A is A exactly.
    let length = area / l2.sqrt();
    Some(Geometry {
        r: [e1, e2, e3],
        x: lx,
        y: ly,
        z: lz,
        area,
        b1,
        b2,
        length,
    })
}

/// Mean over the four nodes, 0.25 (a0 + a1 + a2 + a3).
#[inline(always)]
fn mean<F: F64x4>(a: &[F; 4]) -> F {
    F::splat(0.25) * (a[0] + a[1] + a[2] + a[3])
}

/// Local nodal vectors `a[c][node]` back to global, e1 a_x + e2 a_y + e3 a_z (glam order).
#[inline(always)]
fn back<F: F64x4>(r: &[V<F>; 3], a: &[[F; 4]; 3]) -> [V<F>; 4] {
    let [e1, e2, e3] = r;
    let zero = F::splat(0.0);
    let mut out = [V {
        x: zero,
        y: zero,
        z: zero,
    }; 4];
    for (i, o) in out.iter_mut().enumerate() {
        let (fx, fy, fz) = (a[0][i], a[1][i], a[2][i]);
        *o = V {
            x: e1.x * fx + e2.x * fy + e3.x * fz,
            y: e1.y * fx + e2.y * fy + e3.y * fz,
            z: e1.z * fx + e2.z * fy + e3.z * fz,
        };
    }
    out
}

/// Dot product of a B (or gamma) row with a nodal row, summed in node order.
#[inline(always)]
fn row<F: F64x4>(b: &[F; 4], a: &[F; 4]) -> F {
    b[0] * a[0] + b[1] * a[1] + b[2] * a[2] + b[3] * a[3]
}

/// The lanes of each value.
#[inline(always)]
fn lanes_of<F: F64x4, const N: usize>(a: &[F; N]) -> [[f64; LANES]; N] {
    let mut out = [[0.0; LANES]; N];
    for i in 0..N {
        out[i] = a[i].to_array();
    }
    out
}

/// The nodal arrays a batch reads (positions, velocities, angular velocities), indexed by the
/// element connectivity.
pub struct Nodes<'a> {
    /// Positions in m.
    pub x: &'a [DVec3],
    /// Velocities in m/s.
    pub v: &'a [DVec3],
    /// Angular velocities in rad/s.
    pub w: &'a [DVec3],
}

/// Gathers vector `i` of the four elements' nodes straight into lane layout.
#[inline(always)]
fn gather<F: F64x4>(a: &[DVec3], conn: &[[u32; 4]; LANES]) -> [V<F>; 4] {
    let zero = F::splat(0.0);
    let mut p = [V {
        x: zero,
        y: zero,
        z: zero,
    }; 4];
    for i in 0..4 {
        let (mut x, mut y, mut z) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for l in 0..LANES {
            let n = a[conn[l][i] as usize];
            (x[l], y[l], z[l]) = (n.x, n.y, n.z);
        }
        p[i] = V {
            x: F::new(x),
            y: F::new(y),
            z: F::new(z),
        };
    }
    p
}

/// What [`batch`] returns: `None` when the geometry of one of the four elements is collapsed
/// or inverted (nothing is written then, so the caller can fall back to the scalar kernel);
/// else each element's step, or on a non-finite force the lane index with the failure.
pub type BatchResult = Option<Result<[ElementStep; LANES], (usize, ElementFailure)>>;

/// One batch of four elements of one part: what [`batch`] reads and the per-element state it
/// updates.
pub struct Batch<'a> {
    /// The nodal arrays.
    pub nodes: Nodes<'a>,
    /// The four elements' nodes (indices into `nodes`).
    pub conn: &'a [[u32; 4]; LANES],
    /// Their part's section and material.
    pub p: &'a ShellProps,
    /// Their densities in kg/m^3.
    pub rho: &'a [f64; LANES],
    /// The step the current velocities were integrated with, in s.
    pub dt: f64,
    /// Their integration points, `stride` per element.
    pub ips: &'a mut [IpState],
    /// Integration points per element in `ips`.
    pub stride: usize,
    /// Their hourglass, drilling and erosion states, one per element.
    pub st: &'a mut [ElementState],
    /// Their nodal forces (slots 0..4) and moments (4..8), one entry per element.
    pub out: &'a mut [[DVec3; 8]],
}

/// The whole cycle of the four elements of `b`: gather of their nodal positions and
/// velocities, geometry, the lane-wise [`super::shell::element_forces`] (material update
/// included). `wide` picks the AVX2 build and must hold only where [`crate::cpu::has_avx2`]
/// does (read it once before a loop); both builds give the same bits.
#[inline]
pub fn batch(b: &mut Batch, wide: bool) -> BatchResult {
    #[cfg(target_arch = "x86_64")]
    {
        // The benches count this function's instructions by its name.
        #[target_feature(enable = "avx2")]
        fn avx2_build(b: &mut Batch) -> BatchResult {
            batch_lanes::<super::f64x4::Avx>(b)
        }
        if wide {
            // SAFETY: `wide` holds only where AVX2 was detected (see above).
            return unsafe { avx2_build(b) };
        }
    }
    let _ = wide;
    batch_lanes::<Portable>(b)
}

#[inline(always)]
fn batch_lanes<F: F64x4>(b: &mut Batch) -> BatchResult {
    // v and w sliced to the length of x, so that the bounds check of a node index on x
    // covers the other two.
    let nodes = &b.nodes;
    let nn = nodes.x.len();
    let (xs, vs, ws) = (nodes.x, &nodes.v[..nn], &nodes.w[..nn]);
    let g = geometry::<F>(&gather(xs, b.conn), b.p.isdo)?;
    let (vel, omega) = (gather(vs, b.conn), gather(ws, b.conn));
    Some(forces(
        &g,
        &vel,
        &omega,
        b.p,
        F::new(*b.rho),
        b.dt,
        b.ips,
        b.stride,
        b.st,
        b.out,
    ))
}

#[inline(always)]
#[allow(clippy::too_many_arguments, reason = "the fields of a Batch, split")]
fn forces<F: F64x4>(
    g: &Geometry<F>,
    vel: &[V<F>; 4],
    omega: &[V<F>; 4],
    p: &ShellProps,
    rho: F,
    dt: f64,
    ips: &mut [IpState],
    stride: usize,
    st: &mut [ElementState],
    out: &mut [[DVec3; 8]],
) -> Result<[ElementStep; LANES], (usize, ElementFailure)> {
    let s = F::splat;
    // Local velocities v[c][node] and angular velocities (co-rotational frame).
    let zero = s(0.0);
    let mut v: [[F; 4]; 3] = [[zero; 4]; 3];
    let mut w: [[F; 4]; 3] = [[zero; 4]; 3];
    for c in 0..3 {
        for i in 0..4 {
            v[c][i] = g.r[c].dot(vel[i]);
            w[c][i] = g.r[c].dot(omega[i]);
        }
    }
    let warp = p.bwc;
    if warp {
        // warping::project_velocities
        let a = row(&g.b1, &v[2]);
        let b = row(&g.b2, &v[2]);
        for i in 0..4 {
            v[0][i] = v[0][i] + g.z[i] * a;
            v[1][i] = v[1][i] + g.z[i] * b;
        }
    }
    // shell::strain_rates
    let membrane = [
        row(&g.b1, &v[0]),
        row(&g.b2, &v[1]),
        row(&g.b2, &v[0]) + row(&g.b1, &v[1]),
    ];
    let curvature = [
        row(&g.b1, &w[1]),
        -row(&g.b2, &w[0]),
        row(&g.b2, &w[1]) - row(&g.b1, &w[0]),
    ];
    let shear = [
        row(&g.b2, &v[2]) - mean(&w[0]),
        row(&g.b1, &v[2]) + mean(&w[1]),
    ];
    // Integration points: the material update lane-wise (see `integrate_thickness`).
    let t = integrate_thickness(ips, stride, p, &membrane, &curvature, &shear, dt);
    let (n, mm, q, power) = (t.n, t.m, t.q, t.power);
    let mut active = [true; LANES];
    for l in 0..LANES {
        if t.alive[l] == 0 {
            st[l].eroded = true;
            active[l] = false;
        }
    }
    // Lanes of elements that eroded in this step keep the resultant forces and their states.
    let on = F::Mask::from_bools(active);
    // As arrays: no bounds checks per lane below.
    let st: &mut [ElementState; LANES] = (&mut st[..LANES]).try_into().expect("four elements");
    let out: &mut [[DVec3; 8]; LANES] = (&mut out[..LANES]).try_into().expect("four elements");
    // shell::resultant_forces
    let a = g.area;
    let mut f: [[F; 4]; 3] = [[zero; 4]; 3];
    let mut m: [[F; 4]; 3] = [[zero; 4]; 3];
    for i in 0..4 {
        let (b1, b2) = (g.b1[i], g.b2[i]);
        f[0][i] = a * (b1 * n[0] + b2 * n[2]);
        f[1][i] = a * (b2 * n[1] + b1 * n[2]);
        f[2][i] = a * (b1 * q[1] + b2 * q[0]);
        m[0][i] = a * (-b2 * mm[1] - b1 * mm[2] - s(0.25) * q[0]);
        m[1][i] = a * (b1 * mm[0] + b2 * mm[2] + s(0.25) * q[1]);
    }
    let mut hg_work = s(0.0);
    if p.hourglass.qm > 0.0 {
        // hourglass::gamma and hourglass::add_forces (LS-DYNA Theory Manual, BT hourglass).
        let hx = s(H[0]) * g.x[0] + s(H[1]) * g.x[1] + s(H[2]) * g.x[2] + s(H[3]) * g.x[3];
        let hy = s(H[0]) * g.y[0] + s(H[1]) * g.y[1] + s(H[2]) * g.y[2] + s(H[3]) * g.y[3];
        let mut gamma: [F; 4] = [zero; 4];
        for i in 0..4 {
            gamma[i] = s(0.25) * (s(H[i]) - hx * g.b1[i] - hy * g.b2[i]);
        }
        let (b1, b2) = (&g.b1, &g.b2);
        let bb = (b1[0] * b1[0] + b2[0] * b2[0])
            + (b1[1] * b1[1] + b2[1] * b2[1])
            + (b1[2] * b1[2] + b2[2] * b2[2])
            + (b1[3] * b1[3] + b2[3] * b2[3]);
        let qdot = [
            row(&gamma, &v[0]),
            row(&gamma, &v[1]),
            row(&gamma, &v[2]),
            row(&gamma, &w[0]),
            row(&gamma, &w[1]),
        ];
        let t = p.thickness;
        let km = s(p.e * t) * a / s(8.0) * bb;
        let kw = s(p.shrf * p.g * t * t * t / 12.0) * bb;
        let kr = s(p.e * t * t * t) * a / s(192.0) * bb;
        let k = [km, km, kw, kr, kr];
        let mut qh: [F; 5] = [zero; 5];
        for i in 0..5 {
            qh[i] = F::new([st[0].hg[i], st[1].hg[i], st[2].hg[i], st[3].hg[i]]);
        }
        match p.hourglass.form {
            HourglassForm::Stiffness => {
                for i in 0..5 {
                    let old = qh[i];
                    let new = old + s(dt * p.hourglass.qm) * k[i] * qdot[i];
                    let work = hg_work + s(dt * 0.5) * (old + new) * qdot[i];
                    qh[i] = F::select(on, new, old);
                    hg_work = F::select(on, work, hg_work);
                }
            }
            HourglassForm::Viscous => {
                let mass = rho * s(t) * a / s(4.0);
                // mass::rotary_inertia with alpha = 1/9.
                let inertia = mass * (s(1.0 / 9.0) * a + s(t * t / 12.0));
                let mmv = [mass, mass, mass, inertia, inertia];
                for i in 0..5 {
                    let new = s(2.0 * p.hourglass.qm) * (k[i] * mmv[i]).sqrt() * qdot[i];
                    let work = hg_work + s(dt) * new * qdot[i];
                    qh[i] = F::select(on, new, qh[i]);
                    hg_work = F::select(on, work, hg_work);
                }
            }
        }
        for nd in 0..4 {
            // Forces from q[0..3], moments from q[3..5].
            let gm = gamma[nd];
            for c in 0..3 {
                f[c][nd] = F::select(on, f[c][nd] + gm * qh[c], f[c][nd]);
            }
            for c in 0..2 {
                m[c][nd] = F::select(on, m[c][nd] + gm * qh[3 + c], m[c][nd]);
            }
        }
        let qh = lanes_of(&qh);
        for (l, e) in st.iter_mut().enumerate() {
            for i in 0..5 {
                e.hg[i] = qh[i][l];
            }
        }
    }
    if p.drill > 0.0 {
        // Drilling penalty of shell::element_forces (see shell::DRILL_STIFFNESS).
        let (b1, b2) = (&g.b1, &g.b2);
        let spin = s(0.5)
            * ((b1[0] * v[1][0] - b2[0] * v[0][0])
                + (b1[1] * v[1][1] - b2[1] * v[0][1])
                + (b1[2] * v[1][2] - b2[2] * v[0][2])
                + (b1[3] * v[1][3] - b2[3] * v[0][3]));
        let kd = s(p.drill * p.e * p.thickness) * a;
        let mut dr: [F; 4] = [zero; 4];
        for i in 0..4 {
            dr[i] = F::new([
                st[0].drill[i],
                st[1].drill[i],
                st[2].drill[i],
                st[3].drill[i],
            ]);
        }
        let mut sum = s(0.0);
        for i in 0..4 {
            let rate = w[2][i] - spin;
            let old = dr[i];
            let new = old + s(dt) * kd * rate;
            let work = hg_work + s(dt * 0.5) * (old + new) * rate;
            dr[i] = F::select(on, new, old);
            hg_work = F::select(on, work, hg_work);
            m[2][i] = F::select(on, m[2][i] + new, m[2][i]);
            sum = F::select(on, sum + new, sum);
        }
        for j in 0..4 {
            f[0][j] = F::select(on, f[0][j] + s(0.5) * g.b2[j] * sum, f[0][j]);
            f[1][j] = F::select(on, f[1][j] - s(0.5) * g.b1[j] * sum, f[1][j]);
        }
        let dr = lanes_of(&dr);
        for (l, e) in st.iter_mut().enumerate() {
            for i in 0..4 {
                e.drill[i] = dr[i][l];
            }
        }
    }
    if warp {
        // warping::project_forces
        let sx = row(&g.z, &f[0]);
        let sy = row(&g.z, &f[1]);
        for j in 0..4 {
            f[2][j] = f[2][j] + (g.b1[j] * sx + g.b2[j] * sy);
        }
    }
    // Back to global: e1 f_x + e2 f_y + e3 f_z (glam order), lane-wise, then stored per
    // element (forces at 0..4, moments at 4..8).
    let gf = back(&g.r, &f);
    let gm = back(&g.r, &m);
    let work = s(dt) * a * power;
    let mut finite = work.is_finite();
    for i in 0..4 {
        for u in [gf[i], gm[i]] {
            finite = finite & u.x.is_finite() & u.y.is_finite() & u.z.is_finite();
        }
    }
    let finite = finite.to_bools();
    let (work, hg_work, length) = (work.to_array(), hg_work.to_array(), g.length.to_array());
    for (k, u) in gf.iter().chain(gm.iter()).enumerate() {
        let (x, y, z) = (u.x.to_array(), u.y.to_array(), u.z.to_array());
        for l in 0..LANES {
            out[l][k] = DVec3::new(x[l], y[l], z[l]);
        }
    }
    let mut steps = [ElementStep::default(); LANES];
    for l in 0..LANES {
        steps[l] = ElementStep {
            internal_work: work[l],
            hourglass_work: hg_work[l],
            length: length[l],
        };
        if !finite[l] {
            return Err((l, ElementFailure::NonFinite));
        }
    }
    Ok(steps)
}

/// Lane-wise [`super::shell::ThicknessResultants`]: one entry per element.
struct Resultants<F> {
    n: [F; 3],
    m: [F; 3],
    q: [F; 2],
    power: F,
    alive: [usize; LANES],
}

/// [`super::shell::integrate_thickness`] for four elements at once: stress update at the NIP
/// Gauss points and resultants N = sum w sigma, M = sum w z sigma, Q = sum w tau (Hallquist,
/// LS-DYNA Theory Manual, BT shell), with the same operations in the same order per lane.
///
/// The material update runs lane-wise: the elastic law, and the plastic-kinematic law's elastic
/// trial, yield check (the relative stress in the (s, d, xy) basis of Simo & Hughes section
/// 3.4, its equivalent, the Cowper-Symonds-scaled radius at zero plastic increment) and, for
/// the lanes outside the surface, the return map under masks
/// ([`super::material::PlasticKinematic::return_map_lanes`]), so every lane stays
/// bit-identical to the scalar kernel.
#[inline(always)]
fn integrate_thickness<F: F64x4>(
    ips: &mut [IpState],
    stride: usize,
    p: &ShellProps,
    membrane: &[F; 3],
    curvature: &[F; 3],
    shear: &[F; 2],
    dt: f64,
) -> Resultants<F> {
    let s = F::splat;
    let zero = s(0.0);
    let mut t = Resultants {
        n: [zero; 3],
        m: [zero; 3],
        q: [zero; 2],
        power: zero,
        alive: [0; LANES],
    };
    let kg = p.shrf * p.g * dt;
    // The points of each lane's element as a slice of `stride`: one bounds check per batch
    // (k < stride), none per lane.
    let (i0, r) = ips.split_at_mut(stride);
    let (i1, r) = r.split_at_mut(stride);
    let (i2, r) = r.split_at_mut(stride);
    let lane: [&mut [IpState]; LANES] = [i0, i1, i2, &mut r[..stride]];
    for k in 0..p.nip.min(stride) {
        let z = p.z[k];
        let wt = p.w[k];
        let mut d: [F; 3] = [zero; 3];
        for c in 0..3 {
            d[c] = membrane[c] + s(z) * curvature[c];
        }
        let ip: [&IpState; LANES] = [&lane[0][k], &lane[1][k], &lane[2][k], &lane[3][k]];
        let mut old: [F; 5] = [zero; 5];
        for c in 0..5 {
            old[c] = F::new([
                ip[0].sigma[c],
                ip[1].sigma[c],
                ip[2].sigma[c],
                ip[3].sigma[c],
            ]);
        }
        let was_failed = [ip[0].failed, ip[1].failed, ip[2].failed, ip[3].failed];
        // In-plane stress after the material update and whether the point failed in it.
        let mut s3: [F; 3];
        let mut failed = was_failed;
        match &p.material {
            Material::Elastic(m) => {
                let ds = plane_stress_increment(m.e, m.pr, &d, dt);
                s3 = [old[0] + ds[0], old[1] + ds[1], old[2] + ds[2]];
            }
            Material::PlasticKinematic(m) => {
                let ds = plane_stress_increment(m.e, m.pr, &d, dt);
                s3 = [old[0] + ds[0], old[1] + ds[1], old[2] + ds[2]];
                let mut alpha: [F; 3] = [zero; 3];
                for c in 0..3 {
                    alpha[c] = F::new([
                        ip[0].alpha[c],
                        ip[1].alpha[c],
                        ip[2].alpha[c],
                        ip[3].alpha[c],
                    ]);
                }
                let eps_p = F::new([ip[0].eps_p, ip[1].eps_p, ip[2].eps_p, ip[3].eps_p]);
                let sm = s3[0] - alpha[0] + s3[1] - alpha[1];
                let dd = s3[0] - alpha[0] - (s3[1] - alpha[1]);
                let tt = s3[2] - alpha[2];
                let eq = (s(0.25) * sm * sm + s(0.75) * dd * dd + s(3.0) * tt * tt).sqrt();
                let hi = m.beta * m.hardening_modulus();
                // The rate factor at zero plastic increment: 1 for VP = 1 (no plastic rate yet)
                // and without a step; for VP = 0 the Cowper-Symonds factor of the total rate.
                let r0 = if m.vp == 1.0 || dt <= 0.0 {
                    s(1.0)
                } else {
                    let d = lanes_of(&d);
                    let mut r = [0.0; LANES];
                    for l in 0..LANES {
                        let (a, b, c) = (d[0][l], d[1][l], d[2][l]);
                        r[l] = m.rate_factor((a * a + b * b + 0.5 * c * c).sqrt());
                    }
                    F::new(r)
                };
                let radius = r0 * (s(m.sigy) + s(hi) * (eps_p + s(0.0)));
                // Outside the yield surface (or not a number, as in the scalar test): the
                // return map, lane-wise under the mask.
                let on = !F::Mask::from_bools(was_failed) & !eq.le(radius);
                if on.any() {
                    let bools = on.to_bools();
                    let r = m.return_map_lanes(
                        bools,
                        &lanes_of(&s3),
                        &lanes_of(&alpha),
                        &eps_p.to_array(),
                        &lanes_of(&d),
                        dt,
                    );
                    for l in 0..LANES {
                        if bools[l] {
                            let ip = &mut lane[l][k];
                            ip.alpha = [r.alpha[0][l], r.alpha[1][l], r.alpha[2][l]];
                            ip.eps_p = r.eps_p[l];
                            ip.failed = r.failed[l];
                            failed[l] = r.failed[l];
                        }
                    }
                    for c in 0..3 {
                        s3[c] = F::select(on, F::new(r.sigma[c]), s3[c]);
                    }
                }
            }
        }
        let mut live = [false; LANES];
        for l in 0..LANES {
            live[l] = !(was_failed[l] || failed[l]);
        }
        // The stresses of live points, +0 at failed ones.
        let keep = F::Mask::from_bools(live);
        let sig: [F; 5] = [
            F::select(keep, s3[0], zero),
            F::select(keep, s3[1], zero),
            F::select(keep, s3[2], zero),
            F::select(keep, old[3] + s(kg) * shear[0], zero),
            F::select(keep, old[4] + s(kg) * shear[1], zero),
        ];
        let sa = lanes_of(&sig);
        for l in 0..LANES {
            lane[l][k].sigma = [sa[0][l], sa[1][l], sa[2][l], sa[3][l], sa[4][l]];
            t.alive[l] += usize::from(live[l]);
        }
        t.power = t.power
            + s(wt * 0.5)
                * ((old[0] + sig[0]) * d[0]
                    + (old[1] + sig[1]) * d[1]
                    + (old[2] + sig[2]) * d[2]
                    + (old[3] + sig[3]) * shear[0]
                    + (old[4] + sig[4]) * shear[1]);
        for c in 0..3 {
            t.n[c] = t.n[c] + s(wt) * sig[c];
            t.m[c] = t.m[c] + s(wt * z) * sig[c];
        }
        t.q[0] = t.q[0] + s(wt) * sig[3];
        t.q[1] = t.q[1] + s(wt) * sig[4];
    }
    t
}

/// Lane-wise [`super::material::plane_stress_increment`]: sigma += C_ps d dt (Hooke's law in
/// plane stress), the same operations per lane.
#[inline(always)]
fn plane_stress_increment<F: F64x4>(e: f64, pr: f64, d: &[F; 3], dt: f64) -> [F; 3] {
    let s = F::splat;
    let c = e / (1.0 - pr * pr);
    [
        s(c) * (d[0] + s(pr) * d[1]) * s(dt),
        s(c) * (d[1] + s(pr) * d[0]) * s(dt),
        s(0.5 * c * (1.0 - pr)) * d[2] * s(dt),
    ]
}
