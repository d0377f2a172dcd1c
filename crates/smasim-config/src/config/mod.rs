//! The configuration layer: the only place that knows the file format.
//!
//! A TOML file (or text) is read into a flat map of dotted keys (`[actuator] disks`), each with its
//! value and where it came from (file and line, or a `--set KEY=VALUE`). Unknown tables and keys
//! are rejected at once. [`Config::build`] then validates every value against the [`schema`] and
//! produces the typed, SI [`crate::scenario::Scenario`], plus warnings about doubtful values.
//!
//! ```
//! use smasim_config::Config;
//! let mut cfg = Config::from_str(
//!     "demo",
//!     "[actuator]\nkind = \"wire\"\ndiameter = \"100 um\"\nlength = \"50 mm\"\nprestrain = \"3 %\"\n",
//!     None,
//! )
//! .unwrap();
//! use smasim_config::key;
//! cfg.set(&format!("{}=constant", key::drive::kind)).unwrap();
//! cfg.set(&format!("{}=200 mA", key::drive::current)).unwrap();
//! let built = cfg.build().unwrap();
//! assert_eq!(built.scenario.drive, smasim_core::model::drive::Drive::Constant { current: 0.2 });
//! ```

mod build;
mod covariance;
mod input;
pub(crate) mod keydoc;
mod labels;
mod parse;
mod presets;
mod raw;
mod reference;
mod schema;
mod set;
mod writer;

pub use build::{
    check_limits, force_or_weight, Built, ControlConfig, STANDARD_GRAVITY, WEIGHT_KEYS,
};
pub use covariance::{parse_fit_table, FitCovariance};
pub use keydoc::{Key, KeyDoc, KeyKind, Limits};
pub use labels::DisplayUnit;
pub use presets::{get_field as material_field, preset, presets, Preset};
pub use reference::reference_markdown;
pub use schema::{key, Param};
pub use schema::{
    key_doc, limits, schema, MATERIAL_KEYS, MAX_DRIVE_EDGES, MAX_DRIVE_POINTS, MAX_DURATION,
    MAX_FORCED_STEPS, MIN_TEMPERATURE, NITI_MELTING_POINT, PRESET_NAMES,
};
pub use writer::ConfigWriter;

pub use input::{read_input, MAX_INPUT_BYTES};
pub use raw::{clip, clip_lines, MAX_QUOTE_CHARS};
pub(crate) use raw::{Entry, Origin, Raw};

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// Bad input: where it is (file and line, or the `--set` that gave it), which key, and what is wrong.
///
/// Displays as `FILE:LINE: key `TABLE.NAME`: expected an integer >= 2, found 1`, leaving out
/// the parts it lacks; for a `--set` origin `FILE` is `--set KEY=VALUE`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.render())]
pub struct ConfigError {
    pub file: String,
    pub line: Option<usize>,
    pub key: Option<String>,
    pub message: String,
}

impl ConfigError {
    fn render(&self) -> String {
        crate::error::render_located(&self.file, self.line, self.key.as_deref(), &self.message)
    }
}

impl From<ConfigError> for crate::Error {
    fn from(e: ConfigError) -> Self {
        crate::Error::Invalid {
            file: e.file,
            line: e.line,
            key: e.key,
            message: e.message,
        }
    }
}

/// A configuration as written: a flat map of dotted keys to values with their origins.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    name: String,
    base_dir: Option<PathBuf>,
    entries: BTreeMap<String, Entry>,
    /// Line of each table header (or first key) in the file.
    tables: BTreeMap<String, usize>,
    /// What `--set` did besides setting (keys it dropped when it changed a kind), for stderr.
    notes: Vec<String>,
}

/// Reads a file a configuration names, for [`Config::build_with`]: its path → its text, or why it
/// cannot be read (the caller's message names the file).
pub type FileReader<'a> = dyn Fn(&Path) -> Result<String, String> + 'a;

/// Tables a file may hold (plus the alias `[wire]`).
fn table_names() -> Vec<&'static str> {
    schema::TABLES.iter().map(|(t, _)| *t).collect()
}

/// The closest candidate to `word`, if it is close enough to be a likely misspelling.
pub fn suggest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lw = word.to_lowercase();
    candidates
        .into_iter()
        .map(|c| (strsim::levenshtein(&lw, &c.to_lowercase()), c))
        .filter(|(d, c)| *d <= (c.chars().count() / 3).max(2))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Canonical key of a dotted key as written: `wire.X` is `actuator.X`.
