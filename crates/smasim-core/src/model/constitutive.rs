//! Stress–strain law SS(ε, ξ) of one fibre, Pa: Ikuta's parallel (iso-strain) sublayers of linear
//! austenite and trilinear martensite (default), or series (iso-stress) sublayers; or the
//! transformation-strain law, σ = (ε − ε_t)/c(ξ) with a transformation strain ε_t that the
//! martensite carries (Lagoudas' H_cur(σ) for martensite formed under stress, detwinning of twinned
//! martensite, kept on unloading) [PHYSICS §3.6]; a slack fibre (ε ≤ 0) carries nothing [PHYSICS §3].
//!
//! Each law is one file of `model/constitutive/` implementing [`StressStrainLaw`] over the phases'
//! curves ([`Moduli`]), and one line of `stress_strain_laws!`'s registry below, which names it for
//! `[simulation] sublayers`.

use crate::model::material::Material;

mod parallel;
mod series;
mod transformation;

pub use parallel::Parallel;
pub use series::Series;
pub use transformation::Transformation;

/// Fibre stress and its partial derivatives at one (ε, ξ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StressState {
    /// Tensile stress σ, Pa.
    pub stress: f64,
    /// ∂σ/∂ε, Pa.
    pub dstress_dstrain: f64,
    /// ∂σ/∂ξ as martensite forms (ξ̇ > 0), Pa; with the transformation-strain law it includes the
    /// transformation strain the new martensite carries, ∂σ/∂ξ + ∂σ/∂ε_t H(σ).
    pub dstress_dxi: f64,
    /// ∂σ/∂ξ as martensite reverts (ξ̇ < 0), Pa; the transformation-strain law recovers ε_t in
    /// proportion, ∂σ/∂ξ + ∂σ/∂ε_t ε_t/ξ. Equal to `dstress_dxi` for the sublayer laws.
    pub dstress_dxi_reverse: f64,
}

impl StressState {
    /// Both directions' ∂σ/∂ξ equal (the sublayer laws).
    const fn symmetric(stress: f64, dstress_dstrain: f64, dstress_dxi: f64) -> Self {
        StressState {
            stress,
            dstress_dstrain,
            dstress_dxi,
            dstress_dxi_reverse: dstress_dxi,
        }
    }
}

/// What forming and reverting martensite carry at one state of the transformation-strain law
/// [PHYSICS §3.6]: ε̇_t = H ξ̇₊ + r ξ̇₋ without detwinning ([`Manifold`] has the lumped engine's whole rate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrainRates {
    /// H(σ), the transformation strain that martensite formed now carries, –.
    pub forming: f64,
    /// r = ε_t/ξ, the strain per unit martensite that reverting martensite gives back, –.
    pub reverting: f64,
}

/// The rates of ε_t about the detwinning manifold ε_t = ξ D(σ) at one state (ξ̇, σ̇ given)
/// [PHYSICS §3.6], s⁻¹; the gap x = ξ D(σ) − ε_t, –. On the manifold (ε_t/ξ = D) the law below it
/// (ε_t holds) moves ε_t at `below` = H ξ̇₊ + D ξ̇₋, the law above it (detwinning) at `above` =
/// `below` + ξ D′ σ̇₊, and the manifold itself moves at `along` = d(ξD)/dt = D ξ̇ + ξ D′ σ̇; off
/// it, ε_t moves at `off` = H ξ̇₊ + (ε_t/ξ) ξ̇₋ + θ ξ D′ σ̇₊, θ the weight of the maximum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Manifold {
    pub gap: f64,
    pub below: f64,
    pub above: f64,
    pub along: f64,
    pub off: f64,
}

impl Manifold {
    /// Filippov's sliding condition [Filippov 1988]: both sides carry the state onto the manifold,
    /// below < along ≤ above, with a margin of 1e-9 of the rates; then the martensite detwins in
    /// step with it (ε̇_t = `along`) and the gap holds.
    pub fn attracts(&self) -> bool {
        let margin = self.margin();
        self.below + margin < self.along && self.along <= self.above + margin
    }

