//! Test fixtures shared by the unit tests and the integration tests (the `test-models` feature):
//! materials, actuators and scenarios built directly from the model types (independent of the
//! configuration layer), each with its exact solution where it has one.

use crate::model::actuator::ActuatorSpec;
use crate::model::drive::Drive;
use crate::model::geometry::{Geometry, Memory, Wire, Woven};
use crate::model::load::Load;
use crate::model::material::Material;
use crate::model::thermal::{Cooling, Fluid, ZERO_CELSIUS};
use crate::scenario::{Antagonist, Environment, Scenario, SimulationSettings};
use std::f64::consts::PI;

/// The ambient of [`env_air`], 20 °C, K.
pub const AMBIENT: f64 = 293.15;

/// Flexinol-LT-like numbers of PHYSICS.md §7 with the LGH97 moduli (E_A = E_M = 17 GPa).
pub fn material() -> Material {
    Material {
        name: "test".into(),
        density: 6450.0,
        specific_heat: 837.0,
        latent_heat: 24.2e3,
        resistivity_martensite: 80e-8,
        resistivity_austenite: 100e-8,
        resistivity_temperature_coefficient: 0.0,
        resistivity_temperature_coefficient_martensite: 0.0,
        resistivity_reference_temperature: 293.15,
        austenite_start: 68.0 + ZERO_CELSIUS,
        austenite_finish: 78.0 + ZERO_CELSIUS,
        martensite_start: 52.0 + ZERO_CELSIUS,
        martensite_finish: 42.0 + ZERO_CELSIUS,
        stress_slope_austenite: 10.3e6,
        stress_slope_martensite: 10.3e6,
        stress_slope_austenite_finish: 10.3e6,
        stress_slope_martensite_start: 10.3e6,
        austenite_modulus: 17e9,
        martensite_modulus: 17e9,
        detwinning_stress: 50e6,
        plateau_modulus: 0.83e9,
        transformation_strain: 0.04,
        detwinned_modulus: 16.8e9,
        emissivity: 0.4,
        thermal_conductivity: 18.0,
        transformation_strain_max: 0.041,
        orientation_stress: 16e6,
        reference_stress: 0.0,
        resistivity_detwinned: 80e-8,
    }
}

/// Flexinol LT as data/materials/flexinol-lt.toml states it (E_A 35.9 GPa, E_M 20.5 GPa,
/// A_s, A_f, M_s, M_f = 68, 78, 52, 42 °C, C_A = C_M = 10.3 MPa/K).
pub fn flexinol_lt() -> Material {
    Material {
        name: "flexinol-lt".into(),
        resistivity_reference_temperature: 20.0 + ZERO_CELSIUS,
        austenite_modulus: 35.9e9,
        martensite_modulus: 20.5e9,
        resistivity_detwinned: 100e-8,
        ..material()
    }
}

/// Still air at [`AMBIENT`], natural convection (Churchill–Chu) and radiation.
pub fn env_air() -> Environment {
    Environment {
        ambient: AMBIENT,
        cooling: Cooling::Natural(Fluid::Air),
        lumped: None,
    }
}

/// One straight wire of diameter d (m) and length L (m) at prestrain ε (–).
pub fn wire(diameter: f64, length: f64, prestrain: f64) -> ActuatorSpec {
    ActuatorSpec {
        geometry: Geometry::Wire(
            Wire::new(diameter, 1, length, Memory::Prestrain(prestrain)).expect("a valid wire"),
        ),
        paths: 1,
        springs: None,
    }
}

/// The paper's woven prototype: 100 µm fibres, 8 × 6, β = 60°, 15 mm long, 2 mm disks, a 2.5 mm
/// free stroke, 7 paths [LGH97].
pub fn prototype() -> ActuatorSpec {
    let w = Woven::new(
        100e-6,
        8,
        6,
        60f64.to_radians(),
        15e-3,
        2e-3,
        2e-3,
        Memory::FreeStroke(2.5e-3),
    )
    .expect("a valid weave");
    ActuatorSpec {
        geometry: Geometry::Woven(w),
        paths: 7,
        springs: None,
    }
}