fn canonical(key: &str) -> String {
    match key.strip_prefix("wire.") {
        Some(rest) => format!("actuator.{rest}"),
        None => key.to_string(),
    }
}

/// The typed parameter of a configuration key (`wire.NAME` is `actuator.NAME`), if the
/// key is one of [`Param::ALL`]: the one map from keys to parameters is [`Param::key`].
pub fn param(key: &str) -> Option<Param> {
    Param::from_key(&canonical(key))
}

/// The message for a key that is not in the schema, with a suggestion.
fn unknown_key_message(key: &str) -> String {
    let (table, name) = key.split_once('.').unwrap_or(("", key));
    let table = if table == "wire" { "actuator" } else { table };
    let in_table: Vec<&str> = schema()
        .iter()
        .filter_map(|d| d.key.strip_prefix(table).and_then(|r| r.strip_prefix('.')))
        .collect();
    if let Some(s) = suggest(name, in_table.iter().copied()) {
        return format!("unknown key (did you mean `{table}.{s}`?)");
    }
    // the same name in another table?
    let elsewhere: Vec<&str> = schema()
        .iter()
        .filter(|d| d.key.rsplit('.').next() == Some(name) && !d.key.starts_with("antagonist"))
        .map(|d| d.key)
        .collect();
    if let Some(k) = elsewhere.first() {
        return format!("unknown key (did you mean `{k}`?)");
    }
    let all: Vec<&str> = schema().iter().map(|d| d.key).collect();
    if let Some(s) = suggest(key, all.iter().copied()) {
        return format!("unknown key (did you mean `{s}`?)");
    }
    if in_table.is_empty() {
        "unknown key".to_string()
    } else {
        format!("unknown key; [{table}] takes {}", in_table.join(", "))
    }
}

impl Config {
    /// Whether a key is set (in the file or by `--set`).
    pub fn is_set(&self, key: &str) -> bool {
        self.entries.contains_key(&canonical(key))
    }

    /// The keys that are set, canonical and sorted.
    pub fn keys(&self) -> impl Iterator<Item = &str> {
        self.entries.keys().map(String::as_str)
    }

    /// The file name (or the name given to [`Config::from_str`]).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Directory that relative paths are taken from.
    pub fn base_dir(&self) -> Option<&Path> {
        self.base_dir.as_deref()
    }

    /// Validates every value and builds the scenario, reading the files it names (`[drive] file`,
    /// `[control] file`) from the filesystem with [`read_input`]: the edge's form of
    /// [`Config::build_with`].
    pub fn build(&self) -> Result<Built, ConfigError> {
        self.build_with(&read_input)
    }

    /// Validates every value and builds the scenario, with the files it names read by `read` (the
    /// path resolved against [`Config::base_dir`] → the text, or why it cannot be read): the build
    /// itself does no I/O, so a caller without a filesystem (the browser) passes a reader of its
    /// own. Errors in a file's rows are located at the file and row, and at the key that named it.
    pub fn build_with(&self, read: &FileReader<'_>) -> Result<Built, ConfigError> {
        build::build(self, read)
    }

    /// Merges a fragment: its keys override these (a later `--with` file overrides an earlier one).
    pub fn merge(&mut self, other: &Config) {
        for (k, e) in &other.entries {
            self.entries.insert(k.clone(), e.clone());
        }
        for (t, l) in &other.tables {
            self.tables.entry(t.clone()).or_insert(*l);
        }
    }

    pub(crate) fn entry(&self, key: &str) -> Option<&Entry> {
        self.entries.get(key)
    }

    pub(crate) fn entries(&self) -> &BTreeMap<String, Entry> {
        &self.entries
    }

    pub(crate) fn table_line(&self, table: &str) -> Option<usize> {
        self.tables.get(table).copied()
    }

    pub(crate) fn has_table(&self, table: &str) -> bool {
        self.tables.contains_key(table)
    }

    /// A run that stopped at a limit of its settings ([`crate::Error::Stopped`]), placed at the
    /// limit's key when this configuration's file sets it (`FILE:LINE: ` before the message); any
    /// other error as it is.
    pub fn locate_stop(&self, e: crate::Error) -> crate::Error {
        let crate::Error::Stopped { limit, message } = e else {
            return e;
        };
        let at = key::ALL
            .iter()
            .find(|k| k.table() == limit.part && k.name() == limit.field)
            .and_then(|k| self.entry(k))
            .and_then(|e| match &e.origin {
                Origin::File { line } => Some((self.name.as_str(), *line)),
                Origin::Fragment { file, line } => Some((file.as_str(), *line)),
                Origin::Set { .. } => None,
            });
        let message = match at {
            Some((file, line)) => crate::error::render_located(file, Some(line), None, &message),
            None => message,
        };
        crate::Error::Stopped { limit, message }
    }

