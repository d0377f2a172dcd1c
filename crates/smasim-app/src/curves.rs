//! `curves`: force–displacement curves of a scenario at fixed martensite fractions or
//! temperatures (LGH97 Figs. 7, 10, 11), with the command line's defaults and limits; the report
//! is the document `smasim curves --json` prints.

use crate::inputs::temperature_flag;
use serde::Serialize;
use smasim_core::curves::{curves, extension_range, Curve, Family};
use smasim_core::model::thermal::ZERO_CELSIUS;
use smasim_core::scenario::Scenario;
use smasim_core::units::{self, Dimension};
use smasim_core::Error;

/// Most curves of one request.
pub const MAX_CURVES: usize = 100;

/// Most points of one curve.
pub const MAX_CURVE_POINTS: usize = 100_000;

/// The fractions drawn when neither fractions nor temperatures are given.
pub const DEFAULT_FRACTIONS: &str = "0,0.25,0.5,0.75,1";

/// Points of a curve when the extension range does not give their number.
pub const DEFAULT_POINTS: usize = 61;

/// What to draw, as the command line's options give it (text with units).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CurvesRequest {
    /// Martensite fractions, comma-separated (`--fractions`; default [`DEFAULT_FRACTIONS`]).
    pub fractions: Option<String>,
    /// Temperatures with their units, comma-separated (`--temperatures`): ξ on the heating branch.
    pub temperatures: Option<String>,
    /// Extension range `A..B:N` from the memorized length (`--extension`); default 0 to 1.5 × the
    /// rest extension.
    pub extension: Option<String>,
}

/// Parses "A..B:N" (A and B quantities of dimension `kind` with optional units) into (a, b, n).
pub fn parse_range(text: &str, kind: Dimension, what: &str) -> Result<(f64, f64, usize), Error> {
    let bad = |m: String| {
        Error::Input(format!(
            "{what} `{text}`: {m} (expected A..B:N, e.g. \"0 mm..3 mm:61\")"
        ))
    };
    let (range, n) = match text.rsplit_once(':') {
        Some((r, n)) => (
            r,
            n.trim()
                .parse::<usize>()
                .map_err(|_| bad(format!("`{n}` is not a count")))?,
        ),
        None => (text, DEFAULT_POINTS),
    };
    let (a, b) = range
        .split_once("..")
        .ok_or_else(|| bad("no `..`".into()))?;
    let a = units::parse(a.trim(), kind)
        .map(|p| p.value)
        .map_err(|e| bad(e.to_string()))?;
    let b = units::parse(b.trim(), kind)
        .map(|p| p.value)
        .map_err(|e| bad(e.to_string()))?;
    if n < 2 {
        return Err(bad("at least 2 points".into()));
    }
    if n > MAX_CURVE_POINTS {
        return Err(bad(format!(
            "{n} points; at most {MAX_CURVE_POINTS} are accepted"
        )));
    }
    if !(a.is_finite() && b.is_finite()) || b <= a {
        return Err(bad("B must be above A".into()));
    }
    Ok((a, b, n))
}

impl CurvesRequest {
    /// The curves asked for: the temperatures, else the fractions (at most [`MAX_CURVES`]).
    pub fn families(&self) -> Result<Vec<Family>, Error> {
        if self.fractions.is_some() && self.temperatures.is_some() {
            return Err(Error::Input(
                "give --fractions or --temperatures, not both".into(),
            ));
        }
        let families: Vec<Family> = if let Some(t) = &self.temperatures {
            t.split(',')
                .map(|v| temperature_flag("temperatures", v).map(Family::Temperature))
                .collect::<Result<_, _>>()?
        } else {
            let list = self.fractions.as_deref().unwrap_or(DEFAULT_FRACTIONS);
            list.split(',')
                .map(|v| match v.trim().parse::<f64>() {
                    Ok(x) if (0.0..=1.0).contains(&x) => Ok(Family::Fraction(x)),
                    _ => Err(Error::Input(format!(
                        "--fractions `{v}`: expected a number in [0, 1]"
                    ))),
                })
                .collect::<Result<_, _>>()?
        };
        if families.len() > MAX_CURVES {
            return Err(Error::Input(format!(
                "{} curves asked for; at most {MAX_CURVES} are drawn (--fractions or --temperatures)",
                families.len()
            )));
        }
        Ok(families)
    }

