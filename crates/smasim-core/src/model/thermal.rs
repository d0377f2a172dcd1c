//! Heat transfer from a fibre: natural convection (Churchill–Chu), cross-flow (Churchill–Bernstein)
//! blended with it, constant or quadratic h, radiation.
//! Temperatures in kelvin, h in W/(m²·K), diameters in m.

pub use crate::constants::{GRAVITY, STEFAN_BOLTZMANN, ZERO_CELSIUS};
use crate::error::{check, Invalid};
use crate::units::Dimension;

mod constant;
mod cross_flow;
mod natural;
mod quadratic;

pub use constant::ConstantH;
pub use cross_flow::{CrossFlow, CHURCHILL_BERNSTEIN_INTERCEPT, MIXED_EXPONENT};
pub use quadratic::QuadraticH;

/// A convection law: the heat-transfer coefficient h(T, T∞, d) of a fibre at surface temperature T
/// and ambient T∞ (K) with diameter d (m), W/(m²·K). Each law is one file of `model/thermal/`;
/// [`Cooling`] has one variant per law and dispatches statically.
pub trait Convection {
    /// Convective heat-transfer coefficient, W/(m²·K).
    fn h(&self, surface: f64, ambient: f64, diameter: f64) -> f64;
}

/// A still fluid around the fibre.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fluid {
    Air,
    Water,
    Oil,
}

/// Transport properties of a fluid at one film temperature (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidProperties {
    /// Thermal conductivity k, W/(m·K).
    pub conductivity: f64,
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
    /// Thermal diffusivity α, m²/s.
    pub diffusivity: f64,
    /// Volumetric expansion coefficient β, 1/K.
    pub expansion: f64,
}

impl Fluid {
    /// The fluids' names (`[environment] medium`), in variant order.
    pub const NAMES: &'static [&'static str] = &["air", "water", "oil"];

    /// The fluid of a name.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "air" => Some(Fluid::Air),
            "water" => Some(Fluid::Water),
            "oil" => Some(Fluid::Oil),
            _ => None,
        }
    }

    /// Fluid properties at film temperature T_film (K).
    ///
    /// Air: k = 0.0241 + 7.7e-5 T_C, ν = 1.33e-5 + 9.0e-8 T_C, α = 1.87e-5 + 1.3e-7 T_C, β = 1/T_film [PHYSICS §1].
    /// Water: linear fits of k, α, β and ν = 1.79e-6/(1 + 0.0337 T_C + 2.21e-4 T_C²) to handbook tables
    /// (Incropera & DeWitt Table A.6) over 10–90 °C [lit].
    /// Oil: a light mineral oil (ISO VG 10-type) with constant k = 0.13 W/mK, ν = 1.5e-5 m²/s,
    /// α = 8.0e-8 m²/s, β = 7.0e-4 1/K [lit, typical transformer-oil values].
    pub fn properties(self, film_temperature: f64) -> FluidProperties {
        let tc = film_temperature - ZERO_CELSIUS;
        match self {
            Fluid::Air => FluidProperties {
                conductivity: 0.0241 + 7.7e-5 * tc,
                kinematic_viscosity: 1.33e-5 + 9.0e-8 * tc,
                diffusivity: 1.87e-5 + 1.3e-7 * tc,
                expansion: 1.0 / film_temperature,
            },
            Fluid::Water => {
                let t = tc.clamp(5.0, 99.0);
                FluidProperties {
                    conductivity: 0.570 + 1.4e-3 * t,
                    kinematic_viscosity: 1.79e-6 / (1.0 + 0.0337 * t + 2.21e-4 * t * t),
                    diffusivity: 1.37e-7 + 3.2e-10 * t,
                    expansion: (0.6e-4 + 7.8e-6 * t).max(1.0e-5),
                }
            }
            Fluid::Oil => FluidProperties {
                conductivity: 0.13,
                kinematic_viscosity: 1.5e-5,
                diffusivity: 8.0e-8,
                expansion: 7.0e-4,
            },
        }
    }
}

