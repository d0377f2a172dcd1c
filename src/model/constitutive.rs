//! Stress–strain law SS(ε, ξ) of one fibre: Ikuta's parallel (iso-strain) sublayers of linear
//! austenite and trilinear martensite; a slack fibre (ε ≤ 0) carries nothing [PHYSICS §3]. Pa.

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

/// The parallel-sublayer law with its moduli, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constitutive {
    e_a: f64,
    e_m: f64,
    sigma_y: f64,
    e_t: f64,
    eps_l: f64,
    e_d: f64,
}

impl Constitutive {
    /// Takes the moduli and detwinning parameters of a material.
    pub fn new(m: &Material) -> Self {
        Constitutive {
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

    /// SS(ε, ξ) = (1 − ξ) σ_A(ε) + ξ σ_M(ε) with its partial derivatives [PHYSICS §3, Ikuta 1991].
    #[inline]
    pub fn stress(&self, eps: f64, xi: f64) -> StressState {
        let (sa, da) = self.austenite(eps);
        let (sm, dm) = self.martensite(eps);
        StressState {
            stress: (1.0 - xi) * sa + xi * sm,
            dstress_dstrain: (1.0 - xi) * da + xi * dm,
            dstress_dxi: sm - sa,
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
