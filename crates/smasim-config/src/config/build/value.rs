//! One value as written, checked against its key alone: an integer within its bounds, a quantity
//! with its unit and accepted magnitude, a name, a path.

use super::super::schema::{self, integer_bounds};
use super::super::{canonical, limits};
use super::super::{key_doc, suggest, KeyKind, Raw};
use crate::config::key;
use crate::units::{self, fmt_num, Dimension, Parsed};

pub(super) fn integer_value(raw: &Raw) -> Option<i64> {
    match raw {
        Raw::Int(i) => Some(*i),
        Raw::Float(x) if x.is_finite() && x.fract() == 0.0 && x.abs() < 9.0e15 => Some(*x as i64),
        Raw::Str(s) => {
            let t = s.trim();
            t.parse::<i64>().ok().or_else(|| {
                t.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite() && x.fract() == 0.0 && x.abs() < 9.0e15)
                    .map(|x| x as i64)
            })
        }
        _ => None,
    }
}

/// An integer key's value within its bounds.
pub(super) fn integer_of(key: &str, raw: &Raw) -> Result<i64, String> {
    let (lo, hi) = integer_bounds(key);
    let expected = if hi < i64::MAX / 2 {
        format!("an integer between {lo} and {hi}")
    } else if lo > i64::MIN {
        format!("an integer >= {lo}")
    } else {
        "an integer".to_string()
    };
    match integer_value(raw) {
        Some(i) if i >= lo && i <= hi => Ok(i),
        Some(i) if i < lo => Err(format!("expected an integer >= {lo}, found {i}")),
        Some(i) => Err(format!("expected {expected}, found {i}")),
        _ => Err(format!("expected {expected}, found {}", raw.describe())),
    }
}

/// A quantity of dimension `d` from a number (SI) or a string with a unit.
pub(super) fn quantity_of(raw: &Raw, d: Dimension) -> Result<Parsed, String> {
    match raw {
        Raw::Int(i) => units::from_number(*i as f64, d).map_err(|e| e.0),
        Raw::Float(x) => units::from_number(*x, d).map_err(|e| e.0),
        Raw::Str(s) => units::parse(s, d).map_err(|e| e.0),
        other => Err(format!(
            "expected {} (e.g. \"{}\" or a plain number in {}), found {}",
            d.name(),
            d.example(),
            d.si_unit(),
            other.describe()
        )),
    }
}

/// Standard gravity g_n, m/s² (CGPM 1901; ISO 80000-3): a dead weight given as a mass pulls m g_n.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Force keys that also take a mass, read as its weight m g_n (`[load] force = "500 g"` is 4.903 N).
pub const WEIGHT_KEYS: &[&str] = &[key::load::force.as_str()];

/// What a weight key's error says it expects.
pub(super) const FORCE_OR_MASS: &str =
    "expected a force (e.g. \"4 N\") or a hanging mass (e.g. \"500 g\", its weight m g)";

/// A force, or a hanging mass read as its weight m g_n (g_n = [`STANDARD_GRAVITY`]), N: "4.9 N",
/// or "500 g" for 4.903 N; a plain number is a force in N (SI). What a weight key (`[load] force`)
/// and `design --force` take.
pub fn force_or_weight(text: &str) -> Result<Parsed, units::UnitError> {
    let force = units::parse(text, Dimension::Force);
    if force.is_err() {
        if let Ok(m) = units::parse(text, Dimension::Mass) {
            return Ok(Parsed {
                value: m.value * STANDARD_GRAVITY,
                warning: m.warning,
            });
        }
    }
    force.map_err(|e| {
        units::UnitError(e.0.replacen("expected a force (e.g. \"4 N\")", FORCE_OR_MASS, 1))
    })
}

/// As [`quantity_of`] for `key`: a weight key also takes a mass (its weight m g_n, N).
pub(crate) fn quantity_of_key(key: &str, raw: &Raw, d: Dimension) -> Result<Parsed, String> {
    if d != Dimension::Force || !WEIGHT_KEYS.contains(&key) {
        return quantity_of(raw, d);
    }
    if let Raw::Str(s) = raw {
        return force_or_weight(s).map_err(|e| e.0);
    }
    quantity_of(raw, d).map_err(|e| e.replacen("expected a force (e.g. \"4 N\")", FORCE_OR_MASS, 1))
}

