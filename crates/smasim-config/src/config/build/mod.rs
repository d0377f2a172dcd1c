//! From a [`Config`] (values as written) to a validated, SI [`Scenario`], one table per file: each
//! part is built and checked where it is read, at the key it came from; [`build`] adds the checks
//! across parts.

use super::keydoc::{Key, KeyDoc, KeyKind};
use super::schema::MAX_DRIVE_POINTS;
use super::{key_doc, Config, ConfigError, Raw};
use crate::config::key;
use crate::error::Invalid;
use crate::model::constitutive::StressStrainLaw;
use crate::scenario::{Antagonist, Ends, Scenario};
use crate::units::{format_quantity, Dimension};
use std::path::Path;

mod actuator;
mod control;
mod drive;
mod environment;
mod load;
mod material;
mod points;
mod simulation;
mod value;

pub use control::ControlConfig;
use points::{csv_rows, points_in, points_of, Points, POWER, TEMPERATURE, VOLTAGE};
pub(crate) use value::quantity_of_key;
pub use value::{check_limits, force_or_weight, STANDARD_GRAVITY, WEIGHT_KEYS};
use value::{integer_of, path_of, quantity_of, text_of, within_limits};

/// A validated scenario and the warnings about values that are valid but doubtful.
#[derive(Debug, Clone, PartialEq)]
pub struct Built {
    pub scenario: Scenario,
    /// Each names its file, line and key, like an error.
    pub warnings: Vec<String>,
    /// The closed loop of a `[control]` table (None: open loop, the drive as given).
    pub control: Option<ControlConfig>,
}

/// Checks one value against its key alone (dimension, integer, name, finiteness), as `--set` does.
pub(crate) fn check_value(doc: &KeyDoc, raw: &Raw) -> Result<(), String> {
    match doc.kind {
        KeyKind::Integer => integer_of(doc.key, raw).map(|_| ()),
        KeyKind::Quantity(d) => quantity_of_key(doc.key, raw, d).map(|_| ()),
        KeyKind::Text(allowed) => text_of(raw, allowed).map(|_| ()),
        KeyKind::Path => path_of(raw).map(|_| ()),
        // the drive's kind picks the column's dimension when the configuration is built
        KeyKind::Points => points_of(raw).map(|_| ()).or_else(|(m, _)| {
            [VOLTAGE, POWER, TEMPERATURE]
                .into_iter()
                .find_map(|c| points_in(raw, c).ok())
                .map(|_| ())
                .ok_or(m)
        }),
        KeyKind::Bool => match raw {
            Raw::Bool(_) => Ok(()),
            other => Err(format!(
                "expected true or false, found {}",
                other.describe()
            )),
        },
        KeyKind::Measured(_) => control::any_measured(raw).map(|_| ()),
        KeyKind::Series => control::series_shape(raw).map_err(|(m, _)| m),
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Main,
    Antagonist,
}

impl Side {
    /// The key of this side for the main side's `k`: `k` itself, or the antagonist's copy of it
    /// (a key the antagonist has no copy of is the same for both).
    fn key(self, k: Key) -> Key {
        match self {
            Side::Main => k,
            Side::Antagonist => k.antagonist().unwrap_or(k),
        }
    }
}

/// Where the keys of one actuator come from: its own table, or for an antagonist of the main
/// actuator's kind, the main actuator's key when its own is unset.
struct ActuatorKeys<'a> {
    cfg: &'a Config,
    side: Side,
    table: &'static str,
    kind: &'static str,
    /// The key the kind came from (the main actuator's for an antagonist without its own).
    kind_src: Key,
    copy: bool,
    /// The keys the memorized length is given by.
    prestrain: Key,
    free_stroke: Key,
}

impl ActuatorKeys<'_> {
    /// The key the value of `k` (a key of `[actuator]`) is read from for this actuator.
    fn src(&self, k: Key) -> Key {
        let own = self.side.key(k);
        if self.copy && self.cfg.entry(&own).is_none() {
            k
        } else {
            own
        }
    }

    /// As [`Self::src`], for a field of the actuator the core names.
    fn src_of(&self, field: &str) -> String {
        match key::ALL
            .iter()
            .find(|k| k.table() == key::actuator::kind.table() && k.name() == field)
        {
            Some(k) => self.src(*k).to_string(),
            None => format!("{}.{field}", self.table),
        }
    }
}