/// A scenario of [`material`] in [`env_air`]: the actuator against the load with the drive for
/// `duration` s (an antagonist load gets a copy of the actuator, undriven).
pub fn scenario(actuator: ActuatorSpec, load: Load, drive: Drive, duration: f64) -> Scenario {
    let antagonist = matches!(load, Load::Antagonist).then(|| Antagonist {
        actuator: actuator.clone(),
        drive: Drive::Off,
        supply: Default::default(),
    });
    Scenario {
        name: "test".into(),
        material: material(),
        actuator,
        environment: env_air(),
        load,
        inertia: None,
        antagonist,
        drive,
        supply: Default::default(),
        simulation: SimulationSettings {
            duration,
            ..SimulationSettings::default()
        },
    }
}

/// A first-order thermal model dT/dt = C i² − a (T − T∞) (LGH97 eq. 2 with constant coefficients,
/// PHYSICS §1): T∞ in K, C in K/(A²·s), a = 1/τ in 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrder {
    pub ambient: f64,
    pub c: f64,
    pub a: f64,
}

impl FirstOrder {
    /// The constants of a bare fibre of diameter d (m) with resistivity ρ_e (Ω·m), density ρ
    /// (kg/m³), specific heat c_p (J/(kg·K)) and a constant h (W/(m²·K)), unstrained:
    /// C = ρ_e/(ρ c_p s²), s = π d²/4, and a = 4 h/(ρ c_p d), i.e. τ = ρ c_p d/(4 h) (PHYSICS §1).
    pub fn fibre(
        ambient: f64,
        resistivity: f64,
        density: f64,
        specific_heat: f64,
        diameter: f64,
        h: f64,
    ) -> Self {
        let s = PI * diameter * diameter / 4.0;
        FirstOrder {
            ambient,
            c: resistivity / (density * specific_heat * s * s),
            a: 4.0 * h / (density * specific_heat * diameter),
        }
    }

    /// The time constant τ = 1/a, s.
    pub fn time_constant(&self) -> f64 {
        1.0 / self.a
    }

    /// The steady rise of a constant current i, C i²/a, K.
    pub fn rise(&self, current: f64) -> f64 {
        self.c * current * current / self.a
    }

    /// From T0 at t = 0 under a constant current i:
    /// T(t) = T∞ + (C i²/a)(1 − e^{−a t}) + (T0 − T∞) e^{−a t} (LGH97 eq. 3), K.
    pub fn from(&self, t0: f64, current: f64, t: f64) -> f64 {
        let e = (-self.a * t).exp();
        self.ambient + self.rise(current) * (1.0 - e) + (t0 - self.ambient) * e
    }

    /// From T∞ at t = 0 under a constant current i: T(t) = T∞ + (C i²/a)(1 − e^{−a t}), K.
    pub fn heating(&self, current: f64, t: f64) -> f64 {
        self.from(self.ambient, current, t)
    }

    /// Without current from T0 at t = 0: T(t) = T∞ + (T0 − T∞) e^{−a t} = T∞ + (T0 − T∞) e^{−t/τ}, K.
    pub fn cooling(&self, t0: f64, t: f64) -> f64 {
        self.from(t0, 0.0, t)
    }

    /// From T∞ at t = 0 under a pulse of current i from 0 to w: [`FirstOrder::heating`] to w, then
    /// [`FirstOrder::cooling`] from its peak, K.
    pub fn pulse(&self, current: f64, width: f64, t: f64) -> f64 {
        if t <= width {
            self.heating(current, t)
        } else {
            self.cooling(self.heating(current, width), t - width)
        }
    }
}

/// A 100 µm × 100 mm wire of [`material`] held at zero strain with a constant h = 150 W/(m²·K), no
/// radiation, no latent heat and one resistivity (1 µΩ·m): LGH97 eq. 2 with constant coefficients,
/// whose exact solution is the returned [`FirstOrder`] (C = 3003.4 K/(A²·s), a = 1.111 1/s).
/// Integrated to rtol 1e-12 and atol_T 1e-10 K.
pub fn constant_coefficient_wire(drive: Drive, duration: f64) -> (Scenario, FirstOrder) {
    let (d, h, rho_e) = (100e-6, 150.0, 1.0e-6);
    let mut sc = scenario(wire(d, 0.1, 0.0), Load::Blocked, drive, duration);
    sc.material.latent_heat = 0.0;
    sc.material.emissivity = 0.0;
    sc.material.resistivity_austenite = rho_e;
    sc.material.resistivity_martensite = rho_e;
    sc.environment.cooling = Cooling::Constant(h);
    sc.simulation.rtol = 1e-12;
    sc.simulation.atol_temperature = 1e-10;
    let m = &sc.material;
    let exact = FirstOrder::fibre(AMBIENT, rho_e, m.density, m.specific_heat, d, h);
    (sc, exact)
}