    /// The extensions from the memorized length, m, the rest extension among them. A range given
    /// must lie within the memorized length compressed to nothing or doubled: beyond, the
    /// geometry has no meaning.
    pub fn extensions(&self, sc: &Scenario) -> Result<Vec<f64>, Error> {
        let g = &sc.actuator.geometry;
        let rest = g.rest_length() - g.memorized_length();
        let (a, b, n) = match &self.extension {
            Some(e) => parse_range(e, Dimension::Length, "--extension")?,
            None => (0.0, (1.5 * rest).max(1e-6), DEFAULT_POINTS),
        };
        let l_mem = g.memorized_length();
        if self.extension.is_some() && (a <= -l_mem || b > l_mem) {
            return Err(Error::Input(format!(
                "--extension: the range must lie within ({}, {}] (the memorized length {} compressed to nothing or doubled), found {} m..{} m",
                units::format_quantity(-l_mem, Dimension::Length),
                units::format_quantity(l_mem, Dimension::Length),
                units::format_quantity(l_mem, Dimension::Length),
                units::fmt_num(a),
                units::fmt_num(b)
            )));
        }
        Ok(extension_range(a, b, n, Some(rest)))
    }

    /// The curves of `sc` (`Error::Run` if a point is not finite).
    pub fn run(&self, sc: &Scenario) -> Result<CurvesReport, Error> {
        let families = self.families()?;
        let xs = self.extensions(sc)?;
        let cs = curves(sc, &families, &xs);
        smasim_core::curves::ensure_finite(&cs)?;
        let g = &sc.actuator.geometry;
        Ok(CurvesReport {
            curves: cs,
            rest_extension_m: g.rest_length() - g.memorized_length(),
        })
    }
}

/// The curves drawn and the rest extension they include.
#[derive(Debug, Clone)]
pub struct CurvesReport {
    pub curves: Vec<Curve>,
    /// Extension of the rest length beyond the memorized length, m.
    pub rest_extension_m: f64,
}

/// One point of a curve in `curves --json`.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Serialize)]
struct PointJson {
    displacement_m: f64,
    force_N: f64,
    strain: f64,
    stress_Pa: f64,
    martensite_fraction: f64,
}

/// One curve in `curves --json`: its fraction (null for a temperature) or its temperature, °C.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Serialize)]
struct CurveJson {
    martensite_fraction: Option<f64>,
    points: Vec<PointJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    temperature_C: Option<f64>,
}

impl CurvesReport {
    /// The document `curves --json` prints: `{"curves": [...]}`.
    pub fn json(&self) -> Result<serde_json::Value, Error> {
        let curves: Vec<CurveJson> = self
            .curves
            .iter()
            .map(|c| CurveJson {
                martensite_fraction: match c.family {
                    Family::Fraction(x) => Some(x),
                    Family::Temperature(_) => None,
                },
                points: c
                    .points
                    .iter()
                    .map(|p| PointJson {
                        displacement_m: p.displacement_m,
                        force_N: p.force_N,
                        strain: p.strain,
                        stress_Pa: p.stress_Pa,
                        martensite_fraction: p.martensite_fraction,
                    })
                    .collect(),
                temperature_C: match c.family {
                    Family::Temperature(t) => Some(t - ZERO_CELSIUS),
                    Family::Fraction(_) => None,
                },
            })
            .collect();
        crate::to_json_finite("curves", &serde_json::json!({ "curves": curves }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_curves_are_five_fractions_from_austenite_to_martensite() {
        let f = CurvesRequest::default().families().unwrap();
        let x: Vec<f64> = f
            .iter()
            .map(|f| match f {
                Family::Fraction(x) => *x,
                Family::Temperature(_) => f64::NAN,
            })
            .collect();
        assert_eq!(x, [0.0, 0.25, 0.5, 0.75, 1.0]);
    }

    #[test]
    fn a_range_is_read_in_si_within_its_limits() {
        let (a, b, n) = parse_range("0 mm..3 mm:11", Dimension::Length, "--extension").unwrap();
        assert_eq!((a, n), (0.0, 11));
        assert!((b - 3e-3).abs() < 1e-18);
        assert_eq!(
            parse_range("1 mm..2 mm", Dimension::Length, "x").unwrap().2,
            DEFAULT_POINTS
        );
        for bad in ["2 mm..1 mm", "0 mm..1 mm:1", "0 mm..1 mm:100001", "0 mm:3"] {
            assert!(parse_range(bad, Dimension::Length, "x").is_err(), "{bad}");
        }
    }

    #[test]
    fn too_many_curves_or_a_fraction_outside_0_1_are_refused() {
        let many = CurvesRequest {
            fractions: Some(vec!["0.5"; MAX_CURVES + 1].join(",")),
            ..Default::default()
        };
        assert!(many.families().is_err());
        let outside = CurvesRequest {
            fractions: Some("0,1.5".into()),
            ..Default::default()
        };
        assert!(outside.families().is_err());
    }
}
