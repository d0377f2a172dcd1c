//! A value as written, before it is checked against its key, and where it came from.

use crate::units::fmt_num;

/// A value as written, before it is checked against its key.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Raw {
    Str(String),
    Int(i64),
    Float(f64),
    Bool(bool),
    Datetime(String),
    /// Items with the line each starts on (None for `--set` values).
    Array(Vec<(Raw, Option<usize>)>),
    Table,
}

/// Longest piece of the user's text quoted back in a message, in characters.
pub const MAX_QUOTE_CHARS: usize = 200;

/// `s` cut to `max` characters, with an ellipsis and the full length when cut (a 10 MB
/// single-line file must not be echoed into stderr).
pub fn clip(s: &str, max: usize) -> String {
    match s.char_indices().nth(max) {
        None => s.to_string(),
        Some((i, _)) => format!("{}… ({} characters)", &s[..i], s.chars().count()),
    }
}

/// [`clip`] applied to every line of a message.
pub fn clip_lines(s: &str, max: usize) -> String {
    s.lines()
        .map(|l| clip(l, max))
        .collect::<Vec<_>>()
        .join("\n")
}

impl Raw {
    /// What the user wrote, for "found ..." in messages.
    pub(crate) fn describe(&self) -> String {
        match self {
            Raw::Str(s) if s.is_empty() => "an empty string".into(),
            Raw::Str(s) => format!("\"{}\"", clip(s, MAX_QUOTE_CHARS)),
            Raw::Int(i) => i.to_string(),
            Raw::Float(x) if x.is_nan() => "nan".into(),
            Raw::Float(x) if x.is_infinite() => {
                if *x > 0.0 {
                    "inf".into()
                } else {
                    "-inf".into()
                }
            }
            Raw::Float(x) => fmt_num(*x),
            Raw::Bool(b) => b.to_string(),
            Raw::Datetime(d) => format!("the date-time {d}"),
            Raw::Array(_) => "an array".into(),
            Raw::Table => "a table".into(),
        }
    }
}

/// Where a value came from.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Origin {
    File {
        line: usize,
    },
    Set {
        assignment: String,
    },
    /// A line of a fragment merged with `--with FILE`.
    Fragment {
        file: String,
        line: usize,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry {
    pub(crate) value: Raw,
    pub(crate) origin: Origin,
    /// The key as the user wrote it (`wire.diameter` for the actuator's diameter given in `[wire]`).
    pub(crate) written: String,
}
