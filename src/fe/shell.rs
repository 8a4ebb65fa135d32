//! The Belytschko-Lin-Tsay shell (LS-DYNA ELFORM 2): co-rotational frame, one-point in-plane
//! quadrature, Gauss points through the thickness, hourglass control and an optional warping
//! projection (Belytschko, Lin & Tsay, CMAME 42 (1984) 225-251; LS-DYNA Theory Manual,
//! "Belytschko-Lin-Tsay shell").
//!
//! [`element_forces`] is the whole per-element cycle: frame, local kinematics, strain rates,
//! material update at each integration point, resultants, nodal forces (as A Bᵀ sigma so that the
//! internal power equals f . v), hourglass forces, warping projection, rotation back to global.

use super::hourglass::{self, HourglassInput, HourglassMaterial, HourglassProps};
use super::material::{IpState, Material};
use super::warping;
use glam::DVec3;

/// Largest supported number of through-thickness integration points.
pub const MAX_NIP: usize = 5;

/// Gauss points on [-1, 1] and weights for 1..=5 points (Abramowitz & Stegun 25.4.29).
fn gauss(n: usize) -> (&'static [f64], &'static [f64]) {
    const P1: [f64; 1] = [0.0];
    const W1: [f64; 1] = [2.0];
    const P2: [f64; 2] = [-0.577_350_269_189_625_8, 0.577_350_269_189_625_8];
    const W2: [f64; 2] = [1.0, 1.0];
    const P3: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
    const W3: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
    const P4: [f64; 4] = [
        -0.861_136_311_594_052_6,
        -0.339_981_043_584_856_3,
        0.339_981_043_584_856_3,
        0.861_136_311_594_052_6,
    ];
    const W4: [f64; 4] = [
        0.347_854_845_137_453_9,
        0.652_145_154_862_546_1,
        0.652_145_154_862_546_1,
        0.347_854_845_137_453_9,
    ];
    const P5: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683_1,
        0.0,
        0.538_469_310_105_683_1,
        0.906_179_845_938_664,
    ];
    const W5: [f64; 5] = [
        0.236_926_885_056_189_1,
        0.478_628_670_499_366_5,
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
    ];
    match n {
        1 => (&P1, &W1),
        2 => (&P2, &W2),
        3 => (&P3, &W3),
        4 => (&P4, &W4),
        _ => (&P5, &W5),
    }
}

/// Prepared constants of one part (section + material + hourglass).
#[derive(Debug, Clone, PartialEq)]
pub struct ShellProps {
    /// Material law.
    pub material: Material,
    /// Thickness in m.
    pub thickness: f64,
    /// Number of integration points.
    pub nip: usize,
    /// Heights of the integration points in m, bottom to top.
    pub z: [f64; MAX_NIP],
    /// Thickness weights in m (they sum to the thickness).
    pub w: [f64; MAX_NIP],
    /// Transverse shear factor (applied once, in the shear stress update).
    pub shrf: f64,
    /// Young's modulus in Pa.
    pub e: f64,
    /// Shear modulus in Pa.
    pub g: f64,
    /// Hourglass constants.
    pub hourglass: HourglassProps,
    /// Warping projection on.
    pub bwc: bool,
    /// Characteristic-length rule ISDO (0 sides, 1 diagonals).
    pub isdo: i32,
    /// Drilling stiffness factor: k = drill E t A per node on the rotation about e3 relative
    /// to the element's in-plane spin (see [`DRILL_STIFFNESS`]); 0 turns it off.
    pub drill: f64,
}

/// Default drilling stiffness factor of [`ShellProps::drill`].
///
/// The BT element has no stiffness on the nodal rotation about its normal (local drilling moment m̂z = 0; Belytschko, Lin & Tsay 1984).
/// On a flat mesh that rotation is simply idle, but on a faceted curved mesh the global drill
/// rotation of a node projects with opposite signs onto the in-plane rotations of the facets on
/// either side of a fold, so it acts as a free hinge that lets those rotations jump between
/// neighbouring elements. The Scordelis-Lo roof came out 52 % too flexible at every mesh
/// (0.567, 0.481, 0.461 at N = 4, 8, 16, converging to about 0.45 instead of 0.3024). A small
/// penalty tying each node's drill rotation to the element's in-plane spin
/// ½(∂v̂y/∂x̂ − ∂v̂x/∂ŷ) removes the hinge: 0.3057 at 1e-4, 0.3039 at 1e-2 (N = 16). It vanishes
/// for rigid motion and for constant strain; its rotational frequency stays at about 5 x the
/// factor times the membrane one (rotary inertia with alpha >= 1/9), so it does not limit the
/// time step.
pub const DRILL_STIFFNESS: f64 = 1e-3;

