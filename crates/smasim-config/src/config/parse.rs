//! TOML text to a [`Config`]: every value with its line, unknown tables and keys refused at once with
//! a suggestion, and the `[fit]` tables of a fragment set aside.

use super::raw::{clip_lines, Entry, Origin, Raw, MAX_QUOTE_CHARS};
use super::{
    canonical, key_doc, parse_fit_table, read_input, schema, suggest, table_names,
    unknown_key_message, Config, ConfigError, FitCovariance,
};
use crate::config::key;
use std::collections::BTreeMap;
use std::path::Path;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// Byte offsets of the line starts of a text, so that the line of an offset is a binary search
/// (recounting newlines per value would make a 100 000-point table take over a minute).
pub(super) struct Lines(Vec<usize>);

impl Lines {
    fn new(text: &str) -> Lines {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|(_, b)| *b == b'\n')
                .map(|(i, _)| i + 1),
        );
        Lines(starts)
    }

    /// 1-based line of a byte offset.
    fn line(&self, offset: usize) -> usize {
        self.0.partition_point(|&s| s <= offset)
    }
}

/// 1-based line of a byte offset.
#[cfg(test)]
fn line_of(text: &str, offset: usize) -> usize {
    Lines::new(text).line(offset)
}

pub(super) fn to_raw(v: &Spanned<DeValue<'_>>, text: Option<&Lines>) -> Raw {
    match v.get_ref() {
        DeValue::String(s) => Raw::Str(s.to_string()),
        DeValue::Integer(i) => match i64::from_str_radix(i.as_str(), i.radix()) {
            Ok(n) => Raw::Int(n),
            Err(_) => Raw::Float(i.as_str().parse::<f64>().unwrap_or(f64::INFINITY)),
        },
        DeValue::Float(f) => Raw::Float(f.as_str().parse::<f64>().unwrap_or(f64::NAN)),
        DeValue::Boolean(b) => Raw::Bool(*b),
        DeValue::Datetime(d) => Raw::Datetime(d.to_string()),
        DeValue::Array(a) => Raw::Array(
            a.iter()
                .map(|item| (to_raw(item, text), text.map(|t| t.line(item.span().start))))
                .collect(),
        ),
        DeValue::Table(_) => Raw::Table,
    }
}

impl Config {
    /// Reads a configuration file; its directory is the base of relative paths (`[drive] file`).
    pub fn from_file(path: &Path) -> Result<Config, ConfigError> {
        let name = path.display().to_string();
        let text = read_input(path).map_err(|e| ConfigError {
            file: name.clone(),
            line: None,
            key: None,
            message: format!("cannot read the configuration file: {e}"),
        })?;
        Config::from_str(&name, &text, path.parent())
    }

    /// Reads a configuration from text; `name` is used in messages and as the scenario's name.
    #[allow(clippy::should_implement_trait)]
    pub fn from_str(
        name: &str,
        text: &str,
        base_dir: Option<&Path>,
    ) -> Result<Config, ConfigError> {
        let fail = |line: Option<usize>, key: Option<String>, message: String| ConfigError {
            file: name.to_string(),
            line,
            key,
            message,
        };
        let lines = Lines::new(text);
        let root = DeTable::parse(text).map_err(|e| {
            let line = e.span().map(|s| lines.line(s.start));
            fail(
                line,
                None,
                clip_lines(e.to_string().trim_end(), MAX_QUOTE_CHARS),
            )
        })?;
        let root = root.get_ref();
        if root.is_empty() {
            return Err(fail(
                None,
                None,
                "the file is empty: it holds no settings (see docs/CONFIG.md for the keys)".into(),
            ));
        }
        let mut cfg = Config {
            name: name.to_string(),
            base_dir: base_dir.map(Path::to_path_buf),
            entries: BTreeMap::new(),
            tables: BTreeMap::new(),
            notes: Vec::new(),
        };
        // In file order, so that the first error reported is the first in the file.
        let mut tops: Vec<_> = root.iter().collect();
        tops.sort_by_key(|(k, _)| k.span().start);
        let tables = table_names();
        for (tkey, tval) in tops {
            let tname: &str = tkey.get_ref();
            let tline = lines.line(tkey.span().start);
            let known = tables.contains(&tname) || tname == "wire";
            let DeValue::Table(t) = tval.get_ref() else {
                // a key outside any table
                let msg = match schema()
                    .iter()
                    .find(|d| d.key.rsplit('.').next() == Some(tname))
                {
                    Some(d) => format!("a key outside any table (did you mean `{}`?)", d.key),
                    None if known => format!(
                        "expected a table [{tname}], found {}",
                        to_raw(tval, Some(&lines)).describe()
                    ),
                    None => "unknown key outside any table".to_string(),
                };
                return Err(fail(Some(tline), Some(tname.to_string()), msg));
            };
            if !known {
                let hint = match suggest(tname, tables.iter().copied()) {
                    Some(s) => format!(" (did you mean [{s}]?)"),
                    None => format!("; the tables are [{}]", tables.join("], [")),
                };
                return Err(fail(
                    Some(tline),
                    None,
                    format!("unknown table [{tname}]{hint}"),
                ));
            }
            let canon_table = if tname == "wire" { "actuator" } else { tname };
            if tname == "wire" || tname == "actuator" {
                if let Some(&other) = cfg.tables.get("actuator") {
                    return Err(fail(
                        Some(tline),
                        None,
                        format!("[{tname}] repeats the actuator given on line {other}: use either [actuator] or [wire], not both"),
                    ));
                }
            }
            cfg.tables.insert(canon_table.to_string(), tline);
            let mut keys: Vec<_> = t.iter().collect();
            keys.sort_by_key(|(k, _)| k.span().start);
            for (k, v) in keys {
                let written = format!("{tname}.{}", k.get_ref());
                let key = canonical(&written);
                let line = lines.line(k.span().start);
                if key_doc(&key).is_none() || (tname == "wire" && k.get_ref() == "kind") {
                    let msg = if tname == "wire" && k.get_ref() == "kind" {
                        "[wire] is always kind = \"wire\"; use [actuator] to choose the kind"
                            .to_string()
                    } else if matches!(v.get_ref(), DeValue::Table(_)) {
                        format!("unknown table [{written}]")
                    } else {
                        unknown_key_message(&written)
                    };
                    return Err(fail(Some(line), Some(written), msg));
                }
                cfg.entries.insert(
                    key,
                    Entry {
                        value: to_raw(v, Some(&lines)),
                        origin: Origin::File { line },
                        written,
                    },
                );
            }
            if tname == "wire" {
                cfg.entries.insert(
                    key::actuator::kind.into(),
                    Entry {
                        value: Raw::Str("wire".into()),
                        origin: Origin::File { line: tline },
                        written: "wire".into(),
                    },
                );
            }
        }
        Ok(cfg)
    }

