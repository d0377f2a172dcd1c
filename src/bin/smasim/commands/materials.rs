//! `smasim materials`: the material presets and their values.

use super::common::print_json;
use clap::Args;
use smasim::config::key;
use smasim::model::material::Material;
use smasim::model::thermal::ZERO_CELSIUS;

#[derive(Debug, Args)]
pub struct MaterialsArgs {
    /// Print one JSON document on stdout
    #[arg(long)]
    pub json: bool,
}

/// Every field of a material as (key, SI value, display unit, display scale).
fn fields(m: &Material) -> Vec<(&'static str, f64, &'static str, f64)> {
    let c = |t: f64| t - ZERO_CELSIUS;
    vec![
        ("density", m.density, "kg/m³", 1.0),
        ("specific_heat", m.specific_heat, "J/(kg·K)", 1.0),
        ("latent_heat", m.latent_heat, "kJ/kg", 1e-3),
        (
            "resistivity_martensite",
            m.resistivity_martensite,
            "µΩ·cm",
            1e8,
        ),
        (
            "resistivity_austenite",
            m.resistivity_austenite,
            "µΩ·cm",
            1e8,
        ),
        (
            "resistivity_temperature_coefficient",
            m.resistivity_temperature_coefficient,
            "1/K",
            1.0,
        ),
        (
            "resistivity_temperature_coefficient_martensite",
            m.resistivity_temperature_coefficient_martensite,
            "1/K",
            1.0,
        ),
        (
            "resistivity_reference_temperature",
            c(m.resistivity_reference_temperature),
            "°C",
            1.0,
        ),
        ("austenite_start", c(m.austenite_start), "°C", 1.0),
        ("austenite_finish", c(m.austenite_finish), "°C", 1.0),
        ("martensite_start", c(m.martensite_start), "°C", 1.0),
        ("martensite_finish", c(m.martensite_finish), "°C", 1.0),
        (
            "stress_slope_austenite",
            m.stress_slope_austenite,
            "MPa/K",
            1e-6,
        ),
        (
            "stress_slope_martensite",
            m.stress_slope_martensite,
            "MPa/K",
            1e-6,
        ),
        (
            "stress_slope_austenite_finish",
            m.stress_slope_austenite_finish,
            "MPa/K",
            1e-6,
        ),
        (
            "stress_slope_martensite_start",
            m.stress_slope_martensite_start,
            "MPa/K",
            1e-6,
        ),
        ("austenite_modulus", m.austenite_modulus, "GPa", 1e-9),
        ("martensite_modulus", m.martensite_modulus, "GPa", 1e-9),
        ("detwinning_stress", m.detwinning_stress, "MPa", 1e-6),
        ("plateau_modulus", m.plateau_modulus, "GPa", 1e-9),
        ("transformation_strain", m.transformation_strain, "%", 100.0),
        ("detwinned_modulus", m.detwinned_modulus, "GPa", 1e-9),
        ("emissivity", m.emissivity, "–", 1.0),
        (
            "thermal_conductivity",
            m.thermal_conductivity,
            "W/(m·K)",
            1.0,
        ),
        (
            "transformation_strain_max",
            m.transformation_strain_max,
            "%",
            100.0,
        ),
        ("orientation_stress", m.orientation_stress, "MPa", 1e-6),
        ("reference_stress", m.reference_stress, "MPa", 1e-6),
        (
            "resistivity_detwinned",
            m.resistivity_detwinned,
            "µΩ·cm",
            1e8,
        ),
    ]
}

pub fn exec(args: MaterialsArgs) -> anyhow::Result<u8> {
    let presets = smasim::config::presets();
    if args.json {
        let list: Vec<serde_json::Value> = presets
            .iter()
            .map(|p| {
                let m = &p.material;
                let mut values = serde_json::Map::new();
                // SI values, temperatures in kelvin, in the material's field order
                let si = smasim::model::material::FIELDS
                    .iter()
                    .map(|(f, _)| (*f, m.field(f).unwrap_or(f64::NAN)));
                for (k, v) in si {
                    values.insert(k.into(), v.into());
                }
                serde_json::json!({
                    "name": p.name,
                    "source": p.source,
                    "values_si": values,
                    "sublayers": p.sublayers,
                    "kappa": p.kappa.unwrap_or(smasim::model::phase::IKUTA_KAPPA),
                })
            })
            .collect();
        print_json(&serde_json::json!({ "materials": list }))?;
        return Ok(0);
    }
    for p in &presets {
        outln!("{}", p.name);
        outln!(
            "  source: {}",
            p.source.trim().replace('\n', "\n          ")
        );
        for (k, v, unit, scale) in fields(&p.material) {
            outln!("  {k:<38} {:>10.4} {unit}", v * scale);
        }
        // the simulation defaults this preset brings (PHYSICS §7.1)
        outln!(
            "  {:<38} {:>10}",
            format!("{} (default)", key::simulation::sublayers),
            p.sublayers
        );
        outln!(
            "  {:<38} {:>10.4}",
            format!("{} (default)", key::simulation::kappa),
            p.kappa.unwrap_or(smasim::model::phase::IKUTA_KAPPA)
        );
        outln!();
    }
    Ok(0)
}
