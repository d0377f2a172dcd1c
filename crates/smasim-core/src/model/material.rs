//! NiTi material parameters (all SI). Presets live as data files under `data/materials/`
//! and are parsed by the configuration layer; this module holds the numbers and their checks.

use crate::error::{check, Invalid};
use crate::units::{format_quantity, Dimension};

/// A NiTi material: thermal, electrical, transformation and stress–strain parameters, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Preset name this material was built from (or "custom").
    pub name: String,
    /// Mass density ρ, kg/m³.
    pub density: f64,
    /// Specific heat c_p, J/(kg·K).
    pub specific_heat: f64,
    /// Latent heat of transformation ΔH, J/kg (released A→M, absorbed M→A).
    pub latent_heat: f64,
    /// Electrical resistivity of martensite ρ_M at the reference temperature, Ω·m.
    pub resistivity_martensite: f64,
    /// Electrical resistivity of austenite ρ_A at the reference temperature, Ω·m.
    pub resistivity_austenite: f64,
    /// Linear temperature coefficient of both resistivities α_X, 1/K (ρ_X(T) = ρ_X0 (1 + α_X (T − T0))).
    pub resistivity_temperature_coefficient: f64,
    /// Reference temperature T0 of the resistivities, K.
    pub resistivity_reference_temperature: f64,
    /// Austenite start temperature A_s at zero stress, K.
    pub austenite_start: f64,
    /// Austenite finish temperature A_f at zero stress, K.
    pub austenite_finish: f64,
    /// Martensite start temperature M_s at zero stress, K.
    pub martensite_start: f64,
    /// Martensite finish temperature M_f at zero stress, K.
    pub martensite_finish: f64,
    /// Clausius–Clapeyron stress slope of the austenite transformation C_A, Pa/K.
    pub stress_slope_austenite: f64,
    /// Clausius–Clapeyron stress slope of the martensite transformation C_M, Pa/K.
    pub stress_slope_martensite: f64,
    /// Young's modulus of austenite E_A, Pa.
    pub austenite_modulus: f64,
    /// Initial (twinned) Young's modulus of martensite E_M, Pa.
    pub martensite_modulus: f64,
    /// Detwinning (plateau start) stress of martensite σ_y, Pa.
    pub detwinning_stress: f64,
    /// Slope of the detwinning plateau E_T, Pa.
    pub plateau_modulus: f64,
    /// Transformation (plateau) strain ε_L, dimensionless.
    pub transformation_strain: f64,
    /// Modulus of detwinned martensite beyond the plateau E_D, Pa.
    pub detwinned_modulus: f64,
    /// Thermal emissivity of the fibre surface, dimensionless.
    pub emissivity: f64,
    /// Thermal conductivity, W/(m·K) (used to check the lumped Biot-number assumption).
    pub thermal_conductivity: f64,
}

impl Material {
    /// Electrical resistivity of one phase at temperature T: ρ_X0 (1 + α_X (T − T0)), Ω·m [PHYSICS §1].
    #[inline]
    pub fn phase_resistivity(&self, rho0: f64, temperature: f64) -> f64 {
        rho0 * (1.0
            + self.resistivity_temperature_coefficient
                * (temperature - self.resistivity_reference_temperature))
    }

    /// Parallel-sublayer resistivity 1/ρ_e = (1 − ξ)/ρ_A + ξ/ρ_M, Ω·m [lit, PHYSICS §1].
    #[inline]
    pub fn resistivity(&self, xi: f64, temperature: f64) -> f64 {
        let ra = self.phase_resistivity(self.resistivity_austenite, temperature);
        let rm = self.phase_resistivity(self.resistivity_martensite, temperature);
        1.0 / ((1.0 - xi) / ra + xi / rm)
    }
}

/// The material's fields with their dimensions, in declaration order: the one list that the
/// configuration keys, the preset files, [`Material::field`] and the optimiser's parameters read.
pub const FIELDS: &[(&str, Dimension)] = &[
    ("density", Dimension::Density),
    ("specific_heat", Dimension::SpecificHeat),
    ("latent_heat", Dimension::SpecificEnergy),
    ("resistivity_martensite", Dimension::Resistivity),
    ("resistivity_austenite", Dimension::Resistivity),
    (
        "resistivity_temperature_coefficient",
        Dimension::TemperatureCoefficient,
    ),
    ("resistivity_reference_temperature", Dimension::Temperature),
    ("austenite_start", Dimension::Temperature),
    ("austenite_finish", Dimension::Temperature),
    ("martensite_start", Dimension::Temperature),
    ("martensite_finish", Dimension::Temperature),
    ("stress_slope_austenite", Dimension::StressSlope),
    ("stress_slope_martensite", Dimension::StressSlope),
    ("austenite_modulus", Dimension::Pressure),
    ("martensite_modulus", Dimension::Pressure),
    ("detwinning_stress", Dimension::Pressure),
    ("plateau_modulus", Dimension::Pressure),
    ("transformation_strain", Dimension::Dimensionless),
    ("detwinned_modulus", Dimension::Pressure),
    ("emissivity", Dimension::Dimensionless),
    ("thermal_conductivity", Dimension::ThermalConductivity),
];

