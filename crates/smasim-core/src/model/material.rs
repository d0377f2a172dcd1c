//! NiTi material parameters (all SI). Presets live as data files under `data/materials/`
//! and are parsed by the configuration layer; this module only holds the numbers.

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