/// How a fibre loses heat to its surroundings.
#[derive(Debug, Clone, PartialEq)]
pub enum Cooling {
    /// Natural convection in a still fluid (Churchill–Chu), plus radiation.
    Natural(Fluid),
    /// A cross-flow of `speed` (m/s, ≥ 0) in a fluid: Churchill–Bernstein blended with Churchill–Chu
    /// ([`Fluid::mixed`]), plus radiation. Speed 0 is `Natural` exactly.
    Forced { fluid: Fluid, speed: f64 },
    /// A constant heat-transfer coefficient h, W/(m²·K), plus radiation.
    Constant(f64),
    /// h = h0 + h2 T_C², W/(m²·K) with T_C the fibre temperature in °C, plus radiation.
    Quadratic { h0: f64, h2: f64 },
}

impl Cooling {
    /// The laws' names, one per variant (each law is one file of `model/thermal/`).
    pub const NAMES: &'static [&'static str] = &["natural", "cross_flow", "constant", "quadratic"];

    /// The law's name.
    pub fn name(&self) -> &'static str {
        match self {
            Cooling::Natural(_) => "natural",
            Cooling::Forced { .. } => "cross_flow",
            Cooling::Constant(_) => "constant",
            Cooling::Quadratic { .. } => "quadratic",
        }
    }

    /// The law that the surroundings' parameters choose (`[environment]` has no law name, its keys
    /// choose): a given h0 and h2 the quadratic h, a given h alone the constant h, else the
    /// medium's correlations ([`Cooling::medium`]). None when h2 comes without h0.
    pub fn select(fluid: Fluid, flow_speed: f64, h: Option<f64>, h2: Option<f64>) -> Option<Self> {
        match (h, h2) {
            (Some(h0), Some(h2)) => Some(Cooling::Quadratic { h0, h2 }),
            (Some(h), None) => Some(Cooling::Constant(h)),
            (None, Some(_)) => None,
            (None, None) => Some(Cooling::medium(fluid, flow_speed)),
        }
    }

    /// A fluid's correlations: a cross-flow of `flow_speed` (m/s), or natural convection alone,
    /// exactly, in a still fluid (speed 0).
    pub fn medium(fluid: Fluid, flow_speed: f64) -> Self {
        if flow_speed != 0.0 {
            Cooling::Forced {
                fluid,
                speed: flow_speed,
            }
        } else {
            Cooling::Natural(fluid)
        }
    }

    /// Checks the law's parameters (fields named as in the `[environment]` table): a finite flow
    /// speed ≥ 0; a positive finite h, and h2 ≥ 0, when given.
    pub fn validate(&self) -> Result<(), Invalid> {
        const P: &str = "environment";
        use Dimension as D;
        match *self {
            Cooling::Natural(_) => {}
            Cooling::Forced { speed, .. } => {
                check::non_negative(P, "flow_speed", speed, D::Speed)?;
                check::finite(P, "flow_speed", speed, D::Speed)?;
            }
            Cooling::Constant(h) => {
                check::positive(P, "heat_transfer", h, D::HeatTransfer)?;
                check::finite(P, "heat_transfer", h, D::HeatTransfer)?;
            }
            Cooling::Quadratic { h0, h2 } => {
                check::positive(P, "heat_transfer", h0, D::HeatTransfer)?;
                check::finite(P, "heat_transfer", h0, D::HeatTransfer)?;
                check::non_negative(P, "heat_transfer_quadratic", h2, D::HeatTransferQuadratic)?;
                check::finite(P, "heat_transfer_quadratic", h2, D::HeatTransferQuadratic)?;
            }
        }
        Ok(())
    }

    /// The cross-flow's fluid and speed (m/s), when there is one.
    pub fn flow(&self) -> Option<(Fluid, f64)> {
        match self {
            Cooling::Forced { fluid, speed } => Some((*fluid, *speed)),
            _ => None,
        }
    }

    /// Convective heat-transfer coefficient h(T), W/(m²·K).
    #[inline]
    pub fn convective_h(&self, surface: f64, ambient: f64, diameter: f64) -> f64 {
        match self {
            Cooling::Natural(f) => f.h(surface, ambient, diameter),
            Cooling::Forced { fluid, speed } => CrossFlow {
                fluid: *fluid,
                speed: *speed,
            }
            .h(surface, ambient, diameter),
            Cooling::Constant(h) => ConstantH(*h).h(surface, ambient, diameter),
            Cooling::Quadratic { h0, h2 } => {
                QuadraticH { h0: *h0, h2: *h2 }.h(surface, ambient, diameter)
            }
        }
    }

    /// Heat flux leaving the surface, q = h (T − T∞) + e σ_SB (T⁴ − T∞⁴), W/m² [PHYSICS §1].
    #[inline]
    pub fn heat_flux(&self, surface: f64, ambient: f64, diameter: f64, emissivity: f64) -> f64 {
        let h = self.convective_h(surface, ambient, diameter);
        h * (surface - ambient) + radiation_flux(surface, ambient, emissivity)
    }

    /// Effective h including radiation, q/(T − T∞), W/(m²·K) (the linearised coefficient at T).
    pub fn effective_h(&self, surface: f64, ambient: f64, diameter: f64, emissivity: f64) -> f64 {
        let dt = surface - ambient;
        if dt.abs() < 1e-9 {
            let h = self.convective_h(ambient + 1e-3, ambient, diameter);
            return h + 4.0 * emissivity * STEFAN_BOLTZMANN * ambient.powi(3);
        }
        self.heat_flux(surface, ambient, diameter, emissivity) / dt
    }
}