    /// Whether either side carries the state off the manifold (along < below: ε_t holds while ξD
    /// falls, an unloading; along > above: ε_t outruns ξD, martensite formed with H > D).
    pub fn releases(&self) -> bool {
        let margin = self.margin();
        self.along < self.below - margin || self.along > self.above + margin
    }

    /// The margin of both tests, 1e-9 of the rates (1/s).
    fn margin(&self) -> f64 {
        1e-9 * (self.below.abs() + self.above.abs() + self.along.abs())
    }
}

/// The phases' curves that every stress–strain law is built from, SI: linear austenite, trilinear
/// martensite, Lagoudas' H(σ) and the detwinning strain D(σ) of a material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moduli {
    /// Austenite modulus E_A, Pa.
    pub e_a: f64,
    /// Martensite modulus E_M, Pa.
    pub e_m: f64,
    /// Detwinning stress σ_y, Pa.
    pub sigma_y: f64,
    /// Plateau modulus E_T, Pa.
    pub e_t: f64,
    /// Transformation (plateau) strain ε_L, –.
    pub eps_l: f64,
    /// Detwinned modulus E_D, Pa.
    pub e_d: f64,
    /// Saturated transformation strain H_sat, –.
    pub h_sat: f64,
    /// Orientation stress σ_H, Pa.
    pub sigma_h: f64,
    /// Rounding width w of the transformation-strain law's max(ε_t, ξ D(σ)) per unit martensite, –:
    /// 0 (the default) is the exact maximum, whose switch to detwinning the simulator follows as a
    /// sliding mode [PHYSICS §3.6]; a width > 0 rounds it over ξ w instead (a reference for the
    /// w → 0 limit: the rounding's layer is stiff, about θ(1 − θ) D′ σ̇ / w).
    pub width: f64,
}

