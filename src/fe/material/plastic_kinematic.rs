//! `*MAT_PLASTIC_KINEMATIC` (LS-DYNA MAT_003): bilinear elastic-plastic with mixed kinematic /
//! isotropic hardening (BETA), Cowper-Symonds rate scaling (SRC, SRP, VP) and failure strain FS.
//!
//! Plane-stress return mapping after Simo & Taylor (1986) / Simo & Hughes, *Computational
//! Inelasticity* §3.4: in the basis (s = xi_xx + xi_yy, d = xi_xx - xi_yy, xi_xy), where the
//! plane-stress elasticity and the von Mises projection are both diagonal, the updated relative
//! stress is the trial one scaled component-wise by 1 / (1 + dgamma * k_i); the scalar consistency
//! condition is solved for dgamma by a bracketed secant (Illinois) iteration.

use super::{IpState, plane_stress_increment};
use std::array::from_fn;

/// Bilinear elastic-plastic material with Cowper-Symonds rate effects.
#[derive(Debug, Clone, PartialEq)]
pub struct PlasticKinematic {
    /// Material id MID.
    pub id: u32,
    /// Density RO in kg/m^3.
    pub ro: f64,
    /// Young's modulus E in Pa.
    pub e: f64,
    /// Poisson's ratio PR.
    pub pr: f64,
    /// Initial yield stress SIGY in Pa.
    pub sigy: f64,
    /// Tangent modulus ETAN in Pa (default 0: perfectly plastic).
    pub etan: f64,
    /// Hardening mix BETA: 0 kinematic, 1 isotropic.
    pub beta: f64,
    /// Cowper-Symonds C (SRC) in 1/s; 0: no rate effect.
    pub src: f64,
    /// Cowper-Symonds P (SRP); 0: no rate effect.
    pub srp: f64,
    /// Failure (effective plastic) strain FS; 0: no failure.
    pub fs: f64,
    /// VP = 0 scales the yield stress with the total strain rate; VP = 1 is viscoplastic (the
    /// effective plastic strain rate, inside the return map).
    pub vp: f64,
}

impl PlasticKinematic {
    /// The paper's fibreglass (Table 1): RO 1950, E 1.3e10, PR 0.284, SIGY 2.35e9, ETAN 0, BETA 1,
    /// SRC 1520, SRP 13.43, FS 0.02, VP 1.
    pub fn fibreglass(id: u32) -> Self {
        Self {
            id,
            ro: 1950.0,
            e: 1.3e10,
            pr: 0.284,
            sigy: 2.35e9,
            etan: 0.0,
            beta: 1.0,
            src: 1520.0,
            srp: 13.43,
            fs: 0.02,
            vp: 1.0,
        }
    }

    /// Plastic hardening modulus E_p = E ETAN / (E - ETAN) (LS-DYNA Theory Manual, material 3).
    pub fn hardening_modulus(&self) -> f64 {
        self.e * self.etan / (self.e - self.etan)
    }

    /// Cowper-Symonds factor 1 + (rate / C)^(1/P) (LS-DYNA Theory Manual, material 3); 1 when off.
    pub fn rate_factor(&self, rate: f64) -> f64 {
        if self.src > 0.0 && self.srp > 0.0 && rate > 0.0 {
            1.0 + (rate / self.src).powf(1.0 / self.srp)
        } else {
            1.0
        }
    }

