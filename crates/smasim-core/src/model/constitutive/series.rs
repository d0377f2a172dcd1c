//! Series (iso-stress) sublayers: ε = (1 − ξ) σ/E_A + ξ ε_M(σ) [PHYSICS §3], Pa.

use super::{Moduli, StressState, StressStrainLaw};

/// Same stress in both phases, strains add by fraction [PHYSICS §3].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Series;

impl StressStrainLaw for Series {
    /// σ solving ε = (1 − ξ) σ/E_A + ξ ε_M(σ), with ∂σ/∂ε = 1/((1 − ξ)/E_A + ξ/σ_M′) and
    /// ∂σ/∂ξ = −(ε_M(σ) − σ/E_A) ∂σ/∂ε by implicit differentiation [PHYSICS §3]. ε(σ) is piecewise
    /// linear and increasing in σ, so σ follows exactly segment by segment.
    #[inline]
    fn stress(&self, m: &Moduli, eps: f64, xi: f64) -> StressState {
        if eps <= 0.0 {
            return StressState::symmetric(0.0, 0.0, 0.0);
        }
        let strain_at = |sigma: f64| (1.0 - xi) * sigma / m.e_a + xi * m.martensite_strain(sigma).0;
        let knots = [0.0, m.sigma_y, m.sigma_y + m.e_t * m.eps_l];
        // the segment [knots[k], knots[k + 1]) holding ε; the last one is unbounded
        let k = (1..knots.len())
            .rev()
            .find(|&k| eps > strain_at(knots[k]))
            .unwrap_or(0);
        let lo = knots[k];
        let compliance = (1.0 - xi) / m.e_a + xi * m.martensite_strain(lo + 1e-9 * (1.0 + lo)).1;
        let sigma = lo + (eps - strain_at(lo)) / compliance;
        let de = 1.0 / compliance;
        StressState::symmetric(
            sigma,
            de,
            -(m.martensite_strain(sigma).0 - sigma / m.e_a) * de,
        )
    }

    /// Same stress in both sublayers: ε = (1 − ξ) σ/E_A + ξ ε_M(σ) [PHYSICS §3] (σ ≤ 0 gives 0).
    fn strain_at(&self, m: &Moduli, sigma: f64, xi: f64) -> f64 {
        if sigma <= 0.0 {
            return 0.0;
        }
        (1.0 - xi) * sigma / m.e_a + xi * m.martensite_strain(sigma).0
    }
}