impl Moduli {
    /// The curves of a material.
    pub fn new(m: &Material) -> Self {
        Moduli {
            e_a: m.austenite_modulus,
            e_m: m.martensite_modulus,
            sigma_y: m.detwinning_stress,
            e_t: m.plateau_modulus,
            eps_l: m.transformation_strain,
            e_d: m.detwinned_modulus,
            h_sat: m.transformation_strain_max,
            sigma_h: m.orientation_stress,
            width: 0.0,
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

    /// Martensite strain at stress σ ≥ 0 (inverse of the trilinear branch) and its slope dε/dσ.
    #[inline]
    pub fn martensite_strain(&self, sigma: f64) -> (f64, f64) {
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

    /// Lagoudas' H_cur(σ) = H_sat (1 − exp(−σ/σ_H)) for σ > 0 (else 0) and its slope dH/dσ, –, 1/Pa
    /// [Lagoudas et al. 2012, Int. J. Plasticity 32–33, eq. 15, with H_min = 0].
    #[inline]
    pub fn orientation(&self, sigma: f64) -> (f64, f64) {
        if sigma <= 0.0 {
            return (0.0, 0.0);
        }
        let e = (-sigma / self.sigma_h).exp();
        (self.h_sat * (1.0 - e), self.h_sat * e / self.sigma_h)
    }

    /// Detwinning strain of twinned martensite D(σ) = ε_M(σ) − σ/E_M (the trilinear curve less its
    /// elastic part: 0 below σ_y) and its slope dD/dσ, –, 1/Pa [PHYSICS §3.6].
    #[inline]
    pub fn detwinning(&self, sigma: f64) -> (f64, f64) {
        if sigma <= self.sigma_y {
            return (0.0, 0.0);
        }
        let (eps, slope) = self.martensite_strain(sigma);
        (eps - sigma / self.e_m, (slope - 1.0 / self.e_m).max(0.0))
    }

    /// The transformation strain of a state at rest that formed at stress σ with fraction ξ:
    /// ε_t = ξ max(H(σ), D(σ)) (a wire cooled under its load), –.
    #[inline]
    pub fn formed_strain(&self, sigma: f64, xi: f64) -> f64 {
        xi * self.orientation(sigma).0.max(self.detwinning(sigma).0)
    }
}

/// A stress–strain law: the fibre stress of a strain at a state, its inverse, and whether the law
/// carries the integrated transformation strain ε_t (the state the simulator integrates, the
/// detwinned share of the resistivity) [PHYSICS §3, §3.6]. Each law lives in its own file of
/// `model/constitutive/` and is listed once in `stress_strain_laws!`'s registry below.
pub trait StressStrainLaw {
    /// SS(ε, ξ) with its partial derivatives, Pa (ε ≤ 0 carries nothing); on a law with ε_t, the
    /// martensite formed under the present stress.
    fn stress(&self, m: &Moduli, eps: f64, xi: f64) -> StressState;

    /// Strain at which the fibre carries stress σ at fraction ξ (inverse of SS in ε; σ ≤ 0 gives 0), –.
    fn strain_at(&self, m: &Moduli, sigma: f64, xi: f64) -> f64;

    /// SS(ε, ξ, ε_t) at a state that carries the transformation strain ε_t (a NaN ε_t is martensite
    /// formed under the present stress); a law without ε_t ignores it.
    #[inline]
    fn stress_with(&self, m: &Moduli, eps: f64, xi: f64, eps_t: f64) -> StressState {
        let _ = eps_t;
        self.stress(m, eps, xi)
    }

    /// Strain at stress σ, fraction ξ and transformation strain ε_t (the inverse of
    /// [`StressStrainLaw::stress_with`]), –; a law without ε_t ignores it.
    #[inline]
    fn strain_with(&self, m: &Moduli, sigma: f64, xi: f64, eps_t: f64) -> f64 {
        let _ = eps_t;
        self.strain_at(m, sigma, xi)
    }

    /// Whether the martensite carries an integrated transformation strain ε_t (and so an oriented,
    /// detwinned share) [PHYSICS §3.6].
    #[inline]
    fn carries_transformation_strain(&self) -> bool {
        false
    }
}

/// The registry of stress–strain laws: one line per law, `Variant = "config name" => file::Type,`
/// with a doc comment (and `#[default]` on the default law). It generates [`Sublayers`], the choice
/// with its names, which dispatches statically to the file's type: a unit struct implementing
/// [`StressStrainLaw`].
macro_rules! stress_strain_laws {
    ($( $(#[$attr:meta])* $name:ident = $key:literal => $ty:path, )*) => {
        /// Which stress–strain law shares the load between the phases (`[simulation] sublayers`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub enum Sublayers {
            $( $(#[$attr])* $name, )*
        }

        impl Sublayers {
            /// The configuration names of the laws, in registry order.
            pub const NAMES: &'static [&'static str] = &[$($key),*];

            /// The law of a configuration name.
            pub fn from_name(name: &str) -> Option<Self> {
                match name {
                    $( $key => Some(Sublayers::$name), )*
                    _ => None,
                }
            }

            /// The law's configuration name.
            pub fn name(&self) -> &'static str {
                match self {
                    $( Sublayers::$name => $key, )*
                }
            }
        }

        impl StressStrainLaw for Sublayers {
            #[inline]
            fn stress(&self, m: &Moduli, eps: f64, xi: f64) -> StressState {
                match self { $( Sublayers::$name => $ty.stress(m, eps, xi), )* }
            }
            #[inline]
            fn strain_at(&self, m: &Moduli, sigma: f64, xi: f64) -> f64 {
                match self { $( Sublayers::$name => $ty.strain_at(m, sigma, xi), )* }
            }
            #[inline]
            fn stress_with(&self, m: &Moduli, eps: f64, xi: f64, eps_t: f64) -> StressState {
                match self { $( Sublayers::$name => $ty.stress_with(m, eps, xi, eps_t), )* }
            }
            #[inline]
            fn strain_with(&self, m: &Moduli, sigma: f64, xi: f64, eps_t: f64) -> f64 {
                match self { $( Sublayers::$name => $ty.strain_with(m, sigma, xi, eps_t), )* }
            }
            #[inline]
            fn carries_transformation_strain(&self) -> bool {
                match self { $( Sublayers::$name => $ty.carries_transformation_strain(), )* }
            }
        }
    };
}

stress_strain_laws! {
    /// Same strain, stresses add by fraction: σ = (1 − ξ) σ_A(ε) + ξ σ_M(ε) [Ikuta 1991].
    #[default]
    Parallel = "parallel" => parallel::Parallel,
    /// Same stress, strains add by fraction: ε = (1 − ξ) ε_A(σ) + ξ ε_M(σ) [PHYSICS §3].
    Series = "series" => series::Series,
    /// Transformation-strain law: ε = c(ξ) σ + τ, c = (1 − ξ)/E_A + ξ/E_M, τ = max(ε_t, ξ D(σ)),
    /// with the state ε_t formed at H(σ) = H_sat (1 − exp(−σ/σ_H)) [Lagoudas 2012] and the detwinning
    /// strain D(σ) of the trilinear curve [PHYSICS §3.6].
    Transformation = "transformation" => transformation::Transformation,
}

/// A stress–strain law with the curves of a material, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constitutive {
    sublayers: Sublayers,
    moduli: Moduli,
}

impl Constitutive {
    /// Parallel sublayers with the moduli and detwinning parameters of a material.
    pub fn new(m: &Material) -> Self {
        Self::with_sublayers(m, Sublayers::Parallel)
    }

    /// The chosen law with the moduli and detwinning parameters of a material.
    pub fn with_sublayers(m: &Material, sublayers: Sublayers) -> Self {
        Constitutive {
            sublayers,
            moduli: Moduli::new(m),
        }
    }

    /// The law with the transformation-strain law's maximum rounded over ξ w (0: exact, the
    /// default; [`Moduli::width`]).
    pub fn with_detwinning_width(mut self, width: f64) -> Self {
        self.moduli.width = width;
        self
    }

    /// The law's kind.
    pub fn sublayers(&self) -> Sublayers {
        self.sublayers
    }

    /// The phases' curves the law is built from.
    pub fn moduli(&self) -> &Moduli {
        &self.moduli
    }

    /// Whether the law carries an integrated transformation strain ε_t [PHYSICS §3.6].
    #[inline]
    pub fn carries_transformation_strain(&self) -> bool {
        self.sublayers.carries_transformation_strain()
    }

    /// Austenite σ_A = E_A ε for ε > 0, else 0; returns (σ, dσ/dε).
    #[inline]
    pub fn austenite(&self, eps: f64) -> (f64, f64) {
        self.moduli.austenite(eps)
    }

    /// Trilinear martensite: E_M ε to ε_y = σ_y/E_M, then slope E_T to ε_y + ε_L, then slope E_D; (σ, dσ/dε).
    #[inline]
    pub fn martensite(&self, eps: f64) -> (f64, f64) {
        self.moduli.martensite(eps)
    }

    /// SS(ε, ξ) with its partial derivatives ([`StressStrainLaw::stress`] of the chosen law).
    #[inline]
    pub fn stress(&self, eps: f64, xi: f64) -> StressState {
        self.sublayers.stress(&self.moduli, eps, xi)
    }

    /// SS(ε, ξ, ε_t): the law at a state that carries the transformation strain ε_t (the
    /// transformation-strain law's state; the sublayer laws ignore it; a NaN ε_t is martensite formed
    /// under the present stress, [`Constitutive::stress`]) [PHYSICS §3.6].
    #[inline]
    pub fn stress_with(&self, eps: f64, xi: f64, eps_t: f64) -> StressState {
        self.sublayers.stress_with(&self.moduli, eps, xi, eps_t)
    }

    /// Lagoudas' H_cur(σ) and its slope dH/dσ, –, 1/Pa ([`Moduli::orientation`]).
    #[inline]
    pub fn orientation(&self, sigma: f64) -> (f64, f64) {
        self.moduli.orientation(sigma)
    }

    /// Detwinning strain D(σ) and its slope dD/dσ, –, 1/Pa ([`Moduli::detwinning`]).
    #[inline]
    pub fn detwinning(&self, sigma: f64) -> (f64, f64) {
        self.moduli.detwinning(sigma)
    }

    /// The transformation-strain law at a state (ε, ξ, ε_t), whatever law is chosen [PHYSICS §3.6]:
    /// ε = c(ξ) σ + smax(ε_t, ξ D(σ)) solved for σ, with its partial derivatives.
    pub fn transformation_stress(&self, eps: f64, xi: f64, eps_t: f64) -> StressState {
        transformation::stress_at(&self.moduli, eps, xi, eps_t)
    }

    /// What forming and reverting martensite carry at a state (ε, ξ, ε_t) carrying stress σ
    /// [PHYSICS §3.6]: H(σ) and ε_t/ξ ([`StrainRates`]; with detwinning, [`Constitutive::manifold`]).
    pub fn strain_rates(&self, sigma: f64, xi: f64, eps_t: f64) -> StrainRates {
        transformation::strain_rates(&self.moduli, sigma, xi, eps_t)
    }

    /// The rates of ε_t about the detwinning manifold at a state moving at (ξ̇, σ̇) (1/s, Pa/s)
    /// [PHYSICS §3.6] ([`Manifold`]).
    pub fn manifold(&self, sigma: f64, xi: f64, eps_t: f64, dxi: f64, dsigma: f64) -> Manifold {
        transformation::manifold(&self.moduli, sigma, xi, eps_t, dxi, dsigma)
    }

    /// The orientation of the martensite at a state, (τ/ξ)/H_sat ∈ [0, 1] with τ = smax(ε_t, ξ D(σ)):
    /// its detwinned share, for the resistivity [PHYSICS §1] (0 at ξ = 0).
    pub fn orientation_share(&self, sigma: f64, xi: f64, eps_t: f64) -> f64 {
        transformation::orientation_share(&self.moduli, sigma, xi, eps_t)
    }

    /// The transformation strain of a state at rest that formed at stress σ with fraction ξ:
    /// ε_t = ξ max(H(σ), D(σ)) (a wire cooled under its load), –.
    pub fn formed_strain(&self, sigma: f64, xi: f64) -> f64 {
        self.moduli.formed_strain(sigma, xi)
    }

    /// Martensite strain at stress σ ≥ 0: the inverse of the trilinear branch, –.
    pub fn martensite_strain_of(&self, sigma: f64) -> f64 {
        self.moduli.martensite_strain(sigma.max(0.0)).0
    }

    /// Strain at which the fibre carries stress σ at fraction ξ with transformation strain ε_t, –:
    /// the transformation-strain law's ε = c(ξ) σ + smax(ε_t, ξ D(σ)) [PHYSICS §3.6] (the inverse of
    /// [`Constitutive::transformation_stress`]); the sublayer laws ignore ε_t ([`Constitutive::strain_at`]).
    pub fn strain_with(&self, sigma: f64, xi: f64, eps_t: f64) -> f64 {
        self.sublayers.strain_with(&self.moduli, sigma, xi, eps_t)
    }

    /// Strain at which the fibre carries stress σ at fraction ξ (inverse of SS in ε; σ ≤ 0 gives 0).
    pub fn strain_at(&self, sigma: f64, xi: f64) -> f64 {
        self.sublayers.strain_at(&self.moduli, sigma, xi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_models::flexinol_lt;

    #[test]
    fn the_registry_names_each_law_once() {
        assert_eq!(Sublayers::NAMES, ["parallel", "series", "transformation"]);
        for name in Sublayers::NAMES {
            let law = Sublayers::from_name(name).expect("a registered name");
            assert_eq!(law.name(), *name);
            assert_eq!(
                law.carries_transformation_strain(),
                *name == "transformation"
            );
        }
        assert_eq!(Sublayers::from_name("voigt"), None);
        assert_eq!(Sublayers::default(), Sublayers::Parallel);
    }

    #[test]
    fn each_laws_strain_inverts_its_stress() {
        let m = flexinol_lt();
        for name in Sublayers::NAMES {
            let law = Constitutive::with_sublayers(&m, Sublayers::from_name(name).unwrap());
            for (sigma, xi) in [(20e6, 0.0), (80e6, 0.5), (150e6, 1.0), (300e6, 0.3)] {
                let eps = law.strain_at(sigma, xi);
                let back = law.stress(eps, xi).stress;
                assert!(
                    (back - sigma).abs() < 1e-6 * sigma,
                    "{name}: {back} vs {sigma}"
                );
            }
            assert_eq!(law.strain_at(-1e6, 0.5), 0.0);
            assert_eq!(law.stress(-0.01, 0.5).stress, 0.0);
        }
    }
}
