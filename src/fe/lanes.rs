//! The Belytschko-Tsay element cycle of [`super::shell::element_forces`] for four elements at
//! once, laid out lane-wise (structure of arrays over the four elements) end to end: [`batch`]
//! gathers the nodal positions and velocities of four elements straight into lanes, and the
//! geometry, kinematics, material update, resultants, hourglass, drilling and rotation
//! arithmetic compiles to 4-wide SIMD (AVX2 when the CPU has it, chosen at run time; SSE2
//! otherwise) in one function.
//!
//! The formulas are those of `shell.rs` (Belytschko, Lin & Tsay,
//! CMAME 42 (1984)), evaluated in the same order with the same operations. Rust does not contract
//! `a * b + c` into fused multiply-adds and IEEE square root and division are correctly rounded,
//! so every lane is bit-identical to the scalar kernel (tested in `tests/fe/patch.rs` on four
//! elements and in `tests/fe/lane_pass.rs` on a whole mesh), the plastic return map included
//! (lane-wise under masks). Four elements go through here only when they are all quads, not
//! eroded and of one part; the caller falls back to the scalar kernel otherwise and whenever
//! [`geometry`] refuses a collapsed element.

#![allow(
    clippy::needless_range_loop,
    reason = "node and lane indices address several arrays at once, as in the formulas"
)]

use super::hourglass::H;
use super::material::{IpState, Material};
use super::model::HourglassForm;
use super::shell::{ElementFailure, ElementState, ElementStep, ShellProps};
use glam::DVec3;
use std::array::from_fn;

/// Elements per batch.
pub const LANES: usize = 4;

type L = [f64; LANES];

/// Three lane vectors: one 3-vector per element.
#[derive(Clone, Copy)]
struct V {
    x: L,
    y: L,
    z: L,
}

#[inline(always)]
fn zip(a: L, b: L, f: impl Fn(f64, f64) -> f64) -> L {
    from_fn(|l| f(a[l], b[l]))
}

impl V {
    #[inline(always)]
    fn load(p: &[[DVec3; 4]; LANES], i: usize) -> V {
        V {
            x: from_fn(|l| p[l][i].x),
            y: from_fn(|l| p[l][i].y),
            z: from_fn(|l| p[l][i].z),
        }
    }
    #[inline(always)]
    fn sub(self, o: V) -> V {
        V {
            x: zip(self.x, o.x, |a, b| a - b),
            y: zip(self.y, o.y, |a, b| a - b),
            z: zip(self.z, o.z, |a, b| a - b),
        }
    }
    #[inline(always)]
    fn add(self, o: V) -> V {
        V {
            x: zip(self.x, o.x, |a, b| a + b),
            y: zip(self.y, o.y, |a, b| a + b),
            z: zip(self.z, o.z, |a, b| a + b),
        }
    }
    /// glam `dot`: (x x') + (y y') + (z z').
    #[inline(always)]
    fn dot(self, o: V) -> L {
        from_fn(|l| self.x[l] * o.x[l] + self.y[l] * o.y[l] + self.z[l] * o.z[l])
    }
    /// glam `cross`.
    #[inline(always)]
    fn cross(self, o: V) -> V {
        V {
            x: from_fn(|l| self.y[l] * o.z[l] - o.y[l] * self.z[l]),
            y: from_fn(|l| self.z[l] * o.x[l] - o.z[l] * self.x[l]),
            z: from_fn(|l| self.x[l] * o.y[l] - o.x[l] * self.y[l]),
        }
    }
    /// s * v, component-wise as glam's `f64 * DVec3`.
    #[inline(always)]
    fn scale(self, s: L) -> V {
        V {
            x: zip(s, self.x, |a, b| a * b),
            y: zip(s, self.y, |a, b| a * b),
            z: zip(s, self.z, |a, b| a * b),
        }
    }
    /// v / s, component-wise as glam's `DVec3 / f64`.
    #[inline(always)]
    fn div(self, s: L) -> V {
        V {
            x: zip(self.x, s, |a, b| a / b),
            y: zip(self.y, s, |a, b| a / b),
            z: zip(self.z, s, |a, b| a / b),
        }
    }
}