struct B<'a> {
    cfg: &'a Config,
    /// Reads the files the configuration names (drive and set-point CSVs).
    read: &'a super::FileReader<'a>,
    warnings: Vec<String>,
}

pub(crate) fn build(cfg: &Config, read: &super::FileReader<'_>) -> Result<Built, ConfigError> {
    let mut b = B {
        cfg,
        read,
        warnings: Vec::new(),
    };
    let material = b.material()?;
    let load_kind = b.text(&key::load::kind)?;
    if load_kind != "antagonist" {
        b.no_antagonist(load_kind)?;
    }
    let actuator = b.actuator(Side::Main, &material)?;
    let environment = b.environment()?;
    let load = b.load(load_kind)?;
    let inertia = b.inertia()?;
    let drive = b.drive(Side::Main)?;
    let supply = b.supply(Side::Main, &drive)?;
    let antagonist = if load_kind == "antagonist" {
        let actuator = b.actuator(Side::Antagonist, &material)?;
        let drive = b.drive(Side::Antagonist)?;
        let supply = b.supply(Side::Antagonist, &drive)?;
        Some(Antagonist {
            actuator,
            drive,
            supply,
        })
    } else {
        None
    };
    let simulation = b.simulation()?;
    if simulation.sublayers.carries_transformation_strain() {
        b.transformation_law(&material)?;
    }
    let name = Path::new(cfg.name())
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| cfg.name().to_string());
    let scenario = Scenario {
        name,
        material,
        actuator,
        environment,
        load,
        inertia,
        antagonist,
        drive,
        supply,
        simulation,
    };
    // every part was checked where it was built; this adds the checks across parts
    scenario.validate().map_err(|e| {
        b.located(&e, |f| match (e.part, f) {
            ("actuator", "paths") => key::electrical::paths.to_string(),
            (part, f) => format!("{part}.{f}"),
        })
    })?;
    let duration = scenario.simulation.duration;
    b.drive_edges(Side::Main, &scenario.drive, duration)?;
    if let Some(a) = &scenario.antagonist {
        b.drive_edges(Side::Antagonist, &a.drive, duration)?;
    }
    b.damper_work(&scenario)?;
    b.lumped_check(&scenario.environment, &scenario.actuator, &scenario.drive);
    let control = b.control(&scenario)?;
    if control.is_some() && matches!(scenario.simulation.ends, Ends::Clamped { .. }) {
        return Err(b.err(
            &key::actuator::ends,
            "\"clamped\" runs as a whole simulation, not stepped by a [control] loop; use ends = \"insulated\" (the lumped wire) with [control]",
        ));
    }
    Ok(Built {
        scenario,
        warnings: b.warnings,
        control,
    })
}

impl<'a> B<'a> {
    /// The configuration error for a model type's refusal: at the key `key_of(field)` (or of the
    /// related field, when the user wrote that one and not this), quoting the value as written.
    fn located(&self, e: &Invalid, key_of: impl Fn(&str) -> String) -> ConfigError {
        let mut key = key_of(e.field);
        if let Some(r) = e.related {
            if !self.is_set(&key) {
                key = key_of(r);
            }
        }
        match &e.expected {
            Some(x) => self.err(
                &key,
                format!("expected {x}, found {}", self.found(&key, e.value)),
            ),
            None => self.err(&key, e.message.clone()),
        }
    }

    fn err(&self, key: &str, msg: impl Into<String>) -> ConfigError {
        self.cfg.error_at(key, msg)
    }

