//! Measured data for `smasim fit`: a CSV file with a header whose names carry the unit
//! (`temperature_C`, `strain_pct`, `stress_MPa`, `time_s`, ...), or the whitespace-separated text
//! that test rigs write with the same names. Values are converted to SI at once; every error names
//! the file, the line and the column. A `trace.csv` of `smasim simulate` reads too (its columns
//! that are not measurements here, such as `martensite_fraction`, are skipped).
//!
//! ```
//! use smasim_config::data::{Dataset, Quantity};
//! let d = Dataset::from_str("rig.csv", "temperature_C,strain_pct\n20,4.1\n100,0.2\n").unwrap();
//! let t = d.column(Quantity::Temperature).unwrap();
//! assert!((t[0] - 293.15).abs() < 1e-12);
//! assert!((d.column(Quantity::Strain).unwrap()[0] - 0.041).abs() < 1e-15);
//! ```

use crate::config::{clip, read_input, MAX_QUOTE_CHARS};
use std::path::{Path, PathBuf};

/// What a column measures (SI inside).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// s
    Time,
    /// K
    Temperature,
    /// fraction
    Strain,
    /// Pa
    Stress,
    /// A
    Current,
    /// V
    Voltage,
    /// Ω
    Resistance,
    /// m
    Stroke,
    /// N
    Force,
}

impl Quantity {
    /// The SI unit the values are held in.
    pub const fn unit(self) -> &'static str {
        match self {
            Quantity::Time => "s",
            Quantity::Temperature => "K",
            Quantity::Strain => "",
            Quantity::Stress => "Pa",
            Quantity::Current => "A",
            Quantity::Voltage => "V",
            Quantity::Resistance => "Ω",
            Quantity::Stroke => "m",
            Quantity::Force => "N",
        }
    }

    /// A name for messages ("temperature").
    pub const fn name(self) -> &'static str {
        match self {
            Quantity::Time => "time",
            Quantity::Temperature => "temperature",
            Quantity::Strain => "strain",
            Quantity::Stress => "stress",
            Quantity::Current => "current",
            Quantity::Voltage => "voltage",
            Quantity::Resistance => "resistance",
            Quantity::Stroke => "stroke",
            Quantity::Force => "force",
        }
    }

    /// The header names that hold this quantity.
    pub fn names(self) -> Vec<&'static str> {
        COLUMNS
            .iter()
            .filter(|c| c.quantity == self)
            .map(|c| c.name)
            .collect()
    }
}

/// One accepted header name: value_SI = value·scale + offset.
struct ColumnName {
    name: &'static str,
    quantity: Quantity,
    scale: f64,
    offset: f64,
}

const fn col(name: &'static str, quantity: Quantity, scale: f64, offset: f64) -> ColumnName {
    ColumnName {
        name,
        quantity,
        scale,
        offset,
    }
}