    /// An error about `key`, located where its value came from (or at its table).
    pub fn error_at(&self, key: &str, message: impl Into<String>) -> ConfigError {
        self.error_at_line(key, None, message)
    }

    /// As [`Config::error_at`], at a given line of the file (an array item) when known.
    pub(crate) fn error_at_line(
        &self,
        key: &str,
        line: Option<usize>,
        message: impl Into<String>,
    ) -> ConfigError {
        let message = message.into();
        match self.entries.get(key) {
            Some(Entry {
                origin: Origin::Set { assignment },
                written,
                ..
            }) => ConfigError {
                file: format!("--set {assignment}"),
                line: None,
                key: Some(written.clone()),
                message,
            },
            Some(Entry {
                origin: Origin::Fragment { file, line: l },
                written,
                ..
            }) => ConfigError {
                file: file.clone(),
                line: line.or(Some(*l)),
                key: Some(written.clone()),
                message,
            },
            Some(Entry {
                origin: Origin::File { line: l },
                written,
                ..
            }) => ConfigError {
                file: self.name.clone(),
                line: line.or(Some(*l)),
                key: Some(written.clone()),
                message,
            },
            None => ConfigError {
                file: self.name.clone(),
                line: key.split('.').next().and_then(|t| self.table_line(t)),
                key: Some(key.to_string()),
                message,
            },
        }
    }
}

impl fmt::Display for Config {
    /// The settings as `key = value` lines with their origins (for `check` and debugging).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, e) in &self.entries {
            let origin = match &e.origin {
                Origin::File { line } => format!("{}:{line}", self.name),
                Origin::Set { assignment } => format!("--set {assignment}"),
                Origin::Fragment { file, line } => format!("{file}:{line}"),
            };
            writeln!(f, "{k} = {}  # {origin}", e.value.describe())?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn build_with_reads_the_drive_file_through_the_callers_reader() {
        let text = "[actuator]\nkind = \"wire\"\ndiameter = \"100 um\"\nlength = \"50 mm\"\n\
                    prestrain = \"3 %\"\n[drive]\nkind = \"csv\"\nfile = \"pulse.csv\"\n";
        let cfg = Config::from_str("t.toml", text, Some(Path::new("/nowhere"))).unwrap();
        let seen = std::cell::RefCell::new(Vec::new());
        let read = |p: &Path| {
            seen.borrow_mut().push(p.to_path_buf());
            Ok("time,current\n0,0\n0.25,0.5\n".to_string())
        };
        let built = cfg.build_with(&read).unwrap();
        assert_eq!(
            seen.borrow().as_slice(),
            [PathBuf::from("/nowhere/pulse.csv")]
        );
        assert_eq!(
            built.scenario.drive,
            crate::model::drive::Drive::Table {
                points: vec![(0.0, 0.0), (0.25, 0.5)]
            }
        );
        // a bad row: at the file and its row, and at the key (and line) that named the file
        let e = cfg
            .build_with(&|_: &Path| Ok("0,0\n0.25,abc\n".to_string()))
            .unwrap_err();
        assert_eq!((e.key.as_deref(), e.line), (Some("drive.file"), Some(8)));
        assert!(
            e.message.starts_with("/nowhere/pulse.csv row 2: current:"),
            "{e}"
        );
        // what the reader refuses with is the reason given
        let e = cfg
            .build_with(&|_: &Path| Err("no files here".to_string()))
            .unwrap_err();
        assert_eq!(
            e.message,
            "cannot read the drive file /nowhere/pulse.csv: no files here"
        );
    }

    #[test]
    fn suggestions_catch_typos() {
        assert_eq!(
            suggest("fibre_diameter", ["fiber_diameter", "notch_diameter"]),
            Some("fiber_diameter")
        );
        assert_eq!(suggest("zzz", ["fiber_diameter"]), None);
    }

    #[test]
    fn every_schema_key_has_a_table_and_a_doc() {
        let tables = table_names();
        for d in schema() {
            let t = d.key.split('.').next().unwrap();
            assert!(tables.contains(&t), "{}", d.key);
            assert!(!d.doc.is_empty(), "{}", d.key);
        }
    }
}