    /// The data file a path key names (relative to the configuration's directory), parsed by
    /// `parse`; refusals at the key: the key missing (with `example` as its value), the file
    /// unreadable (`what`: "set-point", "drive"), or a row of it (at the file and row).
    fn data_file<T>(
        &self,
        key: &str,
        ctx: &str,
        example: &str,
        what: &str,
        parse: impl FnOnce(&str) -> Result<T, (Option<usize>, String)>,
    ) -> Result<T, ConfigError> {
        let Some(e) = self.cfg.entry(key) else {
            return Err(self.err(
                key,
                format!("is required {ctx} (e.g. {key} = \"{example}\")"),
            ));
        };
        let rel = path_of(&e.value).map_err(|m| self.err(key, m))?;
        let p = Path::new(rel);
        let full = match self.cfg.base_dir() {
            Some(base) if p.is_relative() && !base.as_os_str().is_empty() => base.join(p),
            _ => p.to_path_buf(),
        };
        let text = (self.read)(&full).map_err(|err| {
            self.err(
                key,
                format!("cannot read the {what} file {}: {err}", full.display()),
            )
        })?;
        parse(&text).map_err(|(row, m)| {
            let at = match row {
                Some(r) => format!("{} row {r}", full.display()),
                None => full.display().to_string(),
            };
            self.err(key, format!("{at}: {m}"))
        })
    }

    fn warn(&mut self, key: &str, msg: impl Into<String>) {
        let w = self.cfg.error_at(key, msg).to_string();
        self.warnings.push(w);
    }

    fn is_set(&self, key: &str) -> bool {
        self.cfg.entry(key).is_some()
    }

