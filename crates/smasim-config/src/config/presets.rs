//! Material presets: data files `data/materials/NAME.toml` with their provenance, embedded in the
//! binary. Each file has a `[preset]` table (name, title, source, notes) and a `[material]` table
//! that sets every material value, with units.

use super::schema::PRESET_NAMES;
use crate::model::material::{Material, FIELDS};
use crate::units;
use std::sync::OnceLock;

/// A named material with where its numbers come from.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    pub name: &'static str,
    pub material: Material,
    /// Provenance: the source, then the notes (assumptions, alternatives).
    pub source: String,
    /// The stress–strain law `[simulation] sublayers` defaults to with this preset (`[preset] sublayers`,
    /// default "parallel").
    pub sublayers: &'static str,
    /// The Ikuta steepness κ `[simulation] kappa` defaults to with this preset (`[preset] kappa`), if any.
    pub kappa: Option<f64>,
}

impl Preset {
    /// The law and kinetics a configuration of this preset builds to when `[simulation]` leaves
    /// them unset (`sublayers`, else parallel; `kappa`, else Ikuta's 6.2), as `build` reads them.
    pub fn model(&self) -> smasim_core::design::Model {
        use crate::model::constitutive::Sublayers;
        smasim_core::design::Model {
            // `load` admits only the registry's names
            sublayers: Sublayers::from_name(self.sublayers).unwrap_or_default(),
            kinetics: crate::model::phase::KineticsKind::Ikuta {
                kappa: self.kappa.unwrap_or(crate::model::phase::IKUTA_KAPPA),
            },
        }
    }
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
    (
        "flexinol-datasheet",
        include_str!("../../../../data/materials/flexinol-datasheet.toml"),
    ),
];

/// Every preset, in the order of `[material] preset`'s allowed values.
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

/// One material value by its key name (SI).
pub fn get_field(m: &Material, field: &str) -> Option<f64> {
    m.field(field)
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
    let law = meta
        .get("sublayers")
        .and_then(|v| v.as_str())
        .unwrap_or("parallel");
    let sublayers = super::schema::SUBLAYERS
        .iter()
        .find(|s| **s == law)
        .copied()
        .ok_or_else(|| format!("preset.sublayers: unknown law \"{law}\""))?;
    let kappa = match meta.get("kappa") {
        None => None,
        Some(v) => Some(
            v.as_float()
                .filter(|k| *k > 0.0 && k.is_finite())
                .ok_or("preset.kappa: expected a positive number")?,
        ),
    };
    let values = table
        .get("material")
        .and_then(|v| v.as_table())
        .ok_or("no [material] table")?;
    let mut m = Material::blank(name);
    for (key, v) in values {
        let dim = FIELDS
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
        if let Some(f) = m.field_mut(key) {
            *f = parsed.value;
        }
    }
    // one coefficient given is both phases'
    if m.resistivity_temperature_coefficient_martensite.is_nan() {
        m.resistivity_temperature_coefficient_martensite = m.resistivity_temperature_coefficient;
    }
    for (field, _) in FIELDS {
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
        sublayers,
        kappa,
    })
}