/// Lagoudas' H(σ) = H_sat (1 − exp(−σ/σ_H)) of a material [Lagoudas 2012], –.
pub fn orientation_strain(m: &Material, sigma: f64) -> f64 {
    m.transformation_strain_max * (1.0 - (-sigma / m.orientation_stress).exp())
}

/// Ikuta's logistic major heating branch ξ = 1/(1 + e^{κ (u − (A_s + A_f)/2)/(A_f − A_s)}) with
/// steepness κ, u, A_s and A_f in one temperature scale [Ikuta 1991].
pub fn ikuta_heating(kappa: f64, a_start: f64, a_finish: f64, u: f64) -> f64 {
    1.0 / (1.0 + (kappa * (u - 0.5 * (a_start + a_finish)) / (a_finish - a_start)).exp())
}

/// Ikuta's logistic major cooling branch ξ = 1/(1 + e^{κ (u − (M_s + M_f)/2)/(M_s − M_f)}) [Ikuta 1991].
pub fn ikuta_cooling(kappa: f64, m_start: f64, m_finish: f64, u: f64) -> f64 {
    ikuta_heating(kappa, m_finish, m_start, u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_order_solution_solves_its_equation() {
        // dT/dt = C i² − a (T − T∞) by central differences, on and after a pulse
        let f = FirstOrder {
            ambient: AMBIENT,
            c: 3000.0,
            a: 1.1,
        };
        let (i, w, dt) = (0.8, 0.5, 1e-6);
        for t in [0.1, 0.3, 0.7, 2.0] {
            let on = if t <= w { i } else { 0.0 };
            let slope = (f.pulse(i, w, t + dt) - f.pulse(i, w, t - dt)) / (2.0 * dt);
            let rhs = f.c * on * on - f.a * (f.pulse(i, w, t) - AMBIENT);
            assert!((slope - rhs).abs() < 1e-6 * rhs.abs().max(1.0), "t = {t}");
        }
        assert_eq!(f.pulse(i, w, 0.0), AMBIENT);
        // τ = ρ c_p d/(4h) = 6450 · 837 · 1e-4/600 = 0.899775 s
        let fibre = FirstOrder::fibre(AMBIENT, 1e-6, 6450.0, 837.0, 100e-6, 150.0);
        assert!((fibre.time_constant() - 0.899_775).abs() < 1e-6);
    }

    #[test]
    fn ikutas_branches_put_4_3_and_95_7_percent_on_the_band_ends() {
        // κ = 6.2: 1/(1 + e^{±3.1}) = 0.0431, 0.9569
        let (s, f) = (340.0, 350.0);
        assert!((ikuta_heating(6.2, s, f, s) - 0.956_9).abs() < 1e-4);
        assert!((ikuta_heating(6.2, s, f, f) - 0.043_1).abs() < 1e-4);
        assert!((ikuta_cooling(6.2, f, s, f) - 0.043_1).abs() < 1e-4);
        assert!((ikuta_cooling(6.2, f, s, s) - 0.956_9).abs() < 1e-4);
        // and they are the kinetics' major branches at zero stress
        let m = flexinol_lt();
        let kin = crate::model::phase::Kinetics::new(
            crate::model::phase::KineticsKind::Ikuta { kappa: 6.2 },
            &m,
        );
        for u in [320.0, 330.0, 341.0, 345.0, 350.0, 360.0] {
            let (a_s, a_f) = (m.austenite_start, m.austenite_finish);
            let (m_s, m_f) = (m.martensite_start, m.martensite_finish);
            assert!((ikuta_heating(6.2, a_s, a_f, u) - kin.heating_branch(u)).abs() < 1e-12);
            assert!((ikuta_cooling(6.2, m_s, m_f, u) - kin.cooling_branch(u)).abs() < 1e-12);
        }
    }
}
