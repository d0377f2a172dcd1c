//! Library-wide error type. The command line maps `Input` and `Invalid` to exit status 2 and
//! everything else to 1.

use crate::units::{format_quantity, Dimension};
use thiserror::Error;

/// What went wrong, by who is to blame.
#[derive(Debug, Error)]
pub enum Error {
    /// Bad usage or bad input: a malformed file, an impossible value (exit status 2).
    #[error("{0}")]
    Input(String),
    /// An input value that is refused, located: the file and line it was written on (when it came
    /// from a file), the configuration key, and what is wrong (exit status 2). A binding can raise
    /// an exception carrying these fields.
    #[error("{}", render_located(file, *line, key.as_deref(), message))]
    Invalid {
        /// The file the value came from ("" when none: built in code, or a `--set` value's "--set").
        file: String,
        /// 1-based line in `file`.
        line: Option<usize>,
        /// The configuration key (`[material] austenite_finish`), or the scenario field.
        key: Option<String>,
        message: String,
    },
    /// The run itself failed: no equilibrium, no convergence, no feasible design (exit status 1).
    #[error("{0}")]
    Run(String),
    /// The run stopped at a limit of its settings: a fibre above the maximum temperature, the work
    /// budget spent (exit status 1, a failure of the run like [`Error::Run`]). `limit` names the
    /// setting by part and field, so that a configuration layer can point at where it was set.
    #[error("{message}")]
    Stopped { limit: Setting, message: String },
    /// Reading or writing a file failed (exit status 1).
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    /// Exit status of the command line for this error: 2 for bad input, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_) | Error::Invalid { .. } => 2,
            _ => 1,
        }
    }
}

/// `file:line: key `k`: message`, leaving out the parts that are absent.
pub fn render_located(file: &str, line: Option<usize>, key: Option<&str>, message: &str) -> String {
    let mut s = String::new();
    if !file.is_empty() {
        s.push_str(file);
        if let Some(l) = line {
            s.push_str(&format!(":{l}"));
        }
        s.push_str(": ");
    }
    if let Some(k) = key {
        s.push_str(&format!("key `{k}`: "));
    }
    s.push_str(message);
    s
}

/// A setting of the scenario by its part and field, as [`Invalid`] names a value (`simulation` /
/// `max_steps`); displays as `part.field`, the configuration key of the same name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Setting {
    pub part: &'static str,
    pub field: &'static str,
}

impl Setting {
    /// The temperature no fibre may pass.
    pub const MAX_TEMPERATURE: Setting = Setting::new("simulation", "max_temperature");
    /// The most integrator steps of a run.
    pub const MAX_STEPS: Setting = Setting::new("simulation", "max_steps");
    /// The simulated time.
    pub const DURATION: Setting = Setting::new("simulation", "duration");

    pub const fn new(part: &'static str, field: &'static str) -> Setting {
        Setting { part, field }
    }
}

impl std::fmt::Display for Setting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.part, self.field)
    }
}

/// Result with the library's error.
pub type Result<T> = std::result::Result<T, Error>;

/// A physically impossible value in a model type, naming its field: what `validate()` of
/// [`crate::model::material::Material`], [`crate::scenario::Scenario`] etc. return. The part and
/// field are the configuration's table and key name (`material` / `austenite_finish`), so the
/// configuration layer can point at the line the value came from.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{part}.{field}: {message}")]
pub struct Invalid {
    /// The part of the scenario: `material`, `actuator`, `antagonist`, `environment`, `load`,
    /// `drive`, `antagonist_drive`, `supply`, `simulation`.
    pub part: &'static str,
    /// The field at fault, by its configuration key name within the part.
    pub field: &'static str,
    /// Another field of the same part the check compares with (A_s for A_f > A_s): a
    /// configuration layer blames whichever of the two the user wrote.
    pub related: Option<&'static str>,
    /// The refused value, SI.
    pub value: f64,
    /// What is accepted, when the message is "expected {expected}, found {value}" (so that a
    /// configuration layer can quote the value as the user wrote it).
    pub expected: Option<String>,
    /// The whole message, with the value in SI.
    pub message: String,
}

impl Invalid {
    /// "expected {expected}, found {value}" for a value of dimension `d`.
    pub fn expected(
        part: &'static str,
        field: &'static str,
        value: f64,
        d: Dimension,
        expected: impl Into<String>,
    ) -> Invalid {
        let expected = expected.into();
        Invalid {
            part,
            field,
            related: None,
            value,
            message: format!("expected {expected}, found {}", format_quantity(value, d)),
            expected: Some(expected),
        }
    }

    /// A message of its own (an order between two fields, a count that does not divide).
    pub fn message(
        part: &'static str,
        field: &'static str,
        related: Option<&'static str>,
        value: f64,
        message: impl Into<String>,
    ) -> Invalid {
        Invalid {
            part,
            field,
            related,
            value,
            expected: None,
            message: message.into(),
        }
    }

    /// The same error for another part (the antagonist's actuator and drive).
    pub fn in_part(self, part: &'static str) -> Invalid {
        Invalid { part, ..self }
    }

    /// `part.field`.
    pub fn path(&self) -> String {
        format!("{}.{}", self.part, self.field)
    }
}

impl From<Invalid> for Error {
    fn from(e: Invalid) -> Self {
        Error::Invalid {
            file: String::new(),
            line: None,
            key: Some(e.path()),
            message: e.message,
        }
    }
}

/// Checks for `validate()`: each names the part and field.
pub(crate) mod check {
    use super::Invalid;
    use crate::units::Dimension;

    pub fn positive(
        part: &'static str,
        field: &'static str,
        v: f64,
        d: Dimension,
    ) -> Result<(), Invalid> {
        if v > 0.0 {
            Ok(())
        } else {
            Err(Invalid::expected(
                part,
                field,
                v,
                d,
                format!("{} > 0", d.name()),
            ))
        }
    }

    pub fn non_negative(
        part: &'static str,
        field: &'static str,
        v: f64,
        d: Dimension,
    ) -> Result<(), Invalid> {
        if v >= 0.0 {
            Ok(())
        } else {
            Err(Invalid::expected(
                part,
                field,
                v,
                d,
                format!("{} >= 0", d.name()),
            ))
        }
    }

    pub fn finite(
        part: &'static str,
        field: &'static str,
        v: f64,
        d: Dimension,
    ) -> Result<(), Invalid> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(Invalid::expected(
                part,
                field,
                v,
                d,
                format!("{} (finite)", d.name()),
            ))
        }
    }
}