/// The fields that must be positive, in the order they are checked.
const POSITIVE: &[&str] = &[
    "density",
    "specific_heat",
    "resistivity_martensite",
    "resistivity_austenite",
    "resistivity_reference_temperature",
    "austenite_start",
    "austenite_finish",
    "martensite_start",
    "martensite_finish",
    "stress_slope_austenite",
    "stress_slope_martensite",
    "austenite_modulus",
    "martensite_modulus",
    "detwinning_stress",
    "detwinned_modulus",
    "thermal_conductivity",
];

impl Material {
    /// A material with every value NaN, to be filled field by field (and then validated).
    pub fn blank(name: &str) -> Material {
        let n = f64::NAN;
        Material {
            name: name.to_string(),
            density: n,
            specific_heat: n,
            latent_heat: n,
            resistivity_martensite: n,
            resistivity_austenite: n,
            resistivity_temperature_coefficient: n,
            resistivity_reference_temperature: n,
            austenite_start: n,
            austenite_finish: n,
            martensite_start: n,
            martensite_finish: n,
            stress_slope_austenite: n,
            stress_slope_martensite: n,
            austenite_modulus: n,
            martensite_modulus: n,
            detwinning_stress: n,
            plateau_modulus: n,
            transformation_strain: n,
            detwinned_modulus: n,
            emissivity: n,
            thermal_conductivity: n,
        }
    }

    /// The field called `name` (one of [`FIELDS`]), to read or set.
    pub fn field_mut(&mut self, name: &str) -> Option<&mut f64> {
        let m = self;
        Some(match name {
            "density" => &mut m.density,
            "specific_heat" => &mut m.specific_heat,
            "latent_heat" => &mut m.latent_heat,
            "resistivity_martensite" => &mut m.resistivity_martensite,
            "resistivity_austenite" => &mut m.resistivity_austenite,
            "resistivity_temperature_coefficient" => &mut m.resistivity_temperature_coefficient,
            "resistivity_reference_temperature" => &mut m.resistivity_reference_temperature,
            "austenite_start" => &mut m.austenite_start,
            "austenite_finish" => &mut m.austenite_finish,
            "martensite_start" => &mut m.martensite_start,
            "martensite_finish" => &mut m.martensite_finish,
            "stress_slope_austenite" => &mut m.stress_slope_austenite,
            "stress_slope_martensite" => &mut m.stress_slope_martensite,
            "austenite_modulus" => &mut m.austenite_modulus,
            "martensite_modulus" => &mut m.martensite_modulus,
            "detwinning_stress" => &mut m.detwinning_stress,
            "plateau_modulus" => &mut m.plateau_modulus,
            "transformation_strain" => &mut m.transformation_strain,
            "detwinned_modulus" => &mut m.detwinned_modulus,
            "emissivity" => &mut m.emissivity,
            "thermal_conductivity" => &mut m.thermal_conductivity,
            _ => return None,
        })
    }

    /// The value of the field called `name` (one of [`FIELDS`]), SI.
    pub fn field(&self, name: &str) -> Option<f64> {
        let mut c = self.clone();
        c.field_mut(name).map(|f| *f)
    }

    /// Checks that the material is physical: every value finite; densities, heats, resistivities,
    /// absolute temperatures, slopes and moduli positive (the latent heat and plateau slope may be
    /// 0); emissivity in [0, 1]; transformation strain in (0, 20 %); A_f > A_s and M_s > M_f.
    pub fn validate(&self) -> Result<(), Invalid> {
        const P: &str = "material";
        for &(f, d) in FIELDS {
            check::finite(P, f, self.field(f).unwrap_or(f64::NAN), d)?;
        }
        for &f in POSITIVE {
            let d = FIELDS
                .iter()
                .find(|(n, _)| *n == f)
                .map_or(Dimension::Dimensionless, |x| x.1);
            check::positive(P, f, self.field(f).unwrap_or(f64::NAN), d)?;
        }
        check::non_negative(
            P,
            "latent_heat",
            self.latent_heat,
            Dimension::SpecificEnergy,
        )?;
        check::non_negative(
            P,
            "plateau_modulus",
            self.plateau_modulus,
            Dimension::Pressure,
        )?;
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
