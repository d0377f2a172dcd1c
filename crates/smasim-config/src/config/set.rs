//! `--set KEY=VALUE` and its numeric form for sweeps, designs and fits: each value checked against
//! its key at once, located at the assignment.

use super::build::{check_value, quantity_of_key};
use super::keydoc::{kind_text, KeyKind};
use super::parse::to_raw;
use super::raw::{Entry, Origin, Raw};
use super::{canonical, key_doc, unknown_key_message, Config, ConfigError, Param};
use crate::config::key;
use crate::units::{self, fmt_num};
use toml::de::DeValue;

impl Config {
    /// Overrides one value: `"KEY=VALUE"`, VALUE read as a TOML value if it is one, else as a bare
    /// string (`TABLE.NAME=VALUE`: a disk count `=12`, a medium `=water`, a heat transfer `=150 W/m^2/K`).
    pub fn set(&mut self, assignment: &str) -> Result<(), ConfigError> {
        let fail = |key: Option<String>, message: String| ConfigError {
            file: format!("--set {assignment}"),
            line: None,
            key,
            message,
        };
        let Some((k, v)) = assignment.split_once('=') else {
            return Err(fail(
                None,
                format!(
                    "expected KEY=VALUE (e.g. --set {}=12)",
                    key::actuator::disks
                ),
            ));
        };
        let written = k.trim().to_string();
        let key = canonical(&written);
        let Some(doc) = key_doc(&key) else {
            return Err(fail(Some(written.clone()), unknown_key_message(&written)));
        };
        let text = v.trim();
        let parsed = match DeValue::parse(text) {
            Ok(val) => to_raw(&val, None),
            Err(_) => Raw::Str(text.to_string()),
        };
        // a name or a path is the text as typed unless it was quoted
        let value = match (doc.kind, &parsed) {
            (KeyKind::Text(_) | KeyKind::Path, r) if !matches!(r, Raw::Str(_)) => {
                Raw::Str(text.to_string())
            }
            _ => parsed,
        };
        check_value(doc, &value).map_err(|m| fail(Some(written.clone()), m))?;
        if let (Some(table), Raw::Str(kind)) = (key.strip_suffix(".kind"), &value) {
            self.drop_for_kind(table, kind, assignment);
        }
        self.entries.insert(
            key,
            Entry {
                value,
                origin: Origin::Set {
                    assignment: assignment.to_string(),
                },
                written,
            },
        );
        Ok(())
    }

    /// `--set TABLE.kind=KIND` to another kind: the keys of that table that do not apply to
    /// `kind` are dropped (a pulse's width when the drive becomes constant), with a note of which
    /// ([`Config::notes`]), instead of making the new kind an error.
    fn drop_for_kind(&mut self, table: &str, kind: &str, assignment: &str) {
        let kind_key = format!("{table}.kind");
        let current = match self.entries.get(&kind_key).map(|e| &e.value) {
            Some(Raw::Str(k)) => k.clone(),
            _ => key_doc(&kind_key)
                .map(|d| d.default.to_string())
                .unwrap_or_default(),
        };
        if current == kind {
            return;
        }
        let prefix = format!("{table}.");
        let dropped: Vec<String> = self
            .entries
            .keys()
            .filter(|k| k.starts_with(&prefix) && **k != kind_key)
            .filter(|k| key_doc(k).is_some_and(|d| !d.applies_to(kind)))
            .cloned()
            .collect();
        if dropped.is_empty() {
            return;
        }
        for k in &dropped {
            self.entries.remove(k);
        }
        self.notes.push(format!(
            "--set {assignment}: dropped {} (for {table}.kind = \"{current}\", not \"{kind}\")",
            dropped
                .iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }

    /// What `--set` did besides setting: the keys it dropped when it changed a kind.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// Sets a numeric key to an SI value (for sweeps, design and fits); integer keys reject
    /// non-integers, and non-numeric keys are an error.
    pub fn set_number(&mut self, key: &str, si_value: f64) -> Result<(), ConfigError> {
        let assignment = format!("{key}={}", fmt_num(si_value));
        let fail = |message: String| ConfigError {
            file: format!("--set {assignment}"),
            line: None,
            key: Some(key.to_string()),
            message,
        };
        let canon = canonical(key);
        let Some(doc) = key_doc(&canon) else {
            return Err(fail(unknown_key_message(key)));
        };
        let value = match doc.kind {
            KeyKind::Integer => {
                if !si_value.is_finite() || si_value.fract() != 0.0 || si_value.abs() > 9.0e15 {
                    return Err(fail(format!(
                        "expected an integer, found {}",
                        Raw::Float(si_value).describe()
                    )));
                }
                Raw::Int(si_value as i64)
            }
            KeyKind::Quantity(_) => Raw::Float(si_value),
            other => {
                return Err(fail(format!(
                    "is not a number (it takes {})",
                    kind_text(other)
                )))
            }
        };
        check_value(doc, &value).map_err(fail)?;
        self.entries.insert(
            canon,
            Entry {
                value,
                origin: Origin::Set { assignment },
                written: key.to_string(),
            },
        );
        Ok(())
    }

    /// Sets a typed parameter to an SI value, as [`Config::set_number`] of its key.
    pub fn set_param(&mut self, p: Param, si_value: f64) -> Result<(), ConfigError> {
        self.set_number(p.key(), si_value)
    }

    /// The SI value of a numeric key if it is set (in the file or by `--set`); None otherwise.
    pub fn get_number(&self, key: &str) -> Option<f64> {
        let key = canonical(key);
        let doc = key_doc(&key)?;
        let e = self.entries.get(&key)?;
        match (doc.kind, &e.value) {
            (KeyKind::Integer, Raw::Int(i)) => Some(*i as f64),
            (KeyKind::Integer, Raw::Float(x)) if x.fract() == 0.0 => Some(*x),
            (KeyKind::Quantity(d), Raw::Int(i)) => {
                units::from_number(*i as f64, d).ok().map(|p| p.value)
            }
            (KeyKind::Quantity(d), Raw::Float(x)) => {
                units::from_number(*x, d).ok().map(|p| p.value)
            }
            (KeyKind::Quantity(d), r @ Raw::Str(_)) => {
                quantity_of_key(&key, r, d).ok().map(|p| p.value)
            }
            _ => None,
        }
    }
}