/// The columns a header names, each with its conversion, and which fields of a row are read.
type HeaderColumns = (Vec<(Column, &'static ColumnName)>, Vec<bool>);

/// Every accepted header name and its conversion to SI.
const COLUMNS: &[ColumnName] = &[
    col("time_s", Quantity::Time, 1.0, 0.0),
    col("time_ms", Quantity::Time, 1e-3, 0.0),
    col("temperature_C", Quantity::Temperature, 1.0, 273.15),
    col("temperature_K", Quantity::Temperature, 1.0, 0.0),
    col("strain", Quantity::Strain, 1.0, 0.0),
    col("strain_pct", Quantity::Strain, 0.01, 0.0),
    col("stress_Pa", Quantity::Stress, 1.0, 0.0),
    col("stress_MPa", Quantity::Stress, 1e6, 0.0),
    col("current_A", Quantity::Current, 1.0, 0.0),
    col("current_mA", Quantity::Current, 1e-3, 0.0),
    col("voltage_V", Quantity::Voltage, 1.0, 0.0),
    col("resistance_ohm", Quantity::Resistance, 1.0, 0.0),
    col("stroke_m", Quantity::Stroke, 1.0, 0.0),
    col("stroke_mm", Quantity::Stroke, 1e-3, 0.0),
    col("force_N", Quantity::Force, 1.0, 0.0),
];

/// Every accepted header name, for messages.
pub fn accepted_names() -> Vec<&'static str> {
    COLUMNS.iter().map(|c| c.name).collect()
}

/// Bad data: the file, the line (1-based) and the column where the problem is, and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", crate::error::render_located(&self.file, self.line, None, &self.located()))]
pub struct DataError {
    pub file: String,
    pub line: Option<usize>,
    /// The column's header name (or its 1-based number when the header is the problem).
    pub column: Option<String>,
    pub message: String,
}

impl DataError {
    fn located(&self) -> String {
        match &self.column {
            Some(c) => format!("column `{c}`: {}", self.message),
            None => self.message.clone(),
        }
    }

    /// An error about a whole file (no line), e.g. too few points for the parameters.
    pub fn file(file: &str, column: Option<&str>, message: impl Into<String>) -> Self {
        DataError {
            file: file.to_string(),
            line: None,
            column: column.map(str::to_string),
            message: message.into(),
        }
    }
}

impl From<DataError> for crate::Error {
    fn from(e: DataError) -> Self {
        crate::Error::Input(e.to_string())
    }
}

/// One column: its quantity, its header as written, SI values.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub quantity: Quantity,
    pub header: String,
    pub values: Vec<f64>,
}

/// A table of measurements in SI, with the file line of every row.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// The file's name as given (for messages and reports).
    pub file: String,
    pub columns: Vec<Column>,
    /// 1-based file line of each row.
    pub lines: Vec<usize>,
}

/// Most rows read from one file.
pub const MAX_ROWS: usize = 1_000_000;

impl Dataset {
    /// Reads a data file (see the module documentation).
    pub fn from_file(path: &Path) -> Result<Dataset, DataError> {
        let name = path.display().to_string();
        let text = read_input(path)
            .map_err(|e| DataError::file(&name, None, format!("cannot read the data file: {e}")))?;
        Dataset::from_str(&name, &text)
    }

    /// Reads data from text; `file` names it in messages.
    #[allow(clippy::should_implement_trait)]
    pub fn from_str(file: &str, text: &str) -> Result<Dataset, DataError> {
        let fail = |line: Option<usize>, column: Option<String>, message: String| DataError {
            file: file.to_string(),
            line,
            column,
            message,
        };
        let mut rows = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((hline, header)) = rows.next() else {
            return Err(fail(
                None,
                None,
                format!(
                    "the file holds no data: expected a header row naming the columns ({})",
                    accepted_names().join(", ")
                ),
            ));
        };
        let comma = header.contains(',');
        let split = |l: &str| -> Vec<String> {
            if comma {
                l.split(',').map(|f| f.trim().to_string()).collect()
            } else {
                l.split_whitespace().map(str::to_string).collect()
            }
        };
        let (mut columns, read) = Self::header_columns(&split(header), hline, &fail)?;
        let mut lines = Vec::new();
        for (ln, l) in rows {
            if lines.len() >= MAX_ROWS {
                return Err(fail(
                    Some(ln),
                    None,
                    format!("more than {MAX_ROWS} rows: thin the data first"),
                ));
            }
            let all = split(l);
            if all.len() != read.len() {
                return Err(fail(
                    Some(ln),
                    None,
                    format!(
                        "expected {} values (as the header names), found {}",
                        read.len(),
                        all.len()
                    ),
                ));
            }
            Self::read_row(&mut columns, &all, &read, ln, &fail)?;
            lines.push(ln);
        }
        if lines.is_empty() {
            return Err(fail(
                Some(hline),
                None,
                "the header is followed by no data rows".into(),
            ));
        }
        let d = Dataset {
            file: file.to_string(),
            columns: columns.into_iter().map(|(c, _)| c).collect(),
            lines,
        };
        d.check_values()?;
        Ok(d)
    }

