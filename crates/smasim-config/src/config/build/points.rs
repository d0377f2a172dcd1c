//! The points of a drive table (`[drive] points`) and the rows of a drive CSV: `[time, value]`
//! pairs with strictly increasing times, the value a current, voltage, power or temperature.

use super::super::schema::{MAX_DRIVE_POINTS, MIN_TEMPERATURE, NITI_MELTING_POINT};
use super::super::Raw;
use super::value::{quantity_of, within_limits};
use crate::config::key;
use crate::units::{self, fmt_num, format_quantity, Dimension};

/// (time s, current A) pairs of a table drive.
pub(super) type Points = Vec<(f64, f64)>;

/// What a drive table's second column holds: a current (the default) or a temperature
/// (`[drive] kind = "temperature"`), with its name and an example for the messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Column {
    pub dim: Dimension,
    pub name: &'static str,
    pub example: &'static str,
}

/// A current column (table and csv drives).
pub(crate) const CURRENT: Column = Column {
    dim: Dimension::Current,
    name: "current",
    example: "(e.g. [[0, 0], [\"10 ms\", \"1 A\"], [\"60 ms\", 0]])",
};

/// A voltage column (table and csv drives with `source = "voltage"`).
pub(crate) const VOLTAGE: Column = Column {
    dim: Dimension::Voltage,
    name: "voltage",
    example: "(e.g. [[0, 0], [\"10 ms\", \"5 V\"], [\"60 ms\", 0]])",
};

/// A power column (table and csv drives with `source = "power"`).
pub(crate) const POWER: Column = Column {
    dim: Dimension::Power,
    name: "power",
    example: "(e.g. [[0, 0], [\"10 ms\", \"2 W\"], [\"60 ms\", 0]])",
};

/// A temperature column (the prescribed-temperature drive): numbers in kelvin or unit strings.
pub(crate) const TEMPERATURE: Column = Column {
    dim: Dimension::Temperature,
    name: "temperature",
    example: "(e.g. [[0, \"20 degC\"], [\"600 s\", \"120 degC\"], [\"1200 s\", \"20 degC\"]])",
};

/// `[[time, current], ...]` with strictly increasing times; errors carry the item's line.
pub(super) fn points_of(raw: &Raw) -> Result<Points, (String, Option<usize>)> {
    points_in(raw, CURRENT)
}

/// `[[time, value], ...]` with the value of `col`'s dimension and strictly increasing times; errors
/// carry the item's line.
pub(super) fn points_in(raw: &Raw, col: Column) -> Result<Points, (String, Option<usize>)> {
    let example = col.example;
    let pair_name = format!("[time, {}]", col.name);
    let Raw::Array(items) = raw else {
        return Err((
            format!(
                "expected an array of {pair_name} pairs {example}, found {}",
                raw.describe()
            ),
            None,
        ));
    };
    if items.is_empty() {
        return Err((
            format!("needs at least one {pair_name} pair {example}"),
            None,
        ));
    }
    if items.len() > MAX_DRIVE_POINTS {
        return Err((too_many_points(items.len()), None));
    }
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(items.len());
    for (n, (item, line)) in items.iter().enumerate() {
        let n = n + 1;
        let pair = match item {
            Raw::Array(p) if p.len() == 2 => p,
            other => {
                return Err((
                    format!(
                        "point {n}: expected a {pair_name} pair, found {}",
                        match other {
                            Raw::Array(p) => format!("an array of {} values", p.len()),
                            o => o.describe(),
                        }
                    ),
                    *line,
                ))
            }
        };
        let t = quantity_of(&pair[0].0, Dimension::Time)
            .and_then(|p| point_limits(p.value, Dimension::Time))
            .map_err(|m| (format!("point {n}: time: {m}"), *line))?;
        let i = quantity_of(&pair[1].0, col.dim)
            .and_then(|p| point_limits(p.value, col.dim))
            .map_err(|m| (format!("point {n}: {}: {m}", col.name), *line))?;
        if let Some(&(t0, _)) = out.last() {
            if t <= t0 {
                return Err((
                    format!(
                        "point {n}: time {} s is not after the previous point's {} s (times must be strictly increasing)",
                        fmt_num(t),
                        fmt_num(t0)
                    ),
                    *line,
                ));
            }
        }
        out.push((t, i));
    }
    Ok(out)
}

pub(super) fn too_many_points(n: usize) -> String {
    format!(
        "a drive of {n} points; at most {MAX_DRIVE_POINTS} are accepted (each point restarts the integrator): resample the drive"
    )
}

/// A drive point's time or current within the bounds of `[drive] start` and `[drive] current`.
pub(super) fn point_limits(v: f64, d: Dimension) -> Result<f64, String> {
    if d == Dimension::Temperature {
        // a prescribed fibre temperature: from the lowest the model takes to NiTi's melting point
        return if (MIN_TEMPERATURE..NITI_MELTING_POINT).contains(&v) {
            Ok(v)
        } else {
            Err(format!(
                "expected a temperature from {} K ({}) to below 1310 °C (NiTi melts), found {} K",
                fmt_num(MIN_TEMPERATURE),
                format_quantity(MIN_TEMPERATURE, d),
                fmt_num(v)
            ))
        };
    }
    let key = if d == Dimension::Time {
        &key::drive::start
    } else {
        &key::drive::current
    };
    within_limits(key, v, d)
        .map(|()| v)
        .map_err(|m| format!("{m}, found {}", fmt_num(v)))
}