impl ShellProps {
    /// Gauss rule through the thickness `t` with `nip` points (LS-DYNA QR/IRID = 0).
    pub fn new(
        material: Material,
        t: f64,
        nip: usize,
        shrf: f64,
        hourglass: HourglassProps,
        bwc: bool,
        isdo: i32,
    ) -> Self {
        let (p, wt) = gauss(nip);
        let mut z = [0.0; MAX_NIP];
        let mut w = [0.0; MAX_NIP];
        for i in 0..nip {
            z[i] = 0.5 * t * p[i];
            w[i] = 0.5 * t * wt[i];
        }
        let (_, e, _) = material.elastic_constants();
        let g = material.shear_modulus();
        Self {
            material,
            thickness: t,
            nip,
            z,
            w,
            shrf,
            e,
            g,
            hourglass,
            bwc,
            isdo,
            drill: DRILL_STIFFNESS,
        }
    }
}

/// Per-element mutable state besides the integration points.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ElementState {
    /// Hourglass stresses [membrane x, membrane y, w, rotation x, rotation y].
    pub hg: [f64; 5],
    /// Drilling moments (node rotation about e3 relative to the element's in-plane spin).
    pub drill: [f64; 4],
    /// All integration points failed: the element is deleted.
    pub eroded: bool,
}

/// Element geometry in its co-rotational frame.
#[derive(Debug, Clone, Copy)]
pub struct LocalGeometry {
    /// Frame rows e1, e2, e3.
    pub r: [DVec3; 3],
    /// Local x of the nodes in m.
    pub x: [f64; 4],
    /// Local y of the nodes.
    pub y: [f64; 4],
    /// Local z (warp heights).
    pub z: [f64; 4],
    /// Projected area in m^2.
    pub area: f64,
    /// dN/dx at the centre.
    pub b1: [f64; 4],
    /// dN/dy at the centre.
    pub b2: [f64; 4],
}

/// Co-rotational frame and one-point B operators (Belytschko, Lin & Tsay 1984). `None` for a collapsed or
/// inverted element.
#[inline]
pub fn local_geometry(x: &[DVec3; 4]) -> Option<LocalGeometry> {
    let n = (x[2] - x[0]).cross(x[3] - x[1]);
    let nl = n.length();
    if !(nl > 0.0) {
        return None;
    }
    let e3 = n / nl;
    let r21 = x[1] - x[0];
    let e1 = r21 - r21.dot(e3) * e3;
    let l1 = e1.length();
    if !(l1 > 0.0) {
        return None;
    }
    let e1 = e1 / l1;
    let e2 = e3.cross(e1);
    let c = 0.25 * (x[0] + x[1] + x[2] + x[3]);
    let mut lx = [0.0; 4];
    let mut ly = [0.0; 4];
    let mut lz = [0.0; 4];
    for i in 0..4 {
        let d = x[i] - c;
        lx[i] = e1.dot(d);
        ly[i] = e2.dot(d);
        lz[i] = e3.dot(d);
    }
    let area = 0.5 * ((lx[2] - lx[0]) * (ly[3] - ly[1]) + (lx[1] - lx[3]) * (ly[2] - ly[0]));
    if !(area > 0.0) {
        return None;
    }
    let s = 0.5 / area;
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
    Some(LocalGeometry {
        r: [e1, e2, e3],
        x: lx,
        y: ly,
        z: lz,
        area,
        b1,
        b2,
    })
}

/// Strain rates at the element centre (Belytschko, Lin & Tsay 1984).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrainRates {
    /// Membrane [d_xx, d_yy, 2 d_xy] in 1/s.
    pub membrane: [f64; 3],
    /// Curvature rates [k_xx, k_yy, 2 k_xy] in 1/(m s).
    pub curvature: [f64; 3],
    /// Transverse shear [2 d_yz, 2 d_xz] in 1/s.
    pub shear: [f64; 2],
}

/// Centre strain rates from local velocities `v[c][node]` and angular velocities `w[c][node]`.
#[inline]
pub fn strain_rates(g: &LocalGeometry, v: &[[f64; 4]; 3], w: &[[f64; 4]; 3]) -> StrainRates {
    let d = |b: &[f64; 4], a: &[f64; 4]| b[0] * a[0] + b[1] * a[1] + b[2] * a[2] + b[3] * a[3];
    let (b1, b2) = (&g.b1, &g.b2);
    let mean = |a: &[f64; 4]| 0.25 * (a[0] + a[1] + a[2] + a[3]);
    StrainRates {
        membrane: [d(b1, &v[0]), d(b2, &v[1]), d(b2, &v[0]) + d(b1, &v[1])],
        curvature: [d(b1, &w[1]), -d(b2, &w[0]), d(b2, &w[1]) - d(b1, &w[0])],
        shear: [d(b2, &v[2]) - mean(&w[0]), d(b1, &v[2]) + mean(&w[1])],
    }
}