    /// The columns a header row names, each with its unit conversion, and which fields of a row
    /// are read (the other columns of a smasim trace.csv are skipped); an error locates an unknown
    /// or repeated column.
    fn header_columns(
        names: &[String],
        hline: usize,
        fail: &impl Fn(Option<usize>, Option<String>, String) -> DataError,
    ) -> Result<HeaderColumns, DataError> {
        let mut columns: Vec<(Column, &ColumnName)> = Vec::new();
        let mut read: Vec<bool> = Vec::new();
        for (j, n) in names.iter().enumerate() {
            let n = n.trim_matches('"');
            let skipped = smasim_core::trace::header(true).contains(&n)
                && !COLUMNS.iter().any(|c| c.name == n);
            read.push(!skipped);
            if skipped {
                continue;
            }
            let Some(c) = COLUMNS.iter().find(|c| c.name == n) else {
                return Err(fail(
                    Some(hline),
                    Some(format!("{} ({})", clip(n, MAX_QUOTE_CHARS), j + 1)),
                    unknown_column_message(n),
                ));
            };
            if let Some((prev, _)) = columns.iter().find(|(p, _)| p.quantity == c.quantity) {
                return Err(fail(
                    Some(hline),
                    Some(n.to_string()),
                    format!(
                        "repeats the {} already given by column `{}`",
                        c.quantity.name(),
                        prev.header
                    ),
                ));
            }
            columns.push((
                Column {
                    quantity: c.quantity,
                    header: n.to_string(),
                    values: Vec::new(),
                },
                c,
            ));
        }
        Ok((columns, read))
    }

    /// Appends the read fields of data row `ln` to their columns, converted to SI; an error
    /// locates a field that is not a finite number.
    fn read_row(
        columns: &mut [(Column, &ColumnName)],
        all: &[String],
        read: &[bool],
        ln: usize,
        fail: &impl Fn(Option<usize>, Option<String>, String) -> DataError,
    ) -> Result<(), DataError> {
        let fields: Vec<&String> = all
            .iter()
            .zip(read)
            .filter(|(_, r)| **r)
            .map(|(f, _)| f)
            .collect();
        for ((c, conv), f) in columns.iter_mut().zip(fields) {
            let v: f64 = f.parse().map_err(|_| {
                fail(
                    Some(ln),
                    Some(c.header.clone()),
                    format!("expected a number, found \"{}\"", clip(f, MAX_QUOTE_CHARS)),
                )
            })?;
            if !v.is_finite() {
                return Err(fail(
                    Some(ln),
                    Some(c.header.clone()),
                    format!("expected a finite number, found {f}"),
                ));
            }
            c.values.push(v * conv.scale + conv.offset);
        }
        Ok(())
    }

    /// Physical checks: time strictly increasing, absolute temperatures positive.
    fn check_values(&self) -> Result<(), DataError> {
        for c in &self.columns {
            let bad = match c.quantity {
                Quantity::Time => c.values.windows(2).position(|w| w[1] <= w[0]).map(|i| {
                    (
                        i + 1,
                        "time must increase strictly from row to row".to_string(),
                    )
                }),
                Quantity::Temperature => c.values.iter().position(|&v| v <= 0.0).map(|i| {
                    (
                        i,
                        "the temperature is at or below absolute zero".to_string(),
                    )
                }),
                Quantity::Resistance => c
                    .values
                    .iter()
                    .position(|&v| v <= 0.0)
                    .map(|i| (i, "a resistance must be positive".to_string())),
                _ => None,
            };
            if let Some((i, m)) = bad {
                return Err(DataError {
                    file: self.file.clone(),
                    line: Some(self.lines[i]),
                    column: Some(c.header.clone()),
                    message: m,
                });
            }
        }
        Ok(())
    }

