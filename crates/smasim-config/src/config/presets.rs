//! Material presets: data files `data/materials/NAME.toml` with their provenance, embedded in the
//! binary. Each file has a `[preset]` table (name, title, source, notes) and a `[material]` table
//! that sets every material value, with units.

use super::schema::{MATERIAL_FIELDS, PRESET_NAMES};
use crate::model::material::Material;
use crate::units;
use std::sync::OnceLock;

/// A named material with where its numbers come from.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    pub name: &'static str,
    pub material: Material,
    /// Provenance: the source, then the notes (assumptions, alternatives).
    pub source: String,
}

const FILES: &[(&str, &str)] = &[
    (
        "flexinol-lt",
        include_str!("../../../../data/materials/flexinol-lt.toml"),
    ),
    (
        "flexinol-ht",
        include_str!("../../../../data/materials/flexinol-ht.toml"),
    ),
    (
        "lgh97",
        include_str!("../../../../data/materials/lgh97.toml"),
    ),
];

/// Every preset, in the order of `material.preset`'s allowed values.
pub fn presets() -> Vec<Preset> {
    static ALL: OnceLock<Vec<Preset>> = OnceLock::new();
    ALL.get_or_init(|| {
        debug_assert_eq!(FILES.len(), PRESET_NAMES.len());
        FILES
            .iter()
            .map(|(name, text)| {
                parse_preset(name, text)
                    .unwrap_or_else(|e| panic!("embedded preset data/materials/{name}.toml: {e}"))
            })
            .collect()
    })
    .clone()
}

/// One preset by name.
pub fn preset(name: &str) -> Option<Preset> {
    presets().into_iter().find(|p| p.name == name)
}

/// A material with every value NaN (to be filled field by field).
fn blank(name: &str) -> Material {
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

fn field_mut<'a>(m: &'a mut Material, field: &str) -> Option<&'a mut f64> {
    Some(match field {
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

/// Sets one material value by its key name (SI); false if there is no such field.
pub(crate) fn set_field(m: &mut Material, field: &str, value: f64) -> bool {
    match field_mut(m, field) {
        Some(f) => {
            *f = value;
            true
        }
        None => false,
    }
}

/// One material value by its key name (SI).
pub fn get_field(m: &Material, field: &str) -> Option<f64> {
    let mut c = m.clone();
    field_mut(&mut c, field).map(|f| *f)
}

fn parse_preset(name: &'static str, text: &str) -> Result<Preset, String> {
    let table: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    let meta = table
        .get("preset")
        .and_then(|v| v.as_table())
        .ok_or("no [preset] table")?;
    let file_name = meta.get("name").and_then(|v| v.as_str()).unwrap_or("");
    if file_name != name {
        return Err(format!(
            "preset.name is \"{file_name}\", expected \"{name}\""
        ));
    }
    let source = meta
        .get("source")
        .and_then(|v| v.as_str())
        .ok_or("no preset.source")?;
    let notes = meta.get("notes").and_then(|v| v.as_str()).unwrap_or("");
    let values = table
        .get("material")
        .and_then(|v| v.as_table())
        .ok_or("no [material] table")?;
    let mut m = blank(name);
    for (key, v) in values {
        let dim = MATERIAL_FIELDS
            .iter()
            .find(|(f, _)| f == key)
            .map(|(_, d)| *d)
            .ok_or_else(|| format!("unknown material key `{key}`"))?;
        let parsed = match v {
            toml::Value::String(s) => units::parse(s, dim),
            toml::Value::Integer(i) => units::from_number(*i as f64, dim),
            toml::Value::Float(x) => units::from_number(*x, dim),
            other => return Err(format!("`{key}`: expected a quantity, found {other}")),
        }
        .map_err(|e| format!("`{key}`: {e}"))?;
        set_field(&mut m, key, parsed.value);
    }
    for (field, _) in MATERIAL_FIELDS {
        if get_field(&m, field).is_none_or(f64::is_nan) {
            return Err(format!("`material.{field}` is missing"));
        }
    }
    let source = if notes.trim().is_empty() {
        source.trim().to_string()
    } else {
        format!("{}\n{}", source.trim(), notes.trim())
    };
    Ok(Preset {
        name,
        material: m,
        source,
    })
}