    /// Return-mapping update of one integration point (Simo & Hughes §3.4, mixed hardening after
    /// LS-DYNA material 3: dalpha = (1 - beta) E_p (2/3) deps_p, radius (1 + rate term)(SIGY + beta E_p eps_p)).
    pub fn update(&self, ip: &mut IpState, d: [f64; 3], dt: f64) {
        if ip.failed {
            ip.sigma[..3].fill(0.0);
            return;
        }
        let ds = plane_stress_increment(self.e, self.pr, d, dt);
        let trial = [
            ip.sigma[0] + ds[0],
            ip.sigma[1] + ds[1],
            ip.sigma[2] + ds[2],
        ];
        let s = trial[0] - ip.alpha[0] + trial[1] - ip.alpha[1];
        let dd = trial[0] - ip.alpha[0] - (trial[1] - ip.alpha[1]);
        let t = trial[2] - ip.alpha[2];
        let eq_of = |s: f64, dd: f64, t: f64| (0.25 * s * s + 0.75 * dd * dd + 3.0 * t * t).sqrt();
        let eq = eq_of(s, dd, t);
        let ep = self.hardening_modulus();
        let (hk, hi) = ((1.0 - self.beta) * ep, self.beta * ep);
        let viscoplastic = self.vp == 1.0;
        // VP = 0: the total strain rate sqrt(d_ij d_ij) of the in-plane tensor (LS-DYNA manual wording).
        let r0 = if viscoplastic || dt <= 0.0 {
            1.0
        } else {
            self.rate_factor((d[0] * d[0] + d[1] * d[1] + 0.5 * d[2] * d[2]).sqrt())
        };
        let radius = |deps: f64| {
            let r = if viscoplastic && dt > 0.0 {
                self.rate_factor(deps / dt)
            } else {
                r0
            };
            r * (self.sigy + hi * (ip.eps_p + deps))
        };
        if eq <= radius(0.0) {
            ip.sigma[..3].copy_from_slice(&trial);
            return;
        }
        let g_mod = self.e / (2.0 * (1.0 + self.pr));
        let ka = self.e / (3.0 * (1.0 - self.pr)) + 2.0 * hk / 3.0;
        let kb = 2.0 * g_mod + 2.0 * hk / 3.0;
        let state = |g: f64| {
            let (s1, d1, t1) = (s / (1.0 + g * ka), dd / (1.0 + g * kb), t / (1.0 + g * kb));
            let eq1 = eq_of(s1, d1, t1);
            let deps = 2.0 / 3.0 * g * eq1;
            (s1, d1, t1, eq1 - radius(deps))
        };
        // Bracket the root of the consistency residual (positive at 0, decreasing in dgamma).
        let mut lo = (0.0, eq - radius(0.0));
        let mut hi_g = 1.5 * (eq - radius(0.0)) / ((3.0 * g_mod + ep) * eq);
        let mut hi_r = state(hi_g).3;
        let mut guard = 0;
        while hi_r > 0.0 && guard < 200 {
            lo = (hi_g, hi_r);
            hi_g *= 2.0;
            hi_r = state(hi_g).3;
            guard += 1;
        }
        let mut hi = (hi_g, hi_r);
        let tol = 1e-13 * self.sigy;
        let mut g = hi.0;
        let mut side = 0i8;
        for _ in 0..200 {
            g = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
            let r = state(g).3;
            if r.abs() <= tol || (hi.0 - lo.0).abs() <= 1e-15 * hi.0 {
                break;
            }
            if r > 0.0 {
                lo = (g, r);
                if side == 1 {
                    hi.1 *= 0.5;
                }
                side = 1;
            } else {
                hi = (g, r);
                if side == -1 {
                    lo.1 *= 0.5;
                }
                side = -1;
            }
        }
        let (s1, d1, t1, _) = state(g);
        let xi = [0.5 * (s1 + d1), 0.5 * (s1 - d1), t1];
        let deps = 2.0 / 3.0 * g * eq_of(s1, d1, t1);
        // Back stress in stress space (zz = 0), dalpha = 2/3 H_k dgamma xi, whose deviator is
        // Prager's 2/3 H_k deps_p (Simo & Hughes §3.4, plane-stress kinematic hardening).
        for (k, x) in xi.iter().enumerate() {
            ip.alpha[k] += 2.0 / 3.0 * hk * g * x;
            ip.sigma[k] = x + ip.alpha[k];
        }
        ip.eps_p += deps;
        if self.fs > 0.0 && ip.eps_p >= self.fs {
            ip.failed = true;
            ip.sigma = [0.0; 5];
        }
    }