    /// The SI values of a quantity, if a column holds it.
    pub fn column(&self, q: Quantity) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|c| c.quantity == q)
            .map(|c| c.values.as_slice())
    }

    /// The header of a quantity's column, if there is one.
    pub fn header(&self, q: Quantity) -> Option<&str> {
        self.columns
            .iter()
            .find(|c| c.quantity == q)
            .map(|c| c.header.as_str())
    }

    /// The values of a quantity the caller needs; the error names the accepted headers.
    pub fn require(&self, q: Quantity, why: &str) -> Result<&[f64], DataError> {
        self.column(q).ok_or_else(|| {
            DataError::file(
                &self.file,
                None,
                format!(
                    "no {} column ({why}): expected one headed {} (the header has {})",
                    q.name(),
                    q.names().join(" or "),
                    self.columns
                        .iter()
                        .map(|c| c.header.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// Whether there are no rows (never, for a dataset that was read).
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }
}

/// The message for a header name that is not accepted, with the nearest accepted names.
fn unknown_column_message(n: &str) -> String {
    let lower = n.to_ascii_lowercase();
    let stem = lower.split(['_', ' ', '(', '[']).next().unwrap_or("");
    let near: Vec<&str> = COLUMNS
        .iter()
        .filter(|c| !stem.is_empty() && c.name.to_ascii_lowercase().starts_with(stem))
        .map(|c| c.name)
        .collect();
    if near.is_empty() {
        format!(
            "unknown column name; the accepted names (the unit after the underscore) are {}",
            accepted_names().join(", ")
        )
    } else {
        format!(
            "unknown column name (did you mean {}?); a name carries its unit after an underscore",
            near.join(" or ")
        )
    }
}

/// A data file argument: `FILE` or `FILE@STRESS` (`rig.csv@150MPa`), the stress in SI.
pub fn file_argument(arg: &str) -> Result<(PathBuf, Option<f64>), DataError> {
    if let Some((f, s)) = arg.rsplit_once('@') {
        if !Path::new(arg).exists() {
            let v = crate::units::parse(s, crate::units::Dimension::Pressure).map_err(|e| {
                DataError::file(
                    f,
                    None,
                    format!(
                        "`{arg}`: the stress after @ is not a stress ({e}); write e.g. FILE@150MPa"
                    ),
                )
            })?;
            return Ok((PathBuf::from(f), Some(v.value)));
        }
    }
    Ok((PathBuf::from(arg), None))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_in_the_header_convert_to_si() {
        let d = Dataset::from_str(
            "x",
            "# rig 3\ntime_ms temperature_K strain stress_MPa\n0 300 0.01 150\n1000 310 0.02 150\n",
        )
        .unwrap();
        assert_eq!(d.column(Quantity::Time).unwrap(), &[0.0, 1.0]);
        assert_eq!(d.column(Quantity::Stress).unwrap(), &[150e6, 150e6]);
        assert_eq!(d.lines, vec![3, 4]);
    }

    #[test]
    fn errors_name_the_line_and_column() {
        let e = Dataset::from_str("f.csv", "time_s,current_A\n0,1\n0,nan\n").unwrap_err();
        assert_eq!((e.line, e.column.as_deref()), (Some(3), Some("current_A")));
        let e = Dataset::from_str("f.csv", "time_s,current_A\n0,1\n0,2\n").unwrap_err();
        assert_eq!((e.line, e.column.as_deref()), (Some(3), Some("time_s")));
        let e = Dataset::from_str("f.csv", "time,current_A\n0,1\n").unwrap_err();
        assert!(e.to_string().contains("time_s"), "{e}");
        assert_eq!(e.line, Some(1));
        let e = Dataset::from_str("f.csv", "time_s,current_A\n0,1,3\n").unwrap_err();
        assert_eq!(e.line, Some(2));
    }

    #[test]
    fn a_stress_after_the_at_sign() {
        let (p, s) = file_argument("nosuch.csv@150MPa").unwrap();
        assert_eq!(p, PathBuf::from("nosuch.csv"));
        assert!((s.unwrap() - 150e6).abs() < 1e-3);
        assert!(file_argument("a.csv@hot").is_err());
    }
}