/// Whether the first field of a CSV row is a column name: it starts with a letter and is not a
/// spelled non-finite number (`nan,0` is a bad row, not a header).
pub(super) fn looks_like_header(field: &str) -> bool {
    let lower = field.trim_start_matches(['+', '-']).to_ascii_lowercase();
    let word: String = lower.chars().take_while(|c| c.is_alphabetic()).collect();
    field.chars().next().is_some_and(char::is_alphabetic)
        && !matches!(word.as_str(), "nan" | "inf" | "infinity")
}

/// The data rows of a CSV text as (1-based row, trimmed line, fields): blank and `#` lines and a
/// header on the first of the rest left out; the fields split on the first of `,` `;` tab the line
/// holds, else on spaces, each trimmed of spaces and quotes.
pub(super) fn csv_rows(text: &str) -> impl Iterator<Item = (usize, &str, Vec<&str>)> {
    let mut header_allowed = true;
    text.lines().enumerate().filter_map(move |(i, line)| {
        let l = line.trim().trim_start_matches('\u{feff}');
        if l.is_empty() || l.starts_with('#') {
            return None;
        }
        let sep = [',', ';', '\t']
            .into_iter()
            .find(|c| l.contains(*c))
            .unwrap_or(' ');
        let fields: Vec<&str> = l
            .split(sep)
            .map(|f| f.trim().trim_matches('"').trim())
            .filter(|f| !f.is_empty())
            .collect();
        let header = header_allowed && fields.first().is_some_and(|f| looks_like_header(f));
        header_allowed = false;
        (!header).then_some((i + 1, l, fields))
    })
}

/// Rows of `time, current` from a CSV text (header optional); errors carry the 1-based row.
#[cfg(test)]
pub(crate) fn parse_csv(text: &str) -> Result<Points, (Option<usize>, String)> {
    parse_csv_in(text, CURRENT)
}

/// Rows of `time, value` with the value of `col`'s dimension (header optional); errors carry the
/// 1-based row.
pub(crate) fn parse_csv_in(text: &str, col: Column) -> Result<Points, (Option<usize>, String)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (row, l, fields) in csv_rows(text) {
        if fields.len() != 2 {
            return Err((
                Some(row),
                format!(
                    "expected two columns (time, {}), found {}: \"{l}\"",
                    col.name,
                    fields.len()
                ),
            ));
        }
        let t = units::parse(fields[0], Dimension::Time)
            .map_err(|e| e.0)
            .and_then(|p| point_limits(p.value, Dimension::Time))
            .map_err(|e| (Some(row), format!("time: {e}")))?;
        let c = units::parse(fields[1], col.dim)
            .map_err(|e| e.0)
            .and_then(|p| point_limits(p.value, col.dim))
            .map_err(|e| (Some(row), format!("{}: {e}", col.name)))?;
        if let Some(&(t0, _)) = out.last() {
            if t <= t0 {
                return Err((
                    Some(row),
                    format!(
                        "time {} s is not after the previous row's {} s (times must be strictly increasing)",
                        fmt_num(t),
                        fmt_num(t0)
                    ),
                ));
            }
        }
        if out.len() == MAX_DRIVE_POINTS {
            return Err((Some(row), too_many_points(out.len() + 1)));
        }
        out.push((t, c));
    }
    if out.is_empty() {
        return Err((None, format!("holds no rows of time, {}", col.name)));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_rows_with_and_without_header() {
        assert_eq!(
            parse_csv("time_s,current_A\n0,0\n0.01,1.5\n").unwrap(),
            vec![(0.0, 0.0), (0.01, 1.5)]
        );
        assert_eq!(
            parse_csv("0,0\n\"10 ms\",\"500 mA\"\n").unwrap(),
            vec![(0.0, 0.0), (0.01, 0.5)]
        );
        let e = parse_csv("t,i\n0,0\n0.1,abc\n").unwrap_err();
        assert_eq!(e.0, Some(3));
        let e = parse_csv("0,0,1\n").unwrap_err();
        assert_eq!(e.0, Some(1));
        assert!(parse_csv("# nothing\n").is_err());
        let e = parse_csv("0,0\n0,1\n").unwrap_err();
        assert!(e.1.contains("strictly increasing"));
    }

    #[test]
    fn a_non_finite_first_row_is_an_error_not_a_header() {
        // a spelled non-finite number is a bad row, not a header, and never a time
        let e = parse_csv("nan,0\n0.1,1\n").unwrap_err();
        assert_eq!(e.0, Some(1));
        assert!(e.1.contains("NaN"), "{}", e.1);
        let e = parse_csv("time,current\n-inf,0\n").unwrap_err();
        assert_eq!(e.0, Some(2));
        let e = parse_csv("Infinity,0\n").unwrap_err();
        assert_eq!(e.0, Some(1));
        assert_eq!(parse_csv("t,i\n0,0\n").unwrap(), vec![(0.0, 0.0)]);
    }

    #[test]
    fn drive_points_are_bounded() {
        let rows: String = (0..=MAX_DRIVE_POINTS).map(|i| format!("{i},0\n")).collect();
        let e = parse_csv(&rows).unwrap_err();
        assert!(e.1.contains("at most 100000"), "{}", e.1);
        assert!(parse_csv("1e300,0\n")
            .unwrap_err()
            .1
            .contains("accepted range"));
    }
}
