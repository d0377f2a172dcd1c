//! `[material]`: the preset and its overrides, and the transformation-strain law's conditions on
//! them.

use super::super::presets::preset;
use super::{ConfigError, B};
use crate::config::key;
use crate::model::material::{self, Material};
use crate::model::thermal::ZERO_CELSIUS;
use crate::units::{format_quantity, Dimension};

impl B<'_> {
    pub(super) fn material(&mut self) -> Result<Material, ConfigError> {
        let name = self.text(&key::material::preset)?;
        let mut m = preset(name)
            .ok_or_else(|| self.err(&key::material::preset, format!("no preset \"{name}\"")))?
            .material;
        for (field, _) in material::FIELDS {
            let key = format!("material.{field}");
            if let Some(v) = self.q(&key)? {
                if let Some(f) = m.field_mut(field) {
                    *f = v;
                }
            }
        }
        let k = |f: &str| format!("material.{f}");
        // one slope given for a phase moves its whole band (PHYSICS §2.1)
        // and one temperature coefficient of resistivity is both phases' (PHYSICS §1.3)
        for (phase, other) in [
            ("stress_slope_austenite", "stress_slope_austenite_finish"),
            ("stress_slope_martensite", "stress_slope_martensite_start"),
            (
                "resistivity_temperature_coefficient",
                "resistivity_temperature_coefficient_martensite",
            ),
        ] {
            if self.is_set(&k(phase)) && !self.is_set(&k(other)) {
                let v = m.field(phase).unwrap_or(f64::NAN);
                if let Some(f) = m.field_mut(other) {
                    *f = v;
                }
            }
        }
        m.validate().map_err(|e| self.located(&e, k))?;
        let c = |t: f64| format_quantity(t, Dimension::Temperature);
        if m.martensite_modulus > m.austenite_modulus {
            let key = if self.is_set(&k("martensite_modulus")) {
                k("martensite_modulus")
            } else {
                k("austenite_modulus")
            };
            self.warn(
                &key,
                format!(
                    "E_M = {} is above E_A = {}: a lightly stretched fibre would lose stress when heated",
                    format_quantity(m.martensite_modulus, Dimension::Pressure),
                    format_quantity(m.austenite_modulus, Dimension::Pressure)
                ),
            );
        }
        for f in [
            "austenite_start",
            "austenite_finish",
            "martensite_start",
            "martensite_finish",
        ] {
            let v = m.field(f).unwrap_or(0.0);
            if v > ZERO_CELSIUS + 200.0 && self.is_set(&k(f)) {
                self.warn(&k(f), format!("{} is above 200 °C", c(v)));
            }
        }
        Ok(m)
    }

    /// The transformation-strain law needs a detwinning strain D(σ) = ε_M(σ) − σ/E_M that rises with σ
    /// (PHYSICS §3.6): a plateau slope 0 < E_T < E_M and E_D ≤ E_M.
    pub(super) fn transformation_law(&self, m: &Material) -> Result<(), ConfigError> {
        let p = |v: f64| format_quantity(v, Dimension::Pressure);
        let why = format!("for {} = \"transformation\" (the detwinning strain D(σ) = ε_M(σ) − σ/E_M must rise with σ)", key::simulation::sublayers);
        if !(m.plateau_modulus > 0.0 && m.plateau_modulus < m.martensite_modulus) {
            return Err(self.err(
                &key::material::plateau_modulus,
                format!(
                    "must be above 0 and below martensite_modulus ({}) {why}, found {}",
                    p(m.martensite_modulus),
                    p(m.plateau_modulus)
                ),
            ));
        }
        if m.detwinned_modulus > m.martensite_modulus {
            return Err(self.err(
                &key::material::detwinned_modulus,
                format!(
                    "must not be above martensite_modulus ({}) {why}, found {}",
                    p(m.martensite_modulus),
                    p(m.detwinned_modulus)
                ),
            ));
        }
        Ok(())
    }
}