    fn doc(&self, key: &str) -> Result<&'static KeyDoc, ConfigError> {
        key_doc(key).ok_or_else(|| self.err(key, "internal error: no such key in the schema"))
    }

    fn dim(&self, key: &str) -> Dimension {
        match key_doc(key).map(|d| d.kind) {
            Some(KeyKind::Quantity(d)) => d,
            _ => Dimension::Dimensionless,
        }
    }

    /// What the user wrote for `key`, for "found ...".
    fn found(&self, key: &str, si: f64) -> String {
        match self.cfg.entry(key) {
            Some(e) => e.value.describe(),
            None => format!(
                "{} (the preset's value)",
                format_quantity(si, self.dim(key))
            ),
        }
    }

    fn q(&mut self, key: &str) -> Result<Option<f64>, ConfigError> {
        let Some(e) = self.cfg.entry(key) else {
            return Ok(None);
        };
        let d = self.dim(key);
        match quantity_of_key(key, &e.value, d) {
            Ok(p) => {
                if let Some(w) = p.warning {
                    self.warn(key, w);
                }
                within_limits(key, p.value, d)
                    .map_err(|m| self.err(key, format!("{m}, found {}", e.value.describe())))?;
                Ok(Some(p.value))
            }
            Err(m) => Err(self.err(key, m)),
        }
    }

    /// The declared default of a key whose default is a value (the schema's, read by
    /// [`KeyDoc::default_value`]).
    fn default_of(&self, key: &str) -> Result<f64, ConfigError> {
        self.doc(key)?
            .default_value()
            .ok_or_else(|| self.err(key, "internal error: the key has no default value"))
    }

    /// A quantity key's value, or its declared default.
    fn q_def(&mut self, key: &str) -> Result<f64, ConfigError> {
        match self.q(key)? {
            Some(v) => Ok(v),
            None => self.default_of(key),
        }
    }

    /// An integer key's value, or its declared default.
    fn int_def(&self, key: &str) -> Result<i64, ConfigError> {
        match self.int(key)? {
            Some(v) => Ok(v),
            None => Ok(self.default_of(key)? as i64),
        }
    }

    fn q_req(&mut self, key: &str, context: &str) -> Result<f64, ConfigError> {
        match self.q(key)? {
            Some(v) => Ok(v),
            None => {
                let d = self.dim(key);
                Err(self.err(
                    key,
                    format!("is required {context} (e.g. {key} = \"{}\")", d.example()),
                ))
            }
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64, ConfigError> {
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!(
                    "expected {} > 0, found {}",
                    self.dim(key).name(),
                    self.found(key, v)
                ),
            ))
        }
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<f64, ConfigError> {
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!(
                    "expected {} >= 0, found {}",
                    self.dim(key).name(),
                    self.found(key, v)
                ),
            ))
        }
    }

    fn int(&self, key: &str) -> Result<Option<i64>, ConfigError> {
        match self.cfg.entry(key) {
            None => Ok(None),
            Some(e) => integer_of(key, &e.value)
                .map(Some)
                .map_err(|m| self.err(key, m)),
        }
    }

    /// A name key's value, or its default.
    fn text(&self, key: &str) -> Result<&'static str, ConfigError> {
        let doc = self.doc(key)?;
        let KeyKind::Text(allowed) = doc.kind else {
            return Err(self.err(key, "internal error: not a name key"));
        };
        match self.cfg.entry(key) {
            None => Ok(allowed
                .iter()
                .find(|a| **a == doc.default)
                .copied()
                .unwrap_or(allowed[0])),
            Some(e) => text_of(&e.value, allowed).map_err(|m| self.err(key, m)),
        }
    }

    /// Every set key of `table` must apply to `kind` (`kind_key` names where the kind came from),
    /// as the schema's [`KeyDoc::applies`] says.
    fn check_applies(&self, table: &str, kind_key: &str, kind: &str) -> Result<(), ConfigError> {
        let prefix = format!("{table}.");
        let mut bad: Vec<(&str, usize)> = self
            .cfg
            .entries()
            .iter()
            .filter_map(|(k, e)| {
                let name = k.strip_prefix(&prefix)?;
                if name == "kind" || key_doc(k).is_none_or(|d| d.applies_to(kind)) {
                    return None;
                }
                let line = match &e.origin {
                    super::Origin::File { line } => *line,
                    super::Origin::Set { .. } | super::Origin::Fragment { .. } => usize::MAX,
                };
                Some((k.as_str(), line))
            })
            .collect();
        bad.sort_by_key(|(_, l)| *l);
        if let Some((key, _)) = bad.first() {
            let applies = key_doc(key).map_or(&[][..], |d| d.applies);
            let kinds: Vec<String> = applies.iter().map(|k| format!("\"{k}\"")).collect();
            let default = if self.is_set(kind_key) {
                ""
            } else {
                ", the default"
            };
            let for_kinds = if kinds.is_empty() {
                String::new()
            } else {
                format!("; it is for {kind_key} = {}", kinds.join(" or "))
            };
            let allowed: Vec<&str> = super::schema()
                .iter()
                .filter_map(|d| d.key.strip_prefix(&prefix).map(|n| (n, d)))
                .filter(|(n, d)| *n != "kind" && d.applies_to(kind))
                .map(|(n, _)| n)
                .collect();
            let keys = if allowed.is_empty() {
                "no other keys".to_string()
            } else {
                allowed.join(", ")
            };
            return Err(self.err(
                key,
                format!(
                    "does not apply to {kind_key} = \"{kind}\"{default}{for_kinds} ({kind} takes {keys})"
                ),
            ));
        }
        Ok(())
    }

    fn no_antagonist(&self, load_kind: &str) -> Result<(), ConfigError> {
        let first = self
            .cfg
            .entries()
            .iter()
            .filter(|(k, _)| k.starts_with("antagonist.") || k.starts_with("antagonist_drive."))
            .min_by_key(|(_, e)| match &e.origin {
                super::Origin::File { line } => *line,
                super::Origin::Set { .. } | super::Origin::Fragment { .. } => usize::MAX,
            });
        let msg = |t: &str| {
            format!(
                "[{t}] is only allowed with {kind} = \"antagonist\" ({kind} is \"{load_kind}\")",
                kind = key::load::kind
            )
        };
        if let Some((k, _)) = first {
            let table = k.split('.').next().unwrap_or("antagonist");
            return Err(self.err(k, msg(table)));
        }
        for t in ["antagonist", "antagonist_drive"] {
            if self.cfg.has_table(t) {
                return Err(ConfigError {
                    file: self.cfg.name().to_string(),
                    line: self.cfg.table_line(t),
                    key: None,
                    message: msg(t),
                });
            }
        }
        Ok(())
    }
}
