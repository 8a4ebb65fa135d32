//! `*MAT_PLASTIC_KINEMATIC` (LS-DYNA MAT_003): bilinear elastic-plastic with mixed kinematic /
//! isotropic hardening (BETA), Cowper-Symonds rate scaling (SRC, SRP, VP) and failure strain FS.
//!
//! Plane-stress return mapping after Simo & Taylor (1986) / Simo & Hughes, *Computational
//! Inelasticity* §3.4: in the basis (s = xi_xx + xi_yy, d = xi_xx - xi_yy, xi_xy), where the
//! plane-stress elasticity and the von Mises projection are both diagonal, the updated relative
//! stress is the trial one scaled component-wise by 1 / (1 + dgamma * k_i); the scalar consistency
//! condition is solved for dgamma by a bracketed secant (Illinois) iteration.

use super::{IpState, plane_stress_increment};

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
}