/// Local nodal forces `f[c][node]` and moments `m[c][node]` from resultants (Belytschko, Lin & Tsay 1984, derived
/// as A Bᵀ sigma): `n` = [N_xx, N_yy, N_xy], `mm` = [M_xx, M_yy, M_xy] with M = ∫ z sigma dz,
/// `q` = [Q_yz, Q_xz].
#[inline]
pub fn resultant_forces(
    g: &LocalGeometry,
    n: &[f64; 3],
    mm: &[f64; 3],
    q: &[f64; 2],
) -> ([[f64; 4]; 3], [[f64; 4]; 3]) {
    let a = g.area;
    let mut f = [[0.0; 4]; 3];
    let mut m = [[0.0; 4]; 3];
    for i in 0..4 {
        let (b1, b2) = (g.b1[i], g.b2[i]);
        f[0][i] = a * (b1 * n[0] + b2 * n[2]);
        f[1][i] = a * (b2 * n[1] + b1 * n[2]);
        f[2][i] = a * (b1 * q[1] + b2 * q[0]);
        m[0][i] = a * (-b2 * mm[1] - b1 * mm[2] - 0.25 * q[0]);
        m[1][i] = a * (b1 * mm[0] + b2 * mm[2] + 0.25 * q[1]);
    }
    (f, m)
}

/// What one element cycle returns besides its nodal forces.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ElementStep {
    /// Internal (stress) work increment in J.
    pub internal_work: f64,
    /// Hourglass work increment in J.
    pub hourglass_work: f64,
    /// Characteristic length L_s in m (LS-DYNA Theory Manual, time step control).
    pub length: f64,
}

/// Why an element cycle failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementFailure {
    /// Collapsed or inverted geometry.
    Inverted,
    /// Non-finite force.
    NonFinite,
}

/// Characteristic length L_s = (1 + beta) A / max(side) (ISDO 0) or / max(diagonal) (ISDO 1),
/// beta = 1 for triangles (LS-DYNA Theory Manual, time step control).
#[inline]
pub fn characteristic_length(x: &[DVec3; 4], area: f64, triangle: bool, isdo: i32) -> f64 {
    let beta = if triangle { 1.0 } else { 0.0 };
    let l2 = if isdo == 1 && !triangle {
        (x[2] - x[0])
            .length_squared()
            .max((x[3] - x[1]).length_squared())
    } else {
        let mut m: f64 = 0.0;
        for i in 0..4 {
            m = m.max((x[(i + 1) % 4] - x[i]).length_squared());
        }
        m
    };
    (1.0 + beta) * area / l2.sqrt()
}

/// Through-thickness resultants of one element after the stress update.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ThicknessResultants {
    /// Membrane forces per unit length N_xx, N_yy, N_xy (N/m, before the 1/area scaling).
    pub n: [f64; 3],
    /// Bending moments per unit length M_xx, M_yy, M_xy.
    pub m: [f64; 3],
    /// Transverse shear forces Q_yz, Q_xz.
    pub q: [f64; 2],
    /// Stress power per unit area (midpoint rule, old and new stresses).
    pub power: f64,
    /// Integration points that have not failed.
    pub alive: usize,
}

/// Stress update at the NIP through-thickness Gauss points of one element and its resultants
/// N = sum w sigma, M = sum w z sigma, Q = sum w tau (Hallquist, LS-DYNA Theory Manual, BT shell).
/// Shared by the scalar kernel and each lane of [`super::lanes`], so both stay bit-identical.
#[inline(always)]
pub fn integrate_thickness(
    ips: &mut [IpState],
    p: &ShellProps,
    membrane: [f64; 3],
    curvature: [f64; 3],
    shear: [f64; 2],
    dt: f64,
) -> ThicknessResultants {
    let mut t = ThicknessResultants::default();
    let kg = p.shrf * p.g * dt;
    for (k, ip) in ips.iter_mut().enumerate().take(p.nip) {
        let z = p.z[k];
        let wt = p.w[k];
        let d = [
            membrane[0] + z * curvature[0],
            membrane[1] + z * curvature[1],
            membrane[2] + z * curvature[2],
        ];
        let old = ip.sigma;
        if ip.failed {
            ip.sigma = [0.0; 5];
        } else {
            p.material.update(ip, d, dt);
            if ip.failed {
                ip.sigma = [0.0; 5];
            } else {
                ip.sigma[3] += kg * shear[0];
                ip.sigma[4] += kg * shear[1];
                t.alive += 1;
            }
        }
        let s = &ip.sigma;
        t.power += wt
            * 0.5
            * ((old[0] + s[0]) * d[0]
                + (old[1] + s[1]) * d[1]
                + (old[2] + s[2]) * d[2]
                + (old[3] + s[3]) * shear[0]
                + (old[4] + s[4]) * shear[1]);
        for (c, &sc) in s[..3].iter().enumerate() {
            t.n[c] += wt * sc;
            t.m[c] += wt * z * sc;
        }
        t.q[0] += wt * s[3];
        t.q[1] += wt * s[4];
    }
    t
}