/// The paper's lumped constants of one fibre (LGH97 eq. 4) at a resistivity ρ_e (Ω·m), a heat-transfer
/// coefficient h (W/(m²·K)) and a fibre strain ε: C = ρ_e (1+ε)²/(ρ c_p s²) in K/(A²·s) and
/// a = 4 h √(1+ε)/(ρ c_p d) in 1/s, with s = π d²/4 (the stretched resistance R = ρ_e l_A (1+ε)²/s and
/// surface π d l_A √(1+ε) over the heat capacity ρ s l_A c_p) [PHYSICS §1]. The one definition `check`
/// and the design's speed estimates use, each at its own ρ_e, h and ε.
pub fn lumped_constants(
    resistivity: f64,
    h: f64,
    density: f64,
    specific_heat: f64,
    fiber_diameter: f64,
    strain: f64,
) -> (f64, f64) {
    let s = std::f64::consts::PI * fiber_diameter * fiber_diameter / 4.0;
    let rcp = density * specific_heat;
    let stretch = 1.0 + strain.max(0.0);
    (
        resistivity * stretch * stretch / (rcp * s * s),
        4.0 * h * stretch.sqrt() / (rcp * fiber_diameter),
    )
}

/// Net radiation flux e σ_SB (T⁴ − T∞⁴), W/m² [lit].
#[inline]
pub fn radiation_flux(surface: f64, ambient: f64, emissivity: f64) -> f64 {
    emissivity * STEFAN_BOLTZMANN * (surface.powi(4) - ambient.powi(4))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parameters_choose_one_named_law() {
        let air = Fluid::Air;
        let cases = [
            (Cooling::select(air, 0.0, None, None), "natural"),
            (Cooling::select(air, 2.0, None, None), "cross_flow"),
            (Cooling::select(air, 2.0, Some(80.0), None), "constant"),
            (
                Cooling::select(air, 0.0, Some(80.0), Some(0.01)),
                "quadratic",
            ),
        ];
        for (law, name) in cases {
            let law = law.expect("chosen");
            assert_eq!(law.name(), name);
            assert!(Cooling::NAMES.contains(&name));
        }
        assert_eq!(Cooling::select(air, 0.0, None, Some(0.01)), None);
        // a still fluid is the natural correlation, exactly
        assert_eq!(
            Cooling::medium(Fluid::Water, 0.0),
            Cooling::Natural(Fluid::Water)
        );
        for name in Fluid::NAMES {
            assert!(Fluid::from_name(name).is_some(), "{name}");
        }
        assert_eq!(Fluid::from_name("glycerol"), None);
    }
}
