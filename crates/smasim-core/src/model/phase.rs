//! Phase kinetics: martensite fraction ξ against the stress-shifted effective temperatures
//! u_A = T − σ/C_A and u_M = T − σ/C_M (kelvin). Rate forms dξ/dt = −p·max(du_A/dt, 0) − q·min(du_M/dt, 0),
//! which need no reversal memory and give minor loops as scaled copies of the major loop [PHYSICS §2].

use crate::model::material::Material;

/// Ikuta's default steepness κ: the 4.3 % / 95.7 % points fall on the start/finish temperatures.
pub const IKUTA_KAPPA: f64 = 6.2;

/// Which kinetic law relates ξ to the effective temperatures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KineticsKind {
    /// Ikuta's logistic law with steepness κ (default 6.2) [Ikuta, Tsukamoto & Hirose 1991].
    Ikuta { kappa: f64 },
    /// Tanaka's exponential law with 1 % / 99 % at the start/finish temperatures [Tanaka 1986].
    Tanaka,
}

/// Transformation temperatures and law, precomputed for the hot loop (K, 1/K).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinetics {
    kind: KineticsKind,
    a_s: f64,
    a_f: f64,
    m_s: f64,
    m_f: f64,
    /// Logistic steepness k_A = κ/(A_f − A_s) or Tanaka a_A = ln(0.01)/(A_s − A_f), 1/K.
    k_a: f64,
    /// Logistic steepness k_M = κ/(M_s − M_f) or Tanaka a_M = ln(0.01)/(M_s − M_f) (negative), 1/K.
    k_m: f64,
    mid_a: f64,
    mid_m: f64,
}

/// Sensitivities of the rate form at one state: dξ/dt = −p·max(u̇_A, 0) − q·min(u̇_M, 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// −∂ξ/∂u_A on the heating branch through the current state, 1/K (≥ 0).
    pub heating: f64,
    /// −∂ξ/∂u_M on the cooling branch through the current state, 1/K (≥ 0).
    pub cooling: f64,
}

impl Kinetics {
    /// Precomputes the law for a material's zero-stress transformation temperatures.
    pub fn new(kind: KineticsKind, m: &Material) -> Self {
        let (k_a, k_m) = match kind {
            KineticsKind::Ikuta { kappa } => (
                kappa / (m.austenite_finish - m.austenite_start),
                kappa / (m.martensite_start - m.martensite_finish),
            ),
            KineticsKind::Tanaka => (
                0.01f64.ln() / (m.austenite_start - m.austenite_finish),
                0.01f64.ln() / (m.martensite_start - m.martensite_finish),
            ),
        };
        Kinetics {
            kind,
            a_s: m.austenite_start,
            a_f: m.austenite_finish,
            m_s: m.martensite_start,
            m_f: m.martensite_finish,
            k_a,
            k_m,
            mid_a: 0.5 * (m.austenite_start + m.austenite_finish),
            mid_m: 0.5 * (m.martensite_start + m.martensite_finish),
        }
    }

    /// The law in use.
    pub fn kind(&self) -> KineticsKind {
        self.kind
    }

    /// Major heating branch ξ = F_A(u_A).
    /// Ikuta: F_A = 1/(1 + exp[k_A (u − (A_s + A_f)/2)]); Tanaka: exp[a_A (A_s − u)] for u > A_s, else 1.
    pub fn heating_branch(&self, u: f64) -> f64 {
        match self.kind {
            KineticsKind::Ikuta { .. } => logistic(self.k_a * (u - self.mid_a)),
            KineticsKind::Tanaka => {
                if u <= self.a_s {
                    1.0
                } else {
                    (self.k_a * (self.a_s - u)).exp()
                }
            }
        }
    }

    /// Major cooling branch ξ = F_M(u_M).
    /// Ikuta: F_M = 1/(1 + exp[k_M (u − (M_s + M_f)/2)]); Tanaka: 1 − exp[a_M (M_s − u)] for u < M_s, else 0.
    pub fn cooling_branch(&self, u: f64) -> f64 {
        match self.kind {
            KineticsKind::Ikuta { .. } => logistic(self.k_m * (u - self.mid_m)),
            KineticsKind::Tanaka => {
                if u >= self.m_s {
                    0.0
                } else {
                    1.0 - (self.k_m * (self.m_s - u)).exp()
                }
            }
        }
    }

    /// Heating minor branch anchored at a reversal (u_r, ξ_r): ξ = ξ_r F_A(u)/F_A(u_r) [PHYSICS §2, Madill].
    pub fn heating_from(&self, u_r: f64, xi_r: f64, u: f64) -> f64 {
        xi_r * self.heating_branch(u) / self.heating_branch(u_r)
    }

    /// Cooling minor branch anchored at (u_r, ξ_r): ξ = 1 − (1 − ξ_r)(1 − F_M(u))/(1 − F_M(u_r)) [PHYSICS §2].
    pub fn cooling_from(&self, u_r: f64, xi_r: f64, u: f64) -> f64 {
        1.0 - (1.0 - xi_r) * (1.0 - self.cooling_branch(u)) / (1.0 - self.cooling_branch(u_r))
    }

    /// Rate-form sensitivities at (u_A, u_M, ξ) [PHYSICS §2, derived]:
    /// Ikuta p = k_A (1 − F_A(u_A)) ξ, q = k_M F_M(u_M) (1 − ξ); Tanaka p = a_A ξ [u_A > A_s], q = −a_M (1 − ξ) [u_M < M_s].
    #[inline]
    pub fn rates(&self, u_a: f64, u_m: f64, xi: f64) -> Rates {
        let xi = xi.clamp(0.0, 1.0);
        match self.kind {
            KineticsKind::Ikuta { .. } => Rates {
                heating: self.k_a * (1.0 - logistic(self.k_a * (u_a - self.mid_a))) * xi,
                cooling: self.k_m * logistic(self.k_m * (u_m - self.mid_m)) * (1.0 - xi),
            },
            KineticsKind::Tanaka => Rates {
                heating: if u_a > self.a_s { self.k_a * xi } else { 0.0 },
                cooling: if u_m < self.m_s {
                    -self.k_m * (1.0 - xi)
                } else {
                    0.0
                },
            },
        }
    }

    /// Zero-stress finish temperatures (A_f, M_f), K.
    pub fn finish_temperatures(&self) -> (f64, f64) {
        (self.a_f, self.m_f)
    }
}

/// Logistic 1/(1 + eˣ), evaluated without overflow.
#[inline]
pub fn logistic(x: f64) -> f64 {
    if x >= 0.0 {
        let e = (-x).exp();
        e / (1.0 + e)
    } else {
        1.0 / (1.0 + x.exp())
    }
}