#[allow(
    clippy::too_many_arguments,
    reason = "the per-element hot kernel takes its inputs by reference; bundling them costs copies"
)]
/// One element cycle: update the integration points and hourglass state over `dt`, write global
/// nodal forces `out[0..4]` and moments `out[4..8]` (internal, to be subtracted).
#[inline]
pub fn element_forces(
    x: &[DVec3; 4],
    vel: &[DVec3; 4],
    omega: &[DVec3; 4],
    p: &ShellProps,
    rho: f64,
    dt: f64,
    triangle: bool,
    ips: &mut [IpState],
    st: &mut ElementState,
    out: &mut [DVec3; 8],
) -> Result<ElementStep, ElementFailure> {
    let g = local_geometry(x).ok_or(ElementFailure::Inverted)?;
    let length = characteristic_length(x, g.area, triangle, p.isdo);
    if st.eroded {
        *out = [DVec3::ZERO; 8];
        return Ok(ElementStep {
            length,
            ..Default::default()
        });
    }
    let mut v = [[0.0; 4]; 3];
    let mut w = [[0.0; 4]; 3];
    for i in 0..4 {
        for c in 0..3 {
            v[c][i] = g.r[c].dot(vel[i]);
            w[c][i] = g.r[c].dot(omega[i]);
        }
    }
    let warp = p.bwc && !triangle;
    if warp {
        warping::project_velocities(&g.z, &g.b1, &g.b2, &mut v);
    }
    let r = strain_rates(&g, &v, &w);
    let ThicknessResultants {
        n,
        m: mm,
        q,
        power,
        alive,
    } = integrate_thickness(ips, p, r.membrane, r.curvature, r.shear, dt);
    if alive == 0 {
        st.eroded = true;
    }
    let (mut f, mut m) = resultant_forces(&g, &n, &mm, &q);
    let mut hg_work = 0.0;
    if !triangle && p.hourglass.qm > 0.0 && !st.eroded {
        let gamma = hourglass::gamma(&g.x, &g.y, &g.b1, &g.b2);
        let bb: f64 = (0..4).map(|i| g.b1[i] * g.b1[i] + g.b2[i] * g.b2[i]).sum();
        let inp = HourglassInput {
            gamma: &gamma,
            v: &v,
            w: &w,
            bb,
            area: g.area,
        };
        let mat = HourglassMaterial {
            e: p.e,
            g: p.g,
            rho,
            t: p.thickness,
            shrf: p.shrf,
        };
        hg_work = hourglass::add_forces(&inp, &mat, &p.hourglass, dt, &mut st.hg, &mut f, &mut m);
    }
    // Drilling penalty (see DRILL_STIFFNESS), incremental like the stiffness hourglass; its work
    // is booked as hourglass energy.
    if p.drill > 0.0 && !triangle && !st.eroded {
        let spin = 0.5
            * (0..4)
                .map(|i| g.b1[i] * v[1][i] - g.b2[i] * v[0][i])
                .sum::<f64>();
        let k = p.drill * p.e * p.thickness * g.area;
        let mut sum = 0.0;
        for i in 0..4 {
            let rate = w[2][i] - spin;
            let old = st.drill[i];
            st.drill[i] += dt * k * rate;
            hg_work += dt * 0.5 * (old + st.drill[i]) * rate;
            m[2][i] += st.drill[i];
            sum += st.drill[i];
        }
        for (j, (b1, b2)) in g.b1.iter().zip(&g.b2).enumerate() {
            f[0][j] += 0.5 * b2 * sum;
            f[1][j] -= 0.5 * b1 * sum;
        }
    }
    if warp {
        warping::project_forces(&g.z, &g.b1, &g.b2, &mut f);
    }
    let [e1, e2, e3] = g.r;
    for i in 0..4 {
        out[i] = e1 * f[0][i] + e2 * f[1][i] + e3 * f[2][i];
        out[4 + i] = e1 * m[0][i] + e2 * m[1][i] + e3 * m[2][i];
    }
    let step = ElementStep {
        internal_work: dt * g.area * power,
        hourglass_work: hg_work,
        length,
    };
    if !(step.internal_work.is_finite() && out.iter().all(|f| f.is_finite())) {
        return Err(ElementFailure::NonFinite);
    }
    Ok(step)
}