    /// Reads a configuration fragment for `--with FILE` (e.g. the `fitted.toml` that `smasim fit
    /// --write` writes): its keys, located in that file, and its `[fit]` table (the fitted keys'
    /// covariance) if it has one. The `[fit]` tables are not configuration and are set aside.
    pub fn fragment_from_file(path: &Path) -> Result<(Config, Option<FitCovariance>), ConfigError> {
        let name = path.display().to_string();
        let text = read_input(path).map_err(|e| ConfigError {
            file: name.clone(),
            line: None,
            key: None,
            message: format!("cannot read the configuration fragment: {e}"),
        })?;
        Config::fragment_from_str(&name, &text, path.parent())
    }

    /// [`Config::fragment_from_file`] of text.
    pub fn fragment_from_str(
        name: &str,
        text: &str,
        base_dir: Option<&Path>,
    ) -> Result<(Config, Option<FitCovariance>), ConfigError> {
        // blank the [fit] and [fit.*] tables, keeping the line numbers of the rest
        let mut in_fit = false;
        let mut kept = String::with_capacity(text.len());
        let mut fit = String::new();
        for l in text.lines() {
            let t = l.trim();
            let header = t.starts_with('[') && !t.contains('=') && {
                let h = t.split('#').next().unwrap_or("").trim();
                h.ends_with(']')
            };
            if header {
                let h = t.trim_start_matches('[').trim_start();
                in_fit = h.starts_with("fit]") || h.starts_with("fit.") || h.starts_with("fit ");
            }
            let (to, blank) = if in_fit {
                (&mut fit, &mut kept)
            } else {
                (&mut kept, &mut fit)
            };
            to.push_str(l);
            to.push('\n');
            blank.push('\n');
        }
        let has_settings = kept.lines().any(|l| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#')
        });
        let mut cfg = if has_settings {
            Config::from_str(name, &kept, base_dir)?
        } else {
            Config {
                name: name.to_string(),
                base_dir: base_dir.map(Path::to_path_buf),
                entries: BTreeMap::new(),
                tables: BTreeMap::new(),
                notes: Vec::new(),
            }
        };
        for e in cfg.entries.values_mut() {
            if let Origin::File { line } = e.origin {
                e.origin = Origin::Fragment {
                    file: name.to_string(),
                    line,
                };
            }
        }
        let cov = if fit.trim().is_empty() {
            None
        } else {
            Some(parse_fit_table(name, &fit)?)
        };
        Ok((cfg, cov))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_one_based() {
        let t = "a\nb\nc";
        assert_eq!(line_of(t, 0), 1);
        assert_eq!(line_of(t, 2), 2);
        assert_eq!(line_of(t, 4), 3);
    }

    #[test]
    fn toml_floats_keep_their_values() {
        let c = Config::from_str(
            "t",
            "[simulation]\nduration = 1_000.5\nrtol = nan\nmax_step = +inf\n",
            None,
        )
        .unwrap();
        assert_eq!(
            c.entry("simulation.duration").unwrap().value,
            Raw::Float(1000.5)
        );
        assert!(matches!(c.entry("simulation.rtol").unwrap().value, Raw::Float(x) if x.is_nan()));
        assert_eq!(
            c.entry("simulation.max_step").unwrap().value,
            Raw::Float(f64::INFINITY)
        );
    }
}
