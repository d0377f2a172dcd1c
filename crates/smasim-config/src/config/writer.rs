//! A configuration file written by code (a design's `NN.toml`): values set by their declared keys,
//! each table's header written where its first key is, with a comment beside a value for the
//! reader. What it writes reads back through [`super::Config::from_str`].

use super::keydoc::Key;
use std::fmt::Display;

/// The text of a configuration being written, line by line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ConfigWriter {
    text: String,
    /// The table the last key or header was written in.
    table: Option<String>,
}

impl ConfigWriter {
    pub fn new() -> ConfigWriter {
        ConfigWriter::default()
    }

    /// A `# …` comment line (`text` without the `#`).
    pub fn comment(&mut self, text: &str) {
        self.line(&format!("# {text}"));
    }

    /// A line as it is (text that is not a key, or lines made elsewhere).
    pub fn line(&mut self, text: &str) {
        self.text.push_str(text);
        self.text.push('\n');
    }

    /// The header `[table]` after a blank line, also when no key of it follows (an empty
    /// `[antagonist]` copies the main actuator).
    pub fn table(&mut self, table: &str) {
        self.line(&format!("\n[{table}]"));
        self.table = Some(table.to_string());
    }

    /// `name = value` for a declared key, under its table's header (written first if the last
    /// key was of another table); `note` is a comment after it. The value is written as TOML: use
    /// [`ConfigWriter::text`] for a name or a unit string.
    pub fn set(&mut self, key: Key, value: impl Display, note: Option<&str>) {
        if self.table.as_deref() != Some(key.table()) {
            self.table(key.table());
        }
        let name = key.name();
        match note {
            Some(n) => self.line(&format!("{name} = {value}   # {n}")),
            None => self.line(&format!("{name} = {value}")),
        }
    }

    /// A number as TOML writes it back exactly (`0.1`, `2.0`, `1e-5`).
    pub fn number(&mut self, key: Key, v: f64, note: Option<&str>) {
        self.set(key, format_args!("{v:?}"), note);
    }

    /// A string value, quoted (`kind = "wire"`).
    pub fn text(&mut self, key: Key, v: &str, note: Option<&str>) {
        self.set(key, format_args!("\"{v}\""), note);
    }

    /// The text written so far.
    pub fn finish(self) -> String {
        self.text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{key, Config};

    #[test]
    fn keys_are_written_under_their_tables_and_read_back() {
        let mut w = ConfigWriter::new();
        w.comment("a wire");
        w.text(key::actuator::kind, "wire", None);
        w.number(key::actuator::diameter, 1e-4, Some("m (100 µm)"));
        w.number(key::actuator::length, 0.05, None);
        w.text(key::actuator::prestrain, "3 %", None);
        w.text(key::drive::kind, "constant", None);
        w.number(key::drive::voltage, 2.0, None);
        w.number(key::drive::source_resistance, 0.5, None);
        let text = w.finish();
        assert_eq!(
            text,
            "# a wire\n\n[actuator]\nkind = \"wire\"\ndiameter = 0.0001   # m (100 µm)\n\
             length = 0.05\nprestrain = \"3 %\"\n\n[drive]\nkind = \"constant\"\nvoltage = 2.0\n\
             source_resistance = 0.5\n"
        );
        let cfg = Config::from_str("w", &text, None).unwrap();
        assert_eq!(cfg.get_number("drive.source_resistance"), Some(0.5));
        assert_eq!(cfg.get_number("actuator.diameter"), Some(1e-4));
    }
}