/// A bound in words for messages: "10 m", "1000 K (726.85 °C)".
pub(super) fn bound_text(v: f64, d: Dimension) -> String {
    schema::bound_text(v, d, true)
}

/// Checks a value against its key's [`super::limits`] (sign and order are checked elsewhere:
/// only positive values below the minimum, and magnitudes above the maximum, fail here). The
/// error is "expected ..." without the "found" part.
pub(super) fn within_limits(key: &str, v: f64, d: Dimension) -> Result<(), String> {
    let Some(l) = limits(key) else {
        return Ok(());
    };
    if v.abs() > l.max || (v > 0.0 && v < l.min) {
        let range = if l.min > 0.0 {
            format!("from {} to {}", bound_text(l.min, d), bound_text(l.max, d))
        } else if d == Dimension::Temperature {
            format!("of at most {}", bound_text(l.max, d))
        } else {
            format!("of magnitude at most {}", bound_text(l.max, d))
        };
        if d == Dimension::Temperature && v > 0.0 && v < l.min {
            return Err(format!(
                "expected {} {range} (below {} the model's air properties fail; a plain number is \
                 kelvin: write \"{} degC\" for Celsius)",
                d.name(),
                bound_text(l.min, d),
                fmt_num(v)
            ));
        }
        return Err(format!(
            "expected {} {range} (the accepted range: beyond it the model's arithmetic overflows or its work is unbounded)",
            d.name()
        ));
    }
    Ok(())
}

/// Checks an SI value against the accepted range of a numeric key (for sweeps, designs and fits
/// that choose values themselves); the error says what is accepted.
pub fn check_limits(key: &str, v: f64) -> Result<(), String> {
    let d = match key_doc(&canonical(key)).map(|d| d.kind) {
        Some(KeyKind::Quantity(d)) => d,
        Some(KeyKind::Integer) => {
            let raw = if v.fract() == 0.0 && v.abs() < 9.0e15 {
                Raw::Int(v as i64)
            } else {
                Raw::Float(v)
            };
            return integer_of(key, &raw).map(|_| ());
        }
        _ => Dimension::Dimensionless,
    };
    within_limits(key, v, d).map_err(|m| format!("{m}, found {}", bound_text(v, d)))
}

/// One of the allowed names (case is ignored).
pub(super) fn text_of(raw: &Raw, allowed: &'static [&'static str]) -> Result<&'static str, String> {
    let list = allowed
        .iter()
        .map(|a| format!("\"{a}\""))
        .collect::<Vec<_>>()
        .join(", ");
    match raw {
        Raw::Str(s) => {
            if let Some(a) = allowed.iter().find(|a| a.eq_ignore_ascii_case(s.trim())) {
                return Ok(a);
            }
            let hint = suggest(s, allowed.iter().copied())
                .map(|a| format!(" (did you mean \"{a}\"?)"))
                .unwrap_or_default();
            Err(format!("expected one of {list}, found \"{s}\"{hint}"))
        }
        other => Err(format!(
            "expected one of {list}, found {}",
            other.describe()
        )),
    }
}

pub(super) fn path_of(raw: &Raw) -> Result<&str, String> {
    match raw {
        Raw::Str(s) if !s.trim().is_empty() => Ok(s.trim()),
        other => Err(format!(
            "expected a file path (e.g. \"drive.csv\"), found {}",
            other.describe()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_respect_bounds() {
        assert_eq!(integer_of("actuator.disks", &Raw::Int(8)), Ok(8));
        assert_eq!(integer_of("actuator.disks", &Raw::Float(8.0)), Ok(8));
        assert!(integer_of("actuator.disks", &Raw::Int(1))
            .unwrap_err()
            .contains("expected an integer >= 2, found 1"));
        assert!(integer_of("actuator.disks", &Raw::Float(2.5))
            .unwrap_err()
            .contains("found 2.5"));
        assert!(integer_of("drive.count", &Raw::Int(0)).is_err());
    }

    #[test]
    fn count_bounds_are_stated_whole() {
        // 2^32 is above the range: the message states the whole range, not only its minimum
        let e = integer_of("drive.count", &Raw::Int(4_294_967_296)).unwrap_err();
        assert!(e.contains("between 1 and 4294967295"), "{e}");
    }
}
