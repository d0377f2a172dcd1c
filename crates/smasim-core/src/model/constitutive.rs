//! Stress–strain law SS(ε, ξ) of one fibre: Ikuta's parallel (iso-strain) sublayers of linear
//! austenite and trilinear martensite (default), or series (iso-stress) sublayers; a slack fibre
//! (ε ≤ 0) carries nothing [PHYSICS §3]. Pa.

use crate::model::material::Material;

/// Fibre stress and its partial derivatives at one (ε, ξ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StressState {
    /// Tensile stress σ, Pa.
    pub stress: f64,
    /// ∂σ/∂ε, Pa.
    pub dstress_dstrain: f64,
    /// ∂σ/∂ξ, Pa.
    pub dstress_dxi: f64,
}

/// How the austenite and martensite sublayers share the load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Sublayers {
    /// Same strain, stresses add by fraction: σ = (1 − ξ) σ_A(ε) + ξ σ_M(ε) [Ikuta 1991].
    #[default]
    Parallel,
    /// Same stress, strains add by fraction: ε = (1 − ξ) ε_A(σ) + ξ ε_M(σ) [PHYSICS §3].
    Series,
}

/// The sublayer law with its moduli, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constitutive {
    sublayers: Sublayers,
    e_a: f64,
    e_m: f64,
    sigma_y: f64,
    e_t: f64,
    eps_l: f64,
    e_d: f64,
}

impl Constitutive {
    /// Parallel sublayers with the moduli and detwinning parameters of a material.
    pub fn new(m: &Material) -> Self {
        Self::with_sublayers(m, Sublayers::Parallel)
    }

    /// The chosen sublayer law with the moduli and detwinning parameters of a material.
    pub fn with_sublayers(m: &Material, sublayers: Sublayers) -> Self {
        Constitutive {
            sublayers,
            e_a: m.austenite_modulus,
            e_m: m.martensite_modulus,
            sigma_y: m.detwinning_stress,
            e_t: m.plateau_modulus,
            eps_l: m.transformation_strain,
            e_d: m.detwinned_modulus,
        }
    }

    /// Austenite σ_A = E_A ε for ε > 0, else 0; returns (σ, dσ/dε).
    #[inline]
    pub fn austenite(&self, eps: f64) -> (f64, f64) {
        if eps <= 0.0 {
            (0.0, 0.0)
        } else {
            (self.e_a * eps, self.e_a)
        }
    }

    /// Trilinear martensite: E_M ε to ε_y = σ_y/E_M, then slope E_T to ε_y + ε_L, then slope E_D; (σ, dσ/dε).
    #[inline]
    pub fn martensite(&self, eps: f64) -> (f64, f64) {
        if eps <= 0.0 {
            return (0.0, 0.0);
        }
        let eps_y = self.sigma_y / self.e_m;
        if eps <= eps_y {
            return (self.e_m * eps, self.e_m);
        }
        let eps_d = eps_y + self.eps_l;
        if eps <= eps_d {
            return (self.sigma_y + self.e_t * (eps - eps_y), self.e_t);
        }
        (
            self.sigma_y + self.e_t * self.eps_l + self.e_d * (eps - eps_d),
            self.e_d,
        )
    }

    /// SS(ε, ξ) with its partial derivatives: parallel σ = (1 − ξ) σ_A(ε) + ξ σ_M(ε) [Ikuta 1991], or
    /// series, σ solving ε = (1 − ξ) σ/E_A + ξ ε_M(σ), with ∂σ/∂ε = 1/((1 − ξ)/E_A + ξ/σ_M′) and
    /// ∂σ/∂ξ = −(ε_M(σ) − σ/E_A) ∂σ/∂ε by implicit differentiation [PHYSICS §3].
    #[inline]
    pub fn stress(&self, eps: f64, xi: f64) -> StressState {
        match self.sublayers {
            Sublayers::Parallel => {
                let (sa, da) = self.austenite(eps);
                let (sm, dm) = self.martensite(eps);
                StressState {
                    stress: (1.0 - xi) * sa + xi * sm,
                    dstress_dstrain: (1.0 - xi) * da + xi * dm,
                    dstress_dxi: sm - sa,
                }
            }
            Sublayers::Series => self.series_stress(eps, xi),
        }
    }

    /// Martensite strain at stress σ ≥ 0: the inverse of the trilinear branch, –.
    pub fn martensite_strain_of(&self, sigma: f64) -> f64 {
        self.martensite_strain(sigma.max(0.0)).0
    }

    /// Martensite strain at stress σ ≥ 0 (inverse of the trilinear branch) and its slope dε/dσ.
    fn martensite_strain(&self, sigma: f64) -> (f64, f64) {
        let eps_y = self.sigma_y / self.e_m;
        let sigma_d = self.sigma_y + self.e_t * self.eps_l;
        if sigma <= self.sigma_y {
            (sigma / self.e_m, 1.0 / self.e_m)
        } else if sigma <= sigma_d {
            (eps_y + (sigma - self.sigma_y) / self.e_t, 1.0 / self.e_t)
        } else {
            (
                eps_y + self.eps_l + (sigma - sigma_d) / self.e_d,
                1.0 / self.e_d,
            )
        }
    }

    /// Series sublayers: ε(σ) = (1 − ξ) σ/E_A + ξ ε_M(σ) is piecewise linear and increasing in σ,
    /// so σ follows exactly segment by segment.
    fn series_stress(&self, eps: f64, xi: f64) -> StressState {
        if eps <= 0.0 {
            return StressState {
                stress: 0.0,
                dstress_dstrain: 0.0,
                dstress_dxi: 0.0,
            };
        }
        let strain_at =
            |sigma: f64| (1.0 - xi) * sigma / self.e_a + xi * self.martensite_strain(sigma).0;
        let knots = [0.0, self.sigma_y, self.sigma_y + self.e_t * self.eps_l];
        // the segment [knots[k], knots[k + 1]) holding ε; the last one is unbounded
        let k = (1..knots.len())
            .rev()
            .find(|&k| eps > strain_at(knots[k]))
            .unwrap_or(0);
        let lo = knots[k];
        let compliance =
            (1.0 - xi) / self.e_a + xi * self.martensite_strain(lo + 1e-9 * (1.0 + lo)).1;
        let sigma = lo + (eps - strain_at(lo)) / compliance;
        let de = 1.0 / compliance;
        StressState {
            stress: sigma,
            dstress_dstrain: de,
            dstress_dxi: -(self.martensite_strain(sigma).0 - sigma / self.e_a) * de,
        }
    }

    /// Strain at which the fibre carries stress σ at fraction ξ (inverse of SS in ε; σ ≤ 0 gives 0).
    pub fn strain_at(&self, sigma: f64, xi: f64) -> f64 {
        if sigma <= 0.0 {
            return 0.0;
        }
        // SS is piecewise linear and increasing in ε: walk the three segments.
        let eps_y = self.sigma_y / self.e_m;
        let eps_d = eps_y + self.eps_l;
        let mut lo = 0.0;
        for hi in [eps_y, eps_d, f64::INFINITY] {
            let s_lo = self.stress(lo, xi);
            let s_hi = if hi.is_finite() {
                self.stress(hi, xi).stress
            } else {
                f64::INFINITY
            };
            if sigma <= s_hi {
                let slope = self
                    .stress(0.5 * (lo + hi.min(lo + 1.0)), xi)
                    .dstress_dstrain;
                return lo + (sigma - s_lo.stress) / slope;
            }
            lo = hi;
        }
        lo
    }
}