/// Co-rotational frame, local coordinates, B operators and characteristic length of four
/// elements (Belytschko, Lin & Tsay 1984; LS-DYNA time step control).
pub struct Geometry {
    r: [V; 3],
    x: [L; 4],
    y: [L; 4],
    z: [L; 4],
    area: L,
    b1: [L; 4],
    b2: [L; 4],
    length: L,
}

/// Frames and B operators of four quads as [`super::shell::local_geometry`] and
/// [`super::shell::characteristic_length`] compute them; `None` when any of them is collapsed
/// or inverted.
#[inline(always)]
pub fn geometry(x: &[[DVec3; 4]; LANES], isdo: i32) -> Option<Geometry> {
    geometry_lanes(&from_fn(|i| V::load(x, i)), isdo)
}

/// [`geometry`] of the four nodes `p[node]` in lane layout.
#[inline(always)]
fn geometry_lanes(p: &[V; 4], isdo: i32) -> Option<Geometry> {
    let n = p[2].sub(p[0]).cross(p[3].sub(p[1]));
    let nl: L = n.dot(n).map(f64::sqrt);
    let e3 = n.div(nl);
    let r21 = p[1].sub(p[0]);
    let e1 = r21.sub(e3.scale(r21.dot(e3)));
    let l1: L = e1.dot(e1).map(f64::sqrt);
    let e1 = e1.div(l1);
    let e2 = e3.cross(e1);
    let quarter = [0.25; LANES];
    let c = p[0].add(p[1]).add(p[2]).add(p[3]).scale(quarter);
    let d: [V; 4] = from_fn(|i| p[i].sub(c));
    let lx: [L; 4] = from_fn(|i| e1.dot(d[i]));
    let ly: [L; 4] = from_fn(|i| e2.dot(d[i]));
    let lz: [L; 4] = from_fn(|i| e3.dot(d[i]));
    let area: L = from_fn(|l| {
        0.5 * ((lx[2][l] - lx[0][l]) * (ly[3][l] - ly[1][l])
            + (lx[1][l] - lx[3][l]) * (ly[2][l] - ly[0][l]))
    });
    let mut ok = true;
    for l in 0..LANES {
        ok &= nl[l] > 0.0 && l1[l] > 0.0 && area[l] > 0.0;
    }
    if !ok {
        return None;
    }
    let s: L = area.map(|a| 0.5 / a);
    let b1 = [
        from_fn(|l| s[l] * (ly[1][l] - ly[3][l])),
        from_fn(|l| s[l] * (ly[2][l] - ly[0][l])),
        from_fn(|l| s[l] * (ly[3][l] - ly[1][l])),
        from_fn(|l| s[l] * (ly[0][l] - ly[2][l])),
    ];
    let b2 = [
        from_fn(|l| s[l] * (lx[3][l] - lx[1][l])),
        from_fn(|l| s[l] * (lx[0][l] - lx[2][l])),
        from_fn(|l| s[l] * (lx[1][l] - lx[3][l])),
        from_fn(|l| s[l] * (lx[2][l] - lx[0][l])),
    ];
    // L_s = A / max(side) (ISDO 0) or A / max(diagonal) (ISDO 1), quads (LS-DYNA Theory Manual).
    let l2: L = if isdo == 1 {
        let d1 = p[2].sub(p[0]);
        let d2 = p[3].sub(p[1]);
        zip(d1.dot(d1), d2.dot(d2), f64::max)
    } else {
        let mut m: L = [0.0; LANES];
        for i in 0..4 {
            let e = p[(i + 1) % 4].sub(p[i]);
            m = zip(m, e.dot(e), f64::max);
        }
        m
    };
    let length = from_fn(|l| 1.0 * area[l] / l2[l].sqrt());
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
fn mean(a: &[L; 4]) -> L {
    from_fn(|l| 0.25 * (a[0][l] + a[1][l] + a[2][l] + a[3][l]))
}

/// Local nodal vectors `a[c][node]` back to global, e1 a_x + e2 a_y + e3 a_z (glam order).
///
/// Plain loops in a function, not a closure: a closure is compiled without the caller's AVX2
/// when it is not inlined, and an array `from_fn` with a body this large is not always inlined.
#[inline(always)]
fn back(r: &[V; 3], a: &[[L; 4]; 3]) -> [V; 4] {
    let [e1, e2, e3] = r;
    let zero = [0.0; LANES];
    let mut out = [V {
        x: zero,
        y: zero,
        z: zero,
    }; 4];
    for i in 0..4 {
        for l in 0..LANES {
            let (fx, fy, fz) = (a[0][i][l], a[1][i][l], a[2][i][l]);
            out[i].x[l] = e1.x[l] * fx + e2.x[l] * fy + e3.x[l] * fz;
            out[i].y[l] = e1.y[l] * fx + e2.y[l] * fy + e3.y[l] * fz;
            out[i].z[l] = e1.z[l] * fx + e2.z[l] * fy + e3.z[l] * fz;
        }
    }
    out
}

/// Dot product of a B (or gamma) row with a nodal row, summed in node order.
#[inline(always)]
fn row(b: &[L; 4], a: &[L; 4]) -> L {
    from_fn(|l| b[0][l] * a[0][l] + b[1][l] * a[1][l] + b[2][l] * a[2][l] + b[3][l] * a[3][l])
}

/// All bits set in the lanes that are on, none elsewhere: the mask of [`pick`].
#[inline(always)]
fn mask(on: &[bool; LANES]) -> [u64; LANES] {
    from_fn(|l| if on[l] { u64::MAX } else { 0 })
}

/// `new` in the lanes of mask `m`, else `old`: a select per lane on the bit patterns, so that
/// it compiles to vector and / and-not / or (a select on `bool` lanes was left scalar here).
#[inline(always)]
fn pick(m: &[u64; LANES], new: L, old: L) -> L {
    let mut r = [0.0; LANES];
    for l in 0..LANES {
        r[l] = f64::from_bits((new[l].to_bits() & m[l]) | (old[l].to_bits() & !m[l]));
    }
    r
}

/// a + b c per lane.
#[inline(always)]
fn add_product(a: L, b: L, c: L) -> L {
    let mut r = [0.0; LANES];
    for l in 0..LANES {
        r[l] = a[l] + b[l] * c[l];
    }
    r
}

crate::cpu::avx2_dispatch! {
    /// One cycle of four elements: the lane-wise [`super::shell::element_forces`] for quads
    /// that are not eroded, of one part `p`. `ips` holds `stride` points per element, `st` and
    /// `out` one entry per element. On a non-finite force the lane index is returned with the
    /// failure. The hot kernel takes its inputs by reference, as the scalar one.
    pub fn element_forces(
        g: &Geometry,
        vel: &[[DVec3; 4]; LANES],
        omega: &[[DVec3; 4]; LANES],
        p: &ShellProps,
        rho: &L,
        dt: f64,
        ips: &mut [IpState],
        stride: usize,
        st: &mut [ElementState],
        out: &mut [[DVec3; 8]],
    ) -> Result<[ElementStep; LANES], (usize, ElementFailure)> => forces_of_nodes,
        if crate::cpu::has_avx2()
}

/// [`forces`] of the elements' nodal velocities, put into lane layout first.
#[inline(always)]
#[allow(clippy::too_many_arguments, reason = "see element_forces")]
fn forces_of_nodes(
    g: &Geometry,
    vel: &[[DVec3; 4]; LANES],
    omega: &[[DVec3; 4]; LANES],
    p: &ShellProps,
    rho: &L,
    dt: f64,
    ips: &mut [IpState],
    stride: usize,
    st: &mut [ElementState],
    out: &mut [[DVec3; 8]],
) -> Result<[ElementStep; LANES], (usize, ElementFailure)> {
    forces(
        g,
        &lanes(vel),
        &lanes(omega),
        p,
        rho,
        dt,
        ips,
        stride,
        st,
        out,
    )
}

/// The four nodal vectors of four elements in lane layout.
#[inline(always)]
fn lanes(a: &[[DVec3; 4]; LANES]) -> [V; 4] {
    from_fn(|i| V::load(a, i))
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
fn gather(a: &[DVec3], conn: &[[u32; 4]; LANES]) -> [V; 4] {
    // Plain loops: an array `from_fn` with a closure this large is not always inlined.
    let zero = [0.0; LANES];
    let mut p = [V {
        x: zero,
        y: zero,
        z: zero,
    }; 4];
    for i in 0..4 {
        for l in 0..LANES {
            let n = a[conn[l][i] as usize];
            p[i].x[l] = n.x;
            p[i].y[l] = n.y;
            p[i].z[l] = n.z;
        }
    }
    p
}

crate::cpu::avx2_dispatch! {
    /// The whole cycle of four elements of part `p` with connectivity `conn`: gather of their
    /// nodal positions and velocities, [`geometry`], [`element_forces`] (material update
    /// included), all in one SIMD-compiled function. `None` when [`geometry`] refuses one of
    /// them (nothing is written then, so the caller can fall back to the scalar kernel).
    pub fn batch(
        nodes: &Nodes,
        conn: &[[u32; 4]; LANES],
        p: &ShellProps,
        rho: &L,
        dt: f64,
        ips: &mut [IpState],
        stride: usize,
        st: &mut [ElementState],
        out: &mut [[DVec3; 8]],
    ) -> Option<Result<[ElementStep; LANES], (usize, ElementFailure)>> => batch_lanes,
        if crate::cpu::has_avx2()
}

#[inline(always)]
#[allow(clippy::too_many_arguments, reason = "see batch")]
fn batch_lanes(
    nodes: &Nodes,
    conn: &[[u32; 4]; LANES],
    p: &ShellProps,
    rho: &L,
    dt: f64,
    ips: &mut [IpState],
    stride: usize,
    st: &mut [ElementState],
    out: &mut [[DVec3; 8]],
) -> Option<Result<[ElementStep; LANES], (usize, ElementFailure)>> {
    // v and w sliced to the length of x, so that the bounds check of a node index on x
    // covers the other two.
    let nn = nodes.x.len();
    let (xs, vs, ws) = (nodes.x, &nodes.v[..nn], &nodes.w[..nn]);
    let g = geometry_lanes(&gather(xs, conn), p.isdo)?;
    let (vel, omega) = (gather(vs, conn), gather(ws, conn));
    Some(forces(&g, &vel, &omega, p, rho, dt, ips, stride, st, out))
}

#[inline(always)]
#[allow(clippy::too_many_arguments, reason = "see element_forces")]
fn forces(
    g: &Geometry,
    vel: &[V; 4],
    omega: &[V; 4],
    p: &ShellProps,
    rho: &L,
    dt: f64,
    ips: &mut [IpState],
    stride: usize,
    st: &mut [ElementState],
    out: &mut [[DVec3; 8]],
) -> Result<[ElementStep; LANES], (usize, ElementFailure)> {
    // Local velocities v[c][node] and angular velocities (co-rotational frame).
    let mut v: [[L; 4]; 3] = [[[0.0; LANES]; 4]; 3];
    let mut w: [[L; 4]; 3] = [[[0.0; LANES]; 4]; 3];
    for i in 0..4 {
        let (vi, wi) = (vel[i], omega[i]);
        for c in 0..3 {
            v[c][i] = g.r[c].dot(vi);
            w[c][i] = g.r[c].dot(wi);
        }
    }
    let warp = p.bwc;
    if warp {
        // warping::project_velocities
        let a = row(&g.b1, &v[2]);
        let b = row(&g.b2, &v[2]);
        for i in 0..4 {
            v[0][i] = from_fn(|l| v[0][i][l] + g.z[i][l] * a[l]);
            v[1][i] = from_fn(|l| v[1][i][l] + g.z[i][l] * b[l]);
        }
    }
    // shell::strain_rates
    let b1v0 = row(&g.b1, &v[0]);
    let b2v1 = row(&g.b2, &v[1]);
    let b2v0 = row(&g.b2, &v[0]);
    let b1v1 = row(&g.b1, &v[1]);
    let membrane: [L; 3] = [b1v0, b2v1, zip(b2v0, b1v1, |a, b| a + b)];
    let b1w1 = row(&g.b1, &w[1]);
    let b2w0 = row(&g.b2, &w[0]);
    let b2w1 = row(&g.b2, &w[1]);
    let b1w0 = row(&g.b1, &w[0]);
    let curvature: [L; 3] = [b1w1, b2w0.map(|a| -a), zip(b2w1, b1w0, |a, b| a - b)];
    let mw0 = mean(&w[0]);
    let mw1 = mean(&w[1]);
    let shear: [L; 2] = [
        zip(row(&g.b2, &v[2]), mw0, |a, b| a - b),
        zip(row(&g.b1, &v[2]), mw1, |a, b| a + b),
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
    let on = mask(&active);
    // As arrays: no bounds checks per lane below.
    let st: &mut [ElementState; LANES] = (&mut st[..LANES]).try_into().expect("four elements");
    let out: &mut [[DVec3; 8]; LANES] = (&mut out[..LANES]).try_into().expect("four elements");
    // shell::resultant_forces
    let a = g.area;
    let mut f: [[L; 4]; 3] = [[[0.0; LANES]; 4]; 3];
    let mut m: [[L; 4]; 3] = [[[0.0; LANES]; 4]; 3];
    for i in 0..4 {
        let (b1, b2) = (g.b1[i], g.b2[i]);
        f[0][i] = from_fn(|l| a[l] * (b1[l] * n[0][l] + b2[l] * n[2][l]));
        f[1][i] = from_fn(|l| a[l] * (b2[l] * n[1][l] + b1[l] * n[2][l]));
        f[2][i] = from_fn(|l| a[l] * (b1[l] * q[1][l] + b2[l] * q[0][l]));
        m[0][i] = from_fn(|l| a[l] * (-b2[l] * mm[1][l] - b1[l] * mm[2][l] - 0.25 * q[0][l]));
        m[1][i] = from_fn(|l| a[l] * (b1[l] * mm[0][l] + b2[l] * mm[2][l] + 0.25 * q[1][l]));
    }
    let mut hg_work: L = [0.0; LANES];
    if p.hourglass.qm > 0.0 {
        // hourglass::gamma and hourglass::add_forces (LS-DYNA Theory Manual, BT hourglass).
        let hx: L =
            from_fn(|l| H[0] * g.x[0][l] + H[1] * g.x[1][l] + H[2] * g.x[2][l] + H[3] * g.x[3][l]);
        let hy: L =
            from_fn(|l| H[0] * g.y[0][l] + H[1] * g.y[1][l] + H[2] * g.y[2][l] + H[3] * g.y[3][l]);
        // Plain loops: a nested `from_fn` here was compiled out of line, without AVX2.
        let mut gamma: [L; 4] = [[0.0; LANES]; 4];
        for i in 0..4 {
            for l in 0..LANES {
                gamma[i][l] = 0.25 * (H[i] - hx[l] * g.b1[i][l] - hy[l] * g.b2[i][l]);
            }
        }
        let bb: L = from_fn(|l| {
            let t = |i: usize| g.b1[i][l] * g.b1[i][l] + g.b2[i][l] * g.b2[i][l];
            t(0) + t(1) + t(2) + t(3)
        });
        let qdot = [
            row(&gamma, &v[0]),
            row(&gamma, &v[1]),
            row(&gamma, &v[2]),
            row(&gamma, &w[0]),
            row(&gamma, &w[1]),
        ];
        let t = p.thickness;
        let km: L = from_fn(|l| p.e * t * a[l] / 8.0 * bb[l]);
        let kw: L = from_fn(|l| p.shrf * p.g * t * t * t / 12.0 * bb[l]);
        let kr: L = from_fn(|l| p.e * t * t * t * a[l] / 192.0 * bb[l]);
        let k = [km, km, kw, kr, kr];
        let mut qh: [L; 5] = from_fn(|i| from_fn(|l| st[l].hg[i]));
        match p.hourglass.form {
            HourglassForm::Stiffness => {
                for i in 0..5 {
                    let (mut new, mut work) = ([0.0; LANES], [0.0; LANES]);
                    for l in 0..LANES {
                        let old = qh[i][l];
                        new[l] = old + dt * p.hourglass.qm * k[i][l] * qdot[i][l];
                        let dw = dt * 0.5 * (old + new[l]) * qdot[i][l];
                        work[l] = hg_work[l] + dw;
                    }
                    qh[i] = pick(&on, new, qh[i]);
                    hg_work = pick(&on, work, hg_work);
                }
            }
            HourglassForm::Viscous => {
                let mass: L = from_fn(|l| rho[l] * t * a[l] / 4.0);
                let inertia: L =
                    from_fn(|l| crate::fe::mass::rotary_inertia(mass[l], a[l], t, 1.0 / 9.0));
                let mmv = [mass, mass, mass, inertia, inertia];
                for i in 0..5 {
                    let (mut new, mut work) = ([0.0; LANES], [0.0; LANES]);
                    for l in 0..LANES {
                        new[l] = 2.0 * p.hourglass.qm * (k[i][l] * mmv[i][l]).sqrt() * qdot[i][l];
                        let dw = dt * new[l] * qdot[i][l];
                        work[l] = hg_work[l] + dw;
                    }
                    qh[i] = pick(&on, new, qh[i]);
                    hg_work = pick(&on, work, hg_work);
                }
            }
        }
        for nd in 0..4 {
            // Forces from q[0..3], moments from q[3..5].
            let gm = gamma[nd];
            for c in 0..3 {
                f[c][nd] = pick(&on, add_product(f[c][nd], gm, qh[c]), f[c][nd]);
            }
            for c in 0..2 {
                m[c][nd] = pick(&on, add_product(m[c][nd], gm, qh[3 + c]), m[c][nd]);
            }
        }
        for (l, s) in st.iter_mut().enumerate().take(LANES) {
            s.hg = from_fn(|i| qh[i][l]);
        }
    }
    if p.drill > 0.0 {
        // Drilling penalty of shell::element_forces (see shell::DRILL_STIFFNESS).
        let spin: L = from_fn(|l| {
            let t = |i: usize| g.b1[i][l] * v[1][i][l] - g.b2[i][l] * v[0][i][l];
            0.5 * (t(0) + t(1) + t(2) + t(3))
        });
        let kd: L = from_fn(|l| p.drill * p.e * p.thickness * a[l]);
        let mut dr: [L; 4] = from_fn(|i| from_fn(|l| st[l].drill[i]));
        let mut sum: L = [0.0; LANES];
        for i in 0..4 {
            let (mut new, mut work) = ([0.0; LANES], [0.0; LANES]);
            let (mut moment, mut total) = ([0.0; LANES], [0.0; LANES]);
            for l in 0..LANES {
                let rate = w[2][i][l] - spin[l];
                let old = dr[i][l];
                new[l] = old + dt * kd[l] * rate;
                let dw = dt * 0.5 * (old + new[l]) * rate;
                work[l] = hg_work[l] + dw;
                moment[l] = m[2][i][l] + new[l];
                total[l] = sum[l] + new[l];
            }
            dr[i] = pick(&on, new, dr[i]);
            hg_work = pick(&on, work, hg_work);
            m[2][i] = pick(&on, moment, m[2][i]);
            sum = pick(&on, total, sum);
        }
        for j in 0..4 {
            let (mut fx, mut fy) = ([0.0; LANES], [0.0; LANES]);
            for l in 0..LANES {
                fx[l] = f[0][j][l] + 0.5 * g.b2[j][l] * sum[l];
                fy[l] = f[1][j][l] - 0.5 * g.b1[j][l] * sum[l];
            }
            f[0][j] = pick(&on, fx, f[0][j]);
            f[1][j] = pick(&on, fy, f[1][j]);
        }
        for (l, s) in st.iter_mut().enumerate().take(LANES) {
            s.drill = from_fn(|i| dr[i][l]);
        }
    }
    if warp {
        // warping::project_forces
        let sx = row(&g.z, &f[0]);
        let sy = row(&g.z, &f[1]);
        for j in 0..4 {
            f[2][j] = from_fn(|l| f[2][j][l] + (g.b1[j][l] * sx[l] + g.b2[j][l] * sy[l]));
        }
    }
    // Back to global: e1 f_x + e2 f_y + e3 f_z (glam order), lane-wise, then stored per
    // element (forces at 0..4, moments at 4..8).
    let gf = back(&g.r, &f);
    let gm = back(&g.r, &m);
    let work: L = from_fn(|l| dt * a[l] * power[l]);
    // `&`, not `&&`: without the short-circuit branches the checks compile to vector compares.
    let mut finite: [bool; LANES] = from_fn(|l| work[l].is_finite());
    for i in 0..4 {
        for l in 0..LANES {
            finite[l] &= gf[i].x[l].is_finite() & gf[i].y[l].is_finite() & gf[i].z[l].is_finite();
            finite[l] &= gm[i].x[l].is_finite() & gm[i].y[l].is_finite() & gm[i].z[l].is_finite();
        }
    }
    let mut steps = [ElementStep::default(); LANES];
    for l in 0..LANES {
        for i in 0..4 {
            out[l][i] = DVec3::new(gf[i].x[l], gf[i].y[l], gf[i].z[l]);
            out[l][4 + i] = DVec3::new(gm[i].x[l], gm[i].y[l], gm[i].z[l]);
        }
        steps[l] = ElementStep {
            internal_work: work[l],
            hourglass_work: hg_work[l],
            length: g.length[l],
        };
        if !finite[l] {
            return Err((l, ElementFailure::NonFinite));
        }
    }
    Ok(steps)
}

/// Lane-wise [`super::shell::ThicknessResultants`]: one entry per element.
struct Resultants {
    n: [L; 3],
    m: [L; 3],
    q: [L; 2],
    power: L,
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
fn integrate_thickness(
    ips: &mut [IpState],
    stride: usize,
    p: &ShellProps,
    membrane: &[L; 3],
    curvature: &[L; 3],
    shear: &[L; 2],
    dt: f64,
) -> Resultants {
    let mut t = Resultants {
        n: [[0.0; LANES]; 3],
        m: [[0.0; LANES]; 3],
        q: [[0.0; LANES]; 2],
        power: [0.0; LANES],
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
        let d: [L; 3] = from_fn(|c| from_fn(|l| membrane[c][l] + z * curvature[c][l]));
        let mut old: [L; 5] = [[0.0; LANES]; 5];
        let mut was_failed = [false; LANES];
        for l in 0..LANES {
            let q = &lane[l][k];
            for c in 0..5 {
                old[c][l] = q.sigma[c];
            }
            was_failed[l] = q.failed;
        }
        // In-plane stress after the material update and whether the point failed in it.
        let mut s3: [L; 3];
        let mut failed = was_failed;
        match &p.material {
            Material::Elastic(m) => {
                let ds = plane_stress_increment(m.e, m.pr, &d, dt);
                s3 = from_fn(|c| from_fn(|l| old[c][l] + ds[c][l]));
            }
            Material::PlasticKinematic(m) => {
                let ds = plane_stress_increment(m.e, m.pr, &d, dt);
                s3 = from_fn(|c| from_fn(|l| old[c][l] + ds[c][l]));
                let mut alpha: [L; 3] = [[0.0; LANES]; 3];
                let mut eps_p: L = [0.0; LANES];
                for l in 0..LANES {
                    let q = &lane[l][k];
                    for c in 0..3 {
                        alpha[c][l] = q.alpha[c];
                    }
                    eps_p[l] = q.eps_p;
                }
                let s: L = from_fn(|l| s3[0][l] - alpha[0][l] + s3[1][l] - alpha[1][l]);
                let dd: L = from_fn(|l| s3[0][l] - alpha[0][l] - (s3[1][l] - alpha[1][l]));
                let tt: L = from_fn(|l| s3[2][l] - alpha[2][l]);
                let eq: L = from_fn(|l| {
                    (0.25 * s[l] * s[l] + 0.75 * dd[l] * dd[l] + 3.0 * tt[l] * tt[l]).sqrt()
                });
                let hi = m.beta * m.hardening_modulus();
                // The rate factor at zero plastic increment: 1 for VP = 1 (no plastic rate yet)
                // and without a step; for VP = 0 the Cowper-Symonds factor of the total rate.
                let r0: L = if m.vp == 1.0 || dt <= 0.0 {
                    [1.0; LANES]
                } else {
                    from_fn(|l| {
                        let (a, b, c) = (d[0][l], d[1][l], d[2][l]);
                        m.rate_factor((a * a + b * b + 0.5 * c * c).sqrt())
                    })
                };
                let radius: L = from_fn(|l| r0[l] * (m.sigy + hi * (eps_p[l] + 0.0)));
                // Outside the yield surface (or not a number, as in the scalar test): the
                // return map, lane-wise under the mask.
                let on: [bool; LANES] = from_fn(|l| !was_failed[l] && !(eq[l] <= radius[l]));
                if on.iter().any(|&b| b) {
                    let r = m.return_map_lanes(on, &s3, &alpha, &eps_p, &d, dt);
                    for l in 0..LANES {
                        if on[l] {
                            let ip = &mut lane[l][k];
                            ip.alpha = from_fn(|c| r.alpha[c][l]);
                            ip.eps_p = r.eps_p[l];
                            ip.failed = r.failed[l];
                            failed[l] = r.failed[l];
                            for c in 0..3 {
                                s3[c][l] = r.sigma[c][l];
                            }
                        }
                    }
                }
            }
        }
        let live: [bool; LANES] = from_fn(|l| !(was_failed[l] || failed[l]));
        // The stresses of live points, +0 at failed ones.
        let keep = mask(&live);
        let zero = [0.0; LANES];
        let mut sig: [L; 5] = [zero; 5];
        for c in 0..3 {
            sig[c] = pick(&keep, s3[c], zero);
        }
        for c in 3..5 {
            let mut v = [0.0; LANES];
            for l in 0..LANES {
                v[l] = old[c][l] + kg * shear[c - 3][l];
            }
            sig[c] = pick(&keep, v, zero);
        }
        for l in 0..LANES {
            let q = &mut lane[l][k];
            for c in 0..5 {
                q.sigma[c] = sig[c][l];
            }
            t.alive[l] += usize::from(live[l]);
        }
        // A plain loop: as a `from_fn` this was compiled out of line, without AVX2.
        let s = &sig;
        for l in 0..LANES {
            t.power[l] += wt
                * 0.5
                * ((old[0][l] + s[0][l]) * d[0][l]
                    + (old[1][l] + s[1][l]) * d[1][l]
                    + (old[2][l] + s[2][l]) * d[2][l]
                    + (old[3][l] + s[3][l]) * shear[0][l]
                    + (old[4][l] + s[4][l]) * shear[1][l]);
        }
        for c in 0..3 {
            t.n[c] = from_fn(|l| t.n[c][l] + wt * s[c][l]);
            t.m[c] = from_fn(|l| t.m[c][l] + wt * z * s[c][l]);
        }
        t.q[0] = from_fn(|l| t.q[0][l] + wt * s[3][l]);
        t.q[1] = from_fn(|l| t.q[1][l] + wt * s[4][l]);
    }
    t
}

/// Lane-wise [`super::material::plane_stress_increment`]: sigma += C_ps d dt (Hooke's law in
/// plane stress), the same operations per lane.
#[inline(always)]
fn plane_stress_increment(e: f64, pr: f64, d: &[L; 3], dt: f64) -> [L; 3] {
    let c = e / (1.0 - pr * pr);
    [
        from_fn(|l| c * (d[0][l] + pr * d[1][l]) * dt),
        from_fn(|l| c * (d[1][l] + pr * d[0][l]) * dt),
        from_fn(|l| 0.5 * c * (1.0 - pr) * d[2][l] * dt),
    ]
}
