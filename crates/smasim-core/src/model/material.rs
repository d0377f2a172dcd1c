//! NiTi material parameters (all SI). Presets live as data files under `data/materials/`
//! and are parsed by the configuration layer; this module holds the numbers and their checks.

use crate::error::{check, Invalid};
use crate::units::{format_quantity, Dimension};

/// How a field's sign is checked.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Sign {
    Positive,
    NonNegative,
    Any,
}

/// The material's fields, written once: the struct, [`FIELDS`], [`Material::field`],
/// [`Material::field_mut`], [`Material::blank`] and the sign checks of [`Material::validate`]
/// all come from this list.
macro_rules! material {
    ($($(#[$doc:meta])* $field:ident: $dim:ident, $sign:ident;)*) => {
        /// A NiTi material: thermal, electrical, transformation and stress–strain parameters, SI units.
        #[derive(Debug, Clone, PartialEq)]
        pub struct Material {
            /// Preset name this material was built from (or "custom").
            pub name: String,
            $($(#[$doc])* pub $field: f64,)*
        }

        /// The material's fields with their dimensions, in declaration order: the one list that the
        /// configuration keys, the preset files and the optimiser's parameters read.
        pub const FIELDS: &[(&str, Dimension)] = &[$((stringify!($field), Dimension::$dim),)*];

        const SIGNS: &[Sign] = &[$(Sign::$sign,)*];

        impl Material {
            /// A material with every value NaN, to be filled field by field (and then validated).
            pub fn blank(name: &str) -> Material {
                Material {
                    name: name.to_string(),
                    $($field: f64::NAN,)*
                }
            }

            /// The field called `name` (one of [`FIELDS`]), to read or set.
            pub fn field_mut(&mut self, name: &str) -> Option<&mut f64> {
                match name {
                    $(stringify!($field) => Some(&mut self.$field),)*
                    _ => None,
                }
            }

            /// The value of the field called `name` (one of [`FIELDS`]), SI.
            pub fn field(&self, name: &str) -> Option<f64> {
                match name {
                    $(stringify!($field) => Some(self.$field),)*
                    _ => None,
                }
            }
        }
    };
}

material! {
    /// Mass density ρ, kg/m³.
    density: Density, Positive;
    /// Specific heat c_p, J/(kg·K).
    specific_heat: SpecificHeat, Positive;
    /// Latent heat of transformation ΔH, J/kg (released A→M, absorbed M→A).
    latent_heat: SpecificEnergy, NonNegative;
    /// Electrical resistivity of martensite ρ_M at the reference temperature, Ω·m.
    resistivity_martensite: Resistivity, Positive;
    /// Electrical resistivity of austenite ρ_A at the reference temperature, Ω·m.
    resistivity_austenite: Resistivity, Positive;
    /// Linear temperature coefficient of the austenite's resistivity α_A, 1/K
    /// (ρ_A(T) = ρ_A0 (1 + α_A (T − T0))).
    resistivity_temperature_coefficient: TemperatureCoefficient, Any;
    /// Linear temperature coefficient of the martensite's resistivities (twinned ρ_M and detwinned
    /// ρ_D) α_M, 1/K; a preset or configuration that leaves it out takes α_A.
    resistivity_temperature_coefficient_martensite: TemperatureCoefficient, Any;
    /// Reference temperature T0 of the resistivities, K.
    resistivity_reference_temperature: Temperature, Positive;
    /// Austenite start temperature A_s at zero stress, K.
    austenite_start: Temperature, Positive;
    /// Austenite finish temperature A_f at zero stress, K.
    austenite_finish: Temperature, Positive;
    /// Martensite start temperature M_s at zero stress, K.
    martensite_start: Temperature, Positive;
    /// Martensite finish temperature M_f at zero stress, K.
    martensite_finish: Temperature, Positive;
    /// Clausius–Clapeyron stress slope of the austenite start A_s (and, by default, finish) C_A, Pa/K.
    stress_slope_austenite: StressSlope, Positive;
    /// Clausius–Clapeyron stress slope of the martensite finish M_f (and, by default, start) C_M, Pa/K.
    stress_slope_martensite: StressSlope, Positive;
    /// Stress slope of the austenite finish C_Af, Pa/K: A_f(σ) = A_f + (σ − σ_ref)/C_Af; below C_A
    /// the heating band widens with stress [PHYSICS §2.1].
    stress_slope_austenite_finish: StressSlope, Positive;
    /// Stress slope of the martensite start C_Ms, Pa/K: M_s(σ) = M_s + (σ − σ_ref)/C_Ms; below C_M
    /// the cooling band widens with stress [PHYSICS §2.1].
    stress_slope_martensite_start: StressSlope, Positive;
    /// Young's modulus of austenite E_A, Pa.
    austenite_modulus: Pressure, Positive;
    /// Initial (twinned) Young's modulus of martensite E_M, Pa.
    martensite_modulus: Pressure, Positive;
    /// Detwinning (plateau start) stress of martensite σ_y, Pa.
    detwinning_stress: Pressure, Positive;
    /// Slope of the detwinning plateau E_T, Pa.
    plateau_modulus: Pressure, NonNegative;
    /// Transformation (plateau) strain ε_L, dimensionless.
    transformation_strain: Dimensionless, Any;
    /// Modulus of detwinned martensite beyond the plateau E_D, Pa.
    detwinned_modulus: Pressure, Positive;
    /// Thermal emissivity of the fibre surface, dimensionless.
    emissivity: Dimensionless, Any;
    /// Thermal conductivity, W/(m·K) (used to check the lumped Biot-number assumption).
    thermal_conductivity: ThermalConductivity, Positive;
    /// Saturated transformation strain H_sat of martensite formed under stress (transformation-strain
    /// law: H(σ) = H_sat (1 − exp(−σ/σ_H)) [Lagoudas 2012]), dimensionless.
    transformation_strain_max: Dimensionless, Positive;
    /// Orientation stress σ_H of H(σ): the stress at which H reaches 63 % of H_sat, Pa.
    orientation_stress: Pressure, Positive;
    /// Reference stress σ_ref at which the quoted transformation temperatures hold: the stress shift
    /// is (σ − σ_ref)/C, Pa (0: zero-stress temperatures, LGH97).
    reference_stress: Pressure, NonNegative;
    /// Resistivity of fully detwinned (oriented) martensite ρ_D at the reference temperature, Ω·m
    /// (transformation-strain law; `resistivity_martensite` is the twinned one).
    resistivity_detwinned: Resistivity, Positive;
}

impl Material {
    /// Electrical resistivity of one phase at temperature T: ρ_X0 (1 + α_X (T − T0)), Ω·m [PHYSICS §1.3].
    #[inline]
    pub fn phase_resistivity(&self, rho0: f64, alpha: f64, temperature: f64) -> f64 {
        rho0 * (1.0 + alpha * (temperature - self.resistivity_reference_temperature))
    }

    /// Austenite resistivity ρ_A(T) = ρ_A0 (1 + α_A (T − T0)), Ω·m [PHYSICS §1.3].
    #[inline]
    pub fn austenite_resistivity(&self, temperature: f64) -> f64 {
        self.phase_resistivity(
            self.resistivity_austenite,
            self.resistivity_temperature_coefficient,
            temperature,
        )
    }

    /// Martensite resistivity ρ_X0 (1 + α_M (T − T0)) of a martensite whose resistivity at T0 is
    /// ρ_X0 (twinned, detwinned or a mix), Ω·m [PHYSICS §1.3].
    #[inline]
    pub fn martensite_resistivity(&self, rho0: f64, temperature: f64) -> f64 {
        self.phase_resistivity(
            rho0,
            self.resistivity_temperature_coefficient_martensite,
            temperature,
        )
    }

    /// Parallel-sublayer resistivity 1/ρ_e = (1 − ξ)/ρ_A + ξ/ρ_M, Ω·m [lit, PHYSICS §1].
    #[inline]
    pub fn resistivity(&self, xi: f64, temperature: f64) -> f64 {
        let ra = self.austenite_resistivity(temperature);
        let rm = self.martensite_resistivity(self.resistivity_martensite, temperature);
        1.0 / ((1.0 - xi) / ra + xi / rm)
    }

    /// Resistivity with oriented martensite, Ω·m [PHYSICS §1]: the martensite's own resistivity mixes
    /// twinned and detwinned in proportion to its orientation, ρ_m = (1 − d) ρ_M + d ρ_D with
    /// d = (ε_t/ξ)/H_sat ∈ [0, 1], then 1/ρ_e = (1 − ξ)/ρ_A + ξ/ρ_m. d = 0 gives [`Material::resistivity`].
    #[inline]
    pub fn resistivity_oriented(&self, xi: f64, temperature: f64, orientation: f64) -> f64 {
        let d = orientation.clamp(0.0, 1.0);
        let ra = self.austenite_resistivity(temperature);
        let rm = self.martensite_resistivity(
            (1.0 - d) * self.resistivity_martensite + d * self.resistivity_detwinned,
            temperature,
        );
        1.0 / ((1.0 - xi) / ra + xi / rm)
    }
}

/// Highest fibre stress the stress-dependent bands are evaluated at, Pa: above it the boundaries
/// stay where they are at this stress (NiTi wire breaks near 1.4 GPa) [PHYSICS §2.1].
pub const BAND_STRESS_LIMIT: f64 = 2e9;

/// One phase's transformation band at stress σ: lower and upper boundary temperatures and their
/// stress slopes, and the zero-stress (σ_ref) band the kinetics are written on.
struct Band {
    low: f64,
    high: f64,
    slope_low: f64,
    slope_high: f64,
}

impl Band {
    /// u = lo + (hi − lo) (T − lo(σ))/(hi(σ) − lo(σ)) with X(σ) = X + s/C_X, s = σ − σ_ref: the
    /// temperature mapped linearly from the band at σ onto the band at σ_ref, K; with one slope this
    /// is T − s/C (evaluated as such, unclamped) [PHYSICS §2.1]. `s` is the shift, `sc` the shift of
    /// the stress clamped at [`BAND_STRESS_LIMIT`]; a band narrowing with stress keeps 5 % of its
    /// quoted width. Returns (u, ∂u/∂T, ∂u/∂σ).
    #[inline]
    fn map(&self, t: f64, s: f64, sc: f64) -> (f64, f64, f64) {
        if self.slope_low == self.slope_high {
            return (t - s / self.slope_low, 1.0, -1.0 / self.slope_low);
        }
        let a = 1.0 / self.slope_low;
        let b = 1.0 / self.slope_high - a;
        let w0 = self.high - self.low;
        // a band narrowing with stress keeps at least 5 % of its quoted width (its boundaries then
        // move together, at the slope of the lower one)
        let open = w0 + sc * b;
        let w = open.max(0.05 * w0);
        let b = if open < w { 0.0 } else { b };
        let z = (t - self.low - sc * a) / w;
        let g = w0 / w;
        let clamped = sc < s;
        (
            self.low + w0 * z,
            g,
            if clamped { 0.0 } else { -g * (a + z * b) },
        )
    }

    /// The temperature T at which the mapped temperature is u at stress shift s (the inverse of
    /// [`Band::map`] in T), K.
    #[inline]
    fn unmap(&self, u: f64, s: f64, sc: f64) -> f64 {
        if self.slope_low == self.slope_high {
            return u + s / self.slope_low;
        }
        let a = 1.0 / self.slope_low;
        let b = 1.0 / self.slope_high - a;
        let w0 = self.high - self.low;
        self.low + sc * a + (w0 + sc * b).max(0.05 * w0) * (u - self.low) / w0
    }
}

impl Material {
    fn band(&self, austenite: bool) -> Band {
        if austenite {
            Band {
                low: self.austenite_start,
                high: self.austenite_finish,
                slope_low: self.stress_slope_austenite,
                slope_high: self.stress_slope_austenite_finish,
            }
        } else {
            Band {
                low: self.martensite_finish,
                high: self.martensite_start,
                slope_low: self.stress_slope_martensite,
                slope_high: self.stress_slope_martensite_start,
            }
        }
    }

    /// The stress shifts (σ − σ_ref, min(σ, σ_lim) − σ_ref) of the bands, Pa.
    #[inline]
    fn band_shift(&self, stress: f64) -> (f64, f64) {
        (
            stress - self.reference_stress,
            stress.min(BAND_STRESS_LIMIT) - self.reference_stress,
        )
    }

    /// Whether each phase has one stress slope (C_Af = C_A and C_Ms = C_M): the bands shift rigidly.
    #[inline]
    pub fn rigid_bands(&self) -> bool {
        self.stress_slope_austenite == self.stress_slope_austenite_finish
            && self.stress_slope_martensite == self.stress_slope_martensite_start
    }

    /// Effective temperatures (u_A, u_M) of a fibre at temperature T and stress σ, K: each band at σ
    /// mapped onto the quoted one, u = T − (σ − σ_ref)/C with one slope per phase [PHYSICS §2.1].
    #[inline]
    pub fn effective_temperatures(&self, temperature: f64, stress: f64) -> (f64, f64) {
        let (s, sc) = self.band_shift(stress);
        (
            self.band(true).map(temperature, s, sc).0,
            self.band(false).map(temperature, s, sc).0,
        )
    }

    /// The effective temperatures with their partial derivatives:
    /// [(u_A, ∂u_A/∂T, ∂u_A/∂σ), (u_M, ∂u_M/∂T, ∂u_M/∂σ)] (K, 1, K/Pa) [PHYSICS §2.1].
    #[inline]
    pub fn effective_gradients(&self, temperature: f64, stress: f64) -> [(f64, f64, f64); 2] {
        let (s, sc) = self.band_shift(stress);
        [
            self.band(true).map(temperature, s, sc),
            self.band(false).map(temperature, s, sc),
        ]
    }

    /// The temperature at which a fibre at stress σ has the effective austenite temperature u, K
    /// (A_f at σ for u = A_f) [PHYSICS §2.1].
    pub fn austenite_temperature(&self, u: f64, stress: f64) -> f64 {
        let (s, sc) = self.band_shift(stress);
        self.band(true).unmap(u, s, sc)
    }

    /// The temperature at which a fibre at stress σ has the effective martensite temperature u, K
    /// (M_s at σ for u = M_s) [PHYSICS §2.1].
    pub fn martensite_temperature(&self, u: f64, stress: f64) -> f64 {
        let (s, sc) = self.band_shift(stress);
        self.band(false).unmap(u, s, sc)
    }

    /// Checks that the material is physical: every value finite; densities, heats, resistivities,
    /// absolute temperatures, slopes and moduli positive (the latent heat and plateau slope may be
    /// 0); emissivity in [0, 1]; transformation strain in (0, 20 %); A_f > A_s and M_s > M_f.
    pub fn validate(&self) -> Result<(), Invalid> {
        const P: &str = "material";
        for &(f, d) in FIELDS {
            check::finite(P, f, self.field(f).unwrap_or(f64::NAN), d)?;
        }
        let value = |f: &str| self.field(f).unwrap_or(f64::NAN);
        for (&(f, d), _) in FIELDS
            .iter()
            .zip(SIGNS)
            .filter(|(_, s)| **s == Sign::Positive)
        {
            check::positive(P, f, value(f), d)?;
        }
        for (&(f, d), _) in FIELDS
            .iter()
            .zip(SIGNS)
            .filter(|(_, s)| **s == Sign::NonNegative)
        {
            check::non_negative(P, f, value(f), d)?;
        }
        if !(0.0..=1.0).contains(&self.emissivity) {
            return Err(Invalid::expected(
                P,
                "emissivity",
                self.emissivity,
                Dimension::Dimensionless,
                "an emissivity in [0, 1]",
            ));
        }
        if !(self.transformation_strain > 0.0 && self.transformation_strain < 0.2) {
            return Err(Invalid::expected(
                P,
                "transformation_strain",
                self.transformation_strain,
                Dimension::Dimensionless,
                "a strain in (0, 20 %)",
            ));
        }
        let c = |t: f64| format_quantity(t, Dimension::Temperature);
        if self.austenite_finish <= self.austenite_start {
            return Err(Invalid::message(
                P,
                "austenite_finish",
                Some("austenite_start"),
                self.austenite_finish,
                format!(
                    "austenite_finish (A_f = {}) must be above austenite_start (A_s = {})",
                    c(self.austenite_finish),
                    c(self.austenite_start)
                ),
            ));
        }
        if self.martensite_start <= self.martensite_finish {
            return Err(Invalid::message(
                P,
                "martensite_start",
                Some("martensite_finish"),
                self.martensite_start,
                format!(
                    "martensite_start (M_s = {}) must be above martensite_finish (M_f = {})",
                    c(self.martensite_start),
                    c(self.martensite_finish)
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_models::flexinol_lt;

    #[test]
    fn a_material_built_in_code_is_validated() {
        let m = flexinol_lt();
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(
            Material::blank("x").validate().unwrap_err().field,
            "density"
        );
        let mut bad = m.clone();
        bad.austenite_finish = bad.austenite_start - 1.0;
        let e = bad.validate().unwrap_err();
        assert_eq!(
            (e.field, e.related),
            ("austenite_finish", Some("austenite_start"))
        );
        assert!(
            e.to_string().starts_with(
                "material.austenite_finish: austenite_finish (A_f = 67 °C) must be above"
            ),
            "{e}"
        );
        let mut bad = m.clone();
        bad.emissivity = 1.2;
        let e = bad.validate().unwrap_err();
        assert_eq!(e.expected.as_deref(), Some("an emissivity in [0, 1]"));
        let mut bad = m.clone();
        bad.latent_heat = -1.0;
        assert_eq!(bad.validate().unwrap_err().field, "latent_heat");
        let mut ok = m;
        ok.latent_heat = 0.0;
        assert_eq!(ok.validate(), Ok(()));
    }

    #[test]
    fn every_field_is_reachable_by_name() {
        let mut m = Material::blank("x");
        for (i, (f, _)) in FIELDS.iter().enumerate() {
            *m.field_mut(f).unwrap() = i as f64;
        }
        for (i, (f, _)) in FIELDS.iter().enumerate() {
            assert_eq!(m.field(f), Some(i as f64), "{f}");
        }
        assert_eq!(m.field("name"), None);
    }

    #[test]
    fn one_slope_per_phase_is_the_plain_shift_and_boundaries_map_onto_the_quoted_band() {
        let m = flexinol_lt();
        for (t, sigma) in [(330.0, 0.0), (350.0, 172e6), (290.0, 50e6)] {
            let (ua, um) = m.effective_temperatures(t, sigma);
            assert_eq!(ua, t - sigma / 10.3e6);
            assert_eq!(um, t - sigma / 10.3e6);
        }
        // a widening heating band: A_s moves by σ/10 MPa/K, A_f by σ/6 MPa/K
        let mut w = m.clone();
        w.stress_slope_austenite = 10e6;
        w.stress_slope_austenite_finish = 6e6;
        w.stress_slope_martensite = 9e6;
        w.stress_slope_martensite_start = 6.5e6;
        assert_eq!(w.validate(), Ok(()));
        let sigma = 150e6;
        let a_s = w.austenite_start + sigma / 10e6;
        let a_f = w.austenite_finish + sigma / 6e6;
        let (ua, _) = w.effective_temperatures(a_s, sigma);
        assert!((ua - w.austenite_start).abs() < 1e-9, "{ua}");
        let (ua, _) = w.effective_temperatures(a_f, sigma);
        assert!((ua - w.austenite_finish).abs() < 1e-9, "{ua}");
        let m_s = w.martensite_start + sigma / 6.5e6;
        let m_f = w.martensite_finish + sigma / 9e6;
        assert!((w.effective_temperatures(m_s, sigma).1 - w.martensite_start).abs() < 1e-9);
        assert!((w.effective_temperatures(m_f, sigma).1 - w.martensite_finish).abs() < 1e-9);
        // the inverse
        assert!((w.austenite_temperature(w.austenite_finish, sigma) - a_f).abs() < 1e-9);
        assert!((w.martensite_temperature(w.martensite_start, sigma) - m_s).abs() < 1e-9);
        // the gradients against central differences
        let (t, s) = (360.0, 120e6);
        let g = w.effective_gradients(t, s);
        for (k, (u, du_dt, du_ds)) in g.iter().enumerate() {
            let f = |t: f64, s: f64| {
                let e = w.effective_temperatures(t, s);
                if k == 0 {
                    e.0
                } else {
                    e.1
                }
            };
            assert_eq!(*u, f(t, s));
            let ft = (f(t + 1e-3, s) - f(t - 1e-3, s)) / 2e-3;
            let fs = (f(t, s + 1e3) - f(t, s - 1e3)) / 2e3;
            assert!((du_dt - ft).abs() < 1e-7 * ft.abs(), "{du_dt} {ft}");
            assert!((du_ds - fs).abs() < 1e-6 * fs.abs(), "{du_ds} {fs}");
        }
        // a band that would close keeps 5 % of its width and stays finite
        let mut narrow = m;
        narrow.stress_slope_austenite_finish = 20e6;
        narrow.stress_slope_austenite = 5e6;
        assert_eq!(narrow.validate(), Ok(()));
        let (ua, _) = narrow.effective_temperatures(400.0, 1.5e9);
        assert!(ua.is_finite());
        // there the band is 5 % of its quoted 10 K wide, starting at A_s + σ/C_A: its start maps
        // onto A_s, 0.5 K above onto A_f, and the inverse agrees
        let a_s = narrow.austenite_start + 1.5e9 / 5e6;
        let (u0, _) = narrow.effective_temperatures(a_s, 1.5e9);
        let (u1, _) = narrow.effective_temperatures(a_s + 0.5, 1.5e9);
        assert!((u0 - narrow.austenite_start).abs() < 1e-9, "{u0}");
        assert!((u1 - narrow.austenite_finish).abs() < 1e-9, "{u1}");
        assert!(
            (narrow.austenite_temperature(narrow.austenite_finish, 1.5e9) - (a_s + 0.5)).abs()
                < 1e-9
        );
    }
}
