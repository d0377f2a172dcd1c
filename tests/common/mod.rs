//! Scenarios built directly from the model types (independent of the configuration layer).
#![allow(dead_code)]

use smasim::model::actuator::ActuatorSpec;
use smasim::model::drive::Drive;
use smasim::model::geometry::{Geometry, Memory, Wire, Woven};
use smasim::model::load::Load;
use smasim::model::material::Material;
use smasim::model::thermal::{Cooling, Fluid};
use smasim::scenario::{Antagonist, Environment, Scenario, SimulationSettings};

/// Flexinol-LT-like numbers of PHYSICS.md §7 with the LGH97 moduli.
pub fn material() -> Material {
    let c = 273.15;
    Material {
        name: "test".into(),
        density: 6450.0,
        specific_heat: 837.0,
        latent_heat: 24.2e3,
        resistivity_martensite: 80e-8,
        resistivity_austenite: 100e-8,
        resistivity_temperature_coefficient: 0.0,
        resistivity_reference_temperature: 293.15,
        austenite_start: 68.0 + c,
        austenite_finish: 78.0 + c,
        martensite_start: 52.0 + c,
        martensite_finish: 42.0 + c,
        stress_slope_austenite: 10.3e6,
        stress_slope_martensite: 10.3e6,
        austenite_modulus: 17e9,
        martensite_modulus: 17e9,
        detwinning_stress: 50e6,
        plateau_modulus: 0.83e9,
        transformation_strain: 0.04,
        detwinned_modulus: 16.8e9,
        emissivity: 0.4,
        thermal_conductivity: 18.0,
    }
}

pub fn env_air() -> Environment {
    Environment {
        ambient: 293.15,
        cooling: Cooling::Natural(Fluid::Air),
        lumped: None,
    }
}

pub fn wire(diameter: f64, length: f64, prestrain: f64) -> ActuatorSpec {
    ActuatorSpec {
        geometry: Geometry::Wire(
            Wire::new(diameter, 1, length, Memory::Prestrain(prestrain)).unwrap(),
        ),
        paths: 1,
        springs: None,
    }
}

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
    .unwrap();
    ActuatorSpec {
        geometry: Geometry::Woven(w),
        paths: 7,
        springs: None,
    }
}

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

/// Runs the `smasim` binary with these arguments.
pub fn smasim(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_smasim"))
        .args(args)
        .output()
        .expect("runs the binary")
}

/// The one JSON document a successful run printed on stdout.
pub fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "status {:?}\nstderr: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is one JSON document ({e}):\n{}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}
