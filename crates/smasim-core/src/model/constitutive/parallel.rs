//! Ikuta's parallel (iso-strain) sublayers: σ = (1 − ξ) σ_A(ε) + ξ σ_M(ε) [Ikuta 1991], Pa.

use super::{Moduli, StressState, StressStrainLaw};

/// Same strain in both phases, stresses add by fraction [Ikuta 1991].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Parallel;

impl StressStrainLaw for Parallel {
    /// σ = (1 − ξ) σ_A(ε) + ξ σ_M(ε), ∂σ/∂ε = (1 − ξ) σ_A′ + ξ σ_M′, ∂σ/∂ξ = σ_M − σ_A [Ikuta 1991].
    #[inline]
    fn stress(&self, m: &Moduli, eps: f64, xi: f64) -> StressState {
        let (sa, da) = m.austenite(eps);
        let (sm, dm) = m.martensite(eps);
        StressState::symmetric(
            (1.0 - xi) * sa + xi * sm,
            (1.0 - xi) * da + xi * dm,
            sm - sa,
        )
    }

    /// The inverse of SS in ε: SS is piecewise linear and increasing in ε, so walk its three
    /// segments (σ ≤ 0 gives 0).
    fn strain_at(&self, m: &Moduli, sigma: f64, xi: f64) -> f64 {
        if sigma <= 0.0 {
            return 0.0;
        }
        let eps_y = m.sigma_y / m.e_m;
        let eps_d = eps_y + m.eps_l;
        let mut lo = 0.0;
        for hi in [eps_y, eps_d, f64::INFINITY] {
            let s_lo = self.stress(m, lo, xi);
            let s_hi = if hi.is_finite() {
                self.stress(m, hi, xi).stress
            } else {
                f64::INFINITY
            };
            if sigma <= s_hi {
                let slope = self
                    .stress(m, 0.5 * (lo + hi.min(lo + 1.0)), xi)
                    .dstress_dstrain;
                return lo + (sigma - s_lo.stress) / slope;
            }
            lo = hi;
        }
        lo
    }
}