    /// The return map of [`PlasticKinematic::update`] for `N` integration points at once, the
    /// lanes `on` (those whose trial stress lies outside the yield surface) iterated together
    /// under masks: the same bracket and Illinois secant steps per lane, each lane frozen when
    /// its own test stops it, so every lane ends with the bits of the scalar update (Simo &
    /// Hughes section 3.4; Cowper-Symonds factor 1 + (rate / C)^(1/P) of the LS-DYNA Theory
    /// Manual, material 3, per lane). `trial` is the elastic trial stress [xx, yy, xy], `d` the
    /// strain rate, `alpha` and `eps_p` the state before the step; lanes not `on` come back
    /// unspecified.
    #[inline(always)]
    pub fn return_map_lanes<const N: usize>(
        &self,
        on: [bool; N],
        trial: &[[f64; N]; 3],
        alpha: &[[f64; N]; 3],
        eps_p: &[f64; N],
        d: &[[f64; N]; 3],
        dt: f64,
    ) -> LaneReturn<N> {
        type Ln<const M: usize> = [f64; M];
        let s: Ln<N> = from_fn(|l| trial[0][l] - alpha[0][l] + trial[1][l] - alpha[1][l]);
        let dd: Ln<N> = from_fn(|l| trial[0][l] - alpha[0][l] - (trial[1][l] - alpha[1][l]));
        let t: Ln<N> = from_fn(|l| trial[2][l] - alpha[2][l]);
        let eq_of = |s: f64, dd: f64, t: f64| (0.25 * s * s + 0.75 * dd * dd + 3.0 * t * t).sqrt();
        let eq: Ln<N> = from_fn(|l| eq_of(s[l], dd[l], t[l]));
        let ep = self.hardening_modulus();
        let (hk, hi) = ((1.0 - self.beta) * ep, self.beta * ep);
        let viscoplastic = self.vp == 1.0;
        let r0: Ln<N> = from_fn(|l| {
            if viscoplastic || dt <= 0.0 || !on[l] {
                1.0
            } else {
                let (a, b, c) = (d[0][l], d[1][l], d[2][l]);
                self.rate_factor((a * a + b * b + 0.5 * c * c).sqrt())
            }
        });
        // radius(deps) of the scalar update, lane by lane; the rate factor only where needed.
        let radius = |deps: &Ln<N>, live: &[bool; N]| -> Ln<N> {
            from_fn(|l| {
                let r = if viscoplastic && dt > 0.0 {
                    if live[l] {
                        self.rate_factor(deps[l] / dt)
                    } else {
                        1.0
                    }
                } else {
                    r0[l]
                };
                r * (self.sigy + hi * (eps_p[l] + deps[l]))
            })
        };
        let g_mod = self.e / (2.0 * (1.0 + self.pr));
        let ka = self.e / (3.0 * (1.0 - self.pr)) + 2.0 * hk / 3.0;
        let kb = 2.0 * g_mod + 2.0 * hk / 3.0;
        let state = |g: &Ln<N>, live: &[bool; N]| {
            let s1: Ln<N> = from_fn(|l| s[l] / (1.0 + g[l] * ka));
            let d1: Ln<N> = from_fn(|l| dd[l] / (1.0 + g[l] * kb));
            let t1: Ln<N> = from_fn(|l| t[l] / (1.0 + g[l] * kb));
            let eq1: Ln<N> = from_fn(|l| eq_of(s1[l], d1[l], t1[l]));
            let deps: Ln<N> = from_fn(|l| 2.0 / 3.0 * g[l] * eq1[l]);
            let rad = radius(&deps, live);
            (s1, d1, t1, from_fn(|l| eq1[l] - rad[l]))
        };
        let sel = |m: &[bool; N], a: Ln<N>, b: Ln<N>| -> Ln<N> {
            from_fn(|l| if m[l] { a[l] } else { b[l] })
        };
        // Bracket the root of the consistency residual (positive at 0, decreasing in dgamma).
        let r_zero = radius(&[0.0; N], &on);
        let f0: Ln<N> = from_fn(|l| eq[l] - r_zero[l]);
        let (mut lo_g, mut lo_r) = ([0.0; N], f0);
        let mut hi_g: Ln<N> = from_fn(|l| 1.5 * f0[l] / ((3.0 * g_mod + ep) * eq[l]));
        let mut hi_r = state(&hi_g, &on).3;
        let mut guard = [0u32; N];
        loop {
            let grow: [bool; N] = from_fn(|l| on[l] && hi_r[l] > 0.0 && guard[l] < 200);
            if !grow.iter().any(|&b| b) {
                break;
            }
            lo_g = sel(&grow, hi_g, lo_g);
            lo_r = sel(&grow, hi_r, lo_r);
            hi_g = sel(&grow, from_fn(|l| hi_g[l] * 2.0), hi_g);
            hi_r = sel(&grow, state(&hi_g, &grow).3, hi_r);
            for l in 0..N {
                guard[l] += u32::from(grow[l]);
            }
        }
        let tol = 1e-13 * self.sigy;
        let mut g = hi_g;
        let mut side = [0i8; N];
        let mut live = on;
        for _ in 0..200 {
            if !live.iter().any(|&b| b) {
                break;
            }
            let gn: Ln<N> =
                from_fn(|l| (lo_g[l] * hi_r[l] - hi_g[l] * lo_r[l]) / (hi_r[l] - lo_r[l]));
            g = sel(&live, gn, g);
            let r = state(&g, &live).3;
            for l in 0..N {
                if !live[l] {
                    continue;
                }
                if r[l].abs() <= tol || (hi_g[l] - lo_g[l]).abs() <= 1e-15 * hi_g[l] {
                    live[l] = false;
                } else if r[l] > 0.0 {
                    (lo_g[l], lo_r[l]) = (g[l], r[l]);
                    if side[l] == 1 {
                        hi_r[l] *= 0.5;
                    }
                    side[l] = 1;
                } else {
                    (hi_g[l], hi_r[l]) = (g[l], r[l]);
                    if side[l] == -1 {
                        lo_r[l] *= 0.5;
                    }
                    side[l] = -1;
                }
            }
        }
        let (s1, d1, t1, _) = state(&g, &[false; N]);
        let xi: [Ln<N>; 3] = [
            from_fn(|l| 0.5 * (s1[l] + d1[l])),
            from_fn(|l| 0.5 * (s1[l] - d1[l])),
            t1,
        ];
        let deps: Ln<N> = from_fn(|l| 2.0 / 3.0 * g[l] * eq_of(s1[l], d1[l], t1[l]));
        // Back stress as in the scalar update: dalpha = 2/3 H_k dgamma xi (Prager).
        let alpha1: [Ln<N>; 3] =
            from_fn(|k| from_fn(|l| alpha[k][l] + 2.0 / 3.0 * hk * g[l] * xi[k][l]));
        let sigma: [Ln<N>; 3] = from_fn(|k| from_fn(|l| xi[k][l] + alpha1[k][l]));
        let eps1: Ln<N> = from_fn(|l| eps_p[l] + deps[l]);
        let failed = from_fn(|l| self.fs > 0.0 && eps1[l] >= self.fs);
        LaneReturn {
            sigma,
            alpha: alpha1,
            eps_p: eps1,
            failed,
        }
    }
}

/// What [`PlasticKinematic::return_map_lanes`] gives per lane: in-plane stress [xx, yy, xy] in
/// Pa (before any failure zeroes it), back stress in Pa, effective plastic strain, failed.
pub struct LaneReturn<const N: usize> {
    /// In-plane stress in Pa.
    pub sigma: [[f64; N]; 3],
    /// Back stress in Pa.
    pub alpha: [[f64; N]; 3],
    /// Effective plastic strain.
    pub eps_p: [f64; N],
    /// The effective plastic strain reached FS.
    pub failed: [bool; N],
}
