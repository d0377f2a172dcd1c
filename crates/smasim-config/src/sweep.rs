//! Parameter sweeps (`smasim sweep`, LGH97 Fig. 6): any numeric configuration key varied over a
//! range, each point rebuilt through the same validation as `--set`, scalar metrics per point.

use crate::check::check;
use crate::config::key;
use crate::config::{check_limits, key_doc, Config, DisplayUnit, KeyKind};
use crate::error::{Error, Result};
use crate::model::constitutive::Constitutive;
use crate::sim::simulate;
use crate::units::{self, Dimension};
use rayon::prelude::*;

/// How the values of a varied key are spaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spacing {
    Linear,
    Log,
}

/// One varied key and its values (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The key as spelled on the command line.
    pub key: String,
    pub values: Vec<f64>,
    pub integer: bool,
    /// How the values are spaced (`:log`), which is how their axis is drawn.
    pub spacing: Spacing,
}

/// A scalar output of a sweep point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// Hot (ξ = 0) pull with the actuator extended by `stroke` from its zero-strain length, N.
    ForceAtStroke,
    /// Hot pull at the rest length (the configured free stroke / prestrain), N.
    MaxForce,
    /// Fibre strain at rest, –.
    FiberStrain,
    /// Hot fibre stress at rest, Pa.
    FiberStress,
    /// Displacement gain 1/sin α at rest, –.
    Gain,
    /// Actuator length at rest, m.
    Length,
    /// Mass of all fibres, kg.
    FiberMass,
    /// Cold terminal resistance at rest, Ω.
    Resistance,
    /// From a transient simulation: rise time, s.
    RiseTime,
    /// Fall time, s.
    FallTime,
    /// Peak temperature, °C.
    PeakTemperature,
    /// Largest stroke, m.
    MaxStroke,
}

impl Metric {
    /// Every metric with its command-line name and the unit of its column.
    pub const ALL: [(Metric, &'static str, &'static str); 12] = [
        (Metric::ForceAtStroke, "force_at_stroke", "N"),
        (Metric::MaxForce, "max_force", "N"),
        (Metric::FiberStrain, "fiber_strain", "–"),
        (Metric::FiberStress, "fiber_stress", "Pa"),
        (Metric::Gain, "gain", "–"),
        (Metric::Length, "length", "m"),
        (Metric::FiberMass, "fiber_mass", "kg"),
        (Metric::Resistance, "resistance", "Ω"),
        (Metric::RiseTime, "rise_time", "s"),
        (Metric::FallTime, "fall_time", "s"),
        (Metric::PeakTemperature, "peak_temperature", "°C"),
        (Metric::MaxStroke, "max_stroke", "m"),
    ];

    /// The metric of that command-line name.
    pub fn parse(name: &str) -> Result<Metric> {
        Metric::ALL
            .iter()
            .find(|m| m.1 == name)
            .map(|m| m.0)
            .ok_or_else(|| {
                Error::Input(format!(
                    "unknown metric `{name}`; known: {}",
                    Metric::ALL
                        .iter()
                        .map(|m| m.1)
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })
    }

    /// Command-line name.
    pub fn name(self) -> &'static str {
        Metric::ALL.iter().find(|m| m.0 == self).expect("listed").1
    }

    /// Unit of the values.
    pub fn unit(self) -> &'static str {
        Metric::ALL.iter().find(|m| m.0 == self).expect("listed").2
    }

    /// The metric in words, for an axis or a column ("force at the stroke").
    pub fn label(self) -> &'static str {
        match self {
            Metric::ForceAtStroke => "force at the stroke",
            Metric::MaxForce => "hot force at rest",
            Metric::FiberStrain => "fibre strain at rest",
            Metric::FiberStress => "hot fibre stress at rest",
            Metric::Gain => "displacement gain",
            Metric::Length => "actuator length",
            Metric::FiberMass => "fibre mass",
            Metric::Resistance => "cold resistance",
            Metric::RiseTime => "rise time",
            Metric::FallTime => "fall time",
            Metric::PeakTemperature => "peak temperature",
            Metric::MaxStroke => "largest stroke",
        }
    }

    /// The engineering unit its values are shown in (the CSV and JSON keep [`Metric::unit`]).
    pub fn display_unit(self) -> DisplayUnit {
        match self {
            Metric::ForceAtStroke | Metric::MaxForce => DisplayUnit::plain("N"),
            Metric::FiberStrain => DisplayUnit::scaled("%", 100.0),
            Metric::FiberStress => DisplayUnit::scaled("MPa", 1e-6),
            Metric::Gain => DisplayUnit::plain(""),
            Metric::Length | Metric::MaxStroke => DisplayUnit::scaled("mm", 1e3),
            Metric::FiberMass => DisplayUnit::scaled("g", 1e3),
            Metric::Resistance => DisplayUnit::plain("Ω"),
            Metric::RiseTime | Metric::FallTime => DisplayUnit::scaled("ms", 1e3),
            // the summary's peak temperature is in °C already
            Metric::PeakTemperature => DisplayUnit::plain("°C"),
        }
    }

    fn transient(self) -> bool {
        matches!(
            self,
            Metric::RiseTime | Metric::FallTime | Metric::PeakTemperature | Metric::MaxStroke
        )
    }
}

/// Most points of one varied key and of a whole sweep grid (10⁷ points would take a GB and
/// minutes).
pub const MAX_SWEEP_POINTS: usize = 10_000;

/// The k-th of n values from a to b (n ≥ 2), written so that no intermediate overflows: a linear
/// step as a (1 − f) + b f, a log step through the logarithms.
fn spaced(a: f64, b: f64, k: usize, n: usize, spacing: Spacing) -> f64 {
    if k + 1 == n {
        return b;
    }
    let f = k as f64 / (n - 1) as f64;
    match spacing {
        Spacing::Linear => a * (1.0 - f) + b * f,
        Spacing::Log => (a.ln() * (1.0 - f) + b.ln() * f).exp(),
    }
}

/// Parses `KEY=A..B[:N][:log]` against the key schema (units allowed on A and B).
pub fn parse_vary(spec: &str) -> Result<Vary> {
    let bad = |m: &str| {
        Error::Input(format!(
            "--vary `{spec}`: {m} (expected KEY=A..B[:N][:log], e.g. {gap}=\"1 mm..4 mm:31\")",
            gap = key::actuator::gap
        ))
    };
    let (key, range) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
    let key = key.trim();
    let doc = key_doc(key).ok_or_else(|| bad(&format!("unknown key `{key}`")))?;
    let (dim, integer) = match doc.kind {
        KeyKind::Integer => (Dimension::Dimensionless, true),
        KeyKind::Quantity(d) => (d, false),
        _ => return Err(bad(&format!("`{key}` is not numeric"))),
    };
    let mut parts = range.split(':');
    let span = parts.next().unwrap_or("");
    let (n, spacing) = count_and_spacing(parts, &bad)?;
    let (a, b) = span.split_once("..").ok_or_else(|| bad("no `..`"))?;
    let a = units::parse(a.trim().trim_matches('"'), dim)
        .map_err(|e| bad(&e.to_string()))?
        .value;
    let b = units::parse(b.trim().trim_matches('"'), dim)
        .map_err(|e| bad(&e.to_string()))?
        .value;
    if !(a.is_finite() && b.is_finite()) || b < a {
        return Err(bad("B must not be below A"));
    }
    if spacing == Spacing::Log && a <= 0.0 {
        return Err(bad("log spacing needs A > 0"));
    }
    // the ends must be values the key accepts: a range beyond them gives only failed points (or,
    // for 1e-300..1e300, non-finite ones)
    for (end, x) in [("A", a), ("B", b)] {
        check_limits(key, x).map_err(|m| bad(&format!("{end}: {m}")))?;
    }
    if let Some(n) = n {
        if n > MAX_SWEEP_POINTS {
            return Err(bad(&format!(
                "{n} points; at most {MAX_SWEEP_POINTS} are accepted"
            )));
        }
    }
    let values: Vec<f64> = if integer {
        whole_values(key, a, b, n, spacing, &bad)?
    } else {
        let n = n.unwrap_or(21);
        if n < 2 {
            return Err(bad("at least 2 points"));
        }
        (0..n).map(|k| spaced(a, b, k, n, spacing)).collect()
    };
    Ok(Vary {
        key: key.to_string(),
        values,
        integer,
        spacing,
    })
}

/// The `:N` and `:log`/`:lin` options after a range (the last of each wins; linear unless told).
fn count_and_spacing<'a>(
    options: impl Iterator<Item = &'a str>,
    bad: &impl Fn(&str) -> Error,
) -> Result<(Option<usize>, Spacing)> {
    let mut n: Option<usize> = None;
    let mut spacing = Spacing::Linear;
    for p in options {
        let p = p.trim();
        if p == "log" {
            spacing = Spacing::Log;
        } else if p == "lin" {
            spacing = Spacing::Linear;
        } else {
            n = Some(
                p.parse()
                    .map_err(|_| bad(&format!("`{p}` is not a count")))?,
            );
        }
    }
    Ok((n, spacing))
}

/// The values of an integer key from `a` to `b`: every whole number, or `n` of them spaced and
/// rounded (duplicates dropped) when `:N` asks for fewer or the range is too long to list.
fn whole_values(
    key: &str,
    a: f64,
    b: f64,
    n: Option<usize>,
    spacing: Spacing,
    bad: &impl Fn(&str) -> Error,
) -> Result<Vec<f64>> {
    if a.fract() != 0.0 || b.fract() != 0.0 {
        return Err(bad(&format!("`{key}` takes whole numbers")));
    }
    let count = b - a + 1.0;
    if n.is_none() && count > MAX_SWEEP_POINTS as f64 {
        return Err(bad(&format!(
            "{} whole numbers from A to B; at most {MAX_SWEEP_POINTS} points are accepted: give :N",
            crate::units::fmt_num(count)
        )));
    }
    let all: Vec<f64> = if count > MAX_SWEEP_POINTS as f64 {
        Vec::new()
    } else {
        (a as i64..=b as i64).map(|v| v as f64).collect()
    };
    match n {
        Some(n) if n >= 2 && (count > MAX_SWEEP_POINTS as f64 || n < all.len()) => {
            let mut v: Vec<f64> = (0..n)
                .map(|k| spaced(a, b, k, n, spacing).round())
                .collect();
            v.dedup();
            Ok(v)
        }
        Some(_) if count > MAX_SWEEP_POINTS as f64 => Err(bad("at least 2 points")),
        _ => Ok(all),
    }
}

/// One point of a sweep: the varied values, the metrics (None where failed) and why it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub values: Vec<f64>,
    pub metrics: Vec<Option<f64>>,
    pub error: Option<String>,
    /// For each metric without a value, why (the plots mark these points instead of dropping them).
    pub gaps: Vec<Option<Gap>>,
}

/// Why a metric of a point has no value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gap {
    /// The point failed (its configuration, check or run; `Point::error` says why).
    Failed,
    /// The run ended ([simulation] duration) before the stroke reached 90 % of its largest value,
    /// or fell back under 10 % of it; or no drive edge starts or ends it.
    NotReached,
    /// The actuator hardly moves (its largest stroke is under [`MIN_RISE_STROKE`] of its free
    /// stroke): there is no stroke to rise or fall, so no rise or fall time.
    NoStroke,
}

impl Gap {
    /// The reason in words, for notes and the CSV.
    pub fn text(self) -> &'static str {
        match self {
            Gap::Failed => "failed",
            Gap::NotReached => "not reached within the simulated time",
            Gap::NoStroke => "no stroke",
        }
    }
}

/// The least largest stroke, as a fraction of the free stroke, that has a rise and a fall time
/// (the summary's rule, [`crate::sim::has_stroke`]).
pub use smasim_core::sim::MIN_RISE_STROKE;

/// Hot pull with the actuator extended by `stroke` from its zero-strain length, N (PHYSICS §8 "max force").
pub fn force_at_stroke(sc: &crate::scenario::Scenario, stroke: f64) -> f64 {
    let law = Constitutive::with_sublayers(&sc.material, sc.simulation.sublayers);
    let g = &sc.actuator.geometry;
    sc.actuator
        .mechanics(&law, g.memorized_length() + stroke, 0.0)
        .force
}

fn evaluate(
    cfg: &Config,
    metrics: &[Metric],
    stroke: Option<f64>,
) -> Result<Vec<std::result::Result<f64, Gap>>> {
    let sc = cfg.build()?.scenario;
    let rep = check(&sc)?;
    let out = if metrics.iter().any(|m| m.transient()) {
        Some(simulate(&sc)?)
    } else {
        None
    };
    // a rise or fall time needs a stroke to rise (a blocked output rises in force instead)
    let timed = |t: Option<f64>, max_stroke: f64| {
        if !crate::sim::has_stroke(&sc, max_stroke) {
            Err(Gap::NoStroke)
        } else {
            t.ok_or(Gap::NotReached)
        }
    };
    metrics
        .iter()
        .map(|m| {
            Ok(match m {
                Metric::ForceAtStroke => {
                    let s = stroke.ok_or_else(|| {
                        Error::Input("metric force_at_stroke needs --stroke".into())
                    })?;
                    Ok(force_at_stroke(&sc, s))
                }
                Metric::MaxForce => Ok(rep.hot_force_N),
                Metric::FiberStrain => Ok(rep.prestrain),
                Metric::FiberStress => Ok(rep.hot_stress_Pa),
                Metric::Gain => Ok(rep.gain),
                Metric::Length => Ok(rep.length_m),
                Metric::FiberMass => Ok(rep.fiber_mass_kg),
                Metric::Resistance => Ok(rep.resistance_ohm),
                Metric::RiseTime => match &out {
                    Some(o) => timed(o.summary.rise_time_s, o.summary.max_stroke_m),
                    None => Err(Gap::Failed),
                },
                Metric::FallTime => match &out {
                    Some(o) => timed(o.summary.fall_time_s, o.summary.max_stroke_m),
                    None => Err(Gap::Failed),
                },
                Metric::PeakTemperature => out
                    .as_ref()
                    .map(|o| o.summary.peak_temperature_C)
                    .ok_or(Gap::Failed),
                Metric::MaxStroke => out
                    .as_ref()
                    .map(|o| o.summary.max_stroke_m)
                    .ok_or(Gap::Failed),
            })
        })
        .collect()
}

/// The largest stroke a sweep takes for force_at_stroke, m (an actuator length's bound).
pub const MAX_STROKE: f64 = 10.0;

/// Runs the sweep over the grid of one or two varied keys, in parallel; points are in row-major
/// order (the last varied key fastest). `progress` is called once per finished point. A repeated
/// metric or varied key, and a stroke that is not finite, are refused.
pub fn sweep(
    base: &Config,
    varies: &[Vary],
    metrics: &[Metric],
    stroke: Option<f64>,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Point>> {
    check_request(varies, metrics, stroke)?;
    Ok(grid(varies)
        .into_par_iter()
        .map(|values| {
            let point = run_point(base, varies, metrics, stroke, values);
            progress();
            point
        })
        .collect())
}

/// Refuses a sweep request that cannot run: no or more than two varied keys, force_at_stroke
/// without a stroke, a stroke that is not finite, a repeated metric or key, too many points.
fn check_request(varies: &[Vary], metrics: &[Metric], stroke: Option<f64>) -> Result<()> {
    if varies.is_empty() || varies.len() > 2 {
        return Err(Error::Input("vary one or two keys".into()));
    }
    if metrics.contains(&Metric::ForceAtStroke) && stroke.is_none() {
        return Err(Error::Input("metric force_at_stroke needs --stroke".into()));
    }
    if let Some(s) = stroke {
        // the extension from the zero-strain length: a NaN gave NaN forces, 1e300 m an overflow
        if !(s.is_finite() && s.abs() <= MAX_STROKE) {
            return Err(Error::Input(format!(
                "the stroke must be finite and of magnitude at most {MAX_STROKE} m, found {s} m"
            )));
        }
    }
    for (i, m) in metrics.iter().enumerate() {
        if metrics[..i].contains(m) {
            return Err(Error::Input(format!(
                "metric `{}` is given twice; name each metric once",
                m.name()
            )));
        }
    }
    if varies.len() == 2 && varies[0].key == varies[1].key {
        return Err(Error::Input(format!(
            "`{}` is varied twice; vary two different keys",
            varies[0].key
        )));
    }
    let total = varies
        .iter()
        .map(|v| v.values.len())
        .try_fold(1usize, usize::checked_mul)
        .filter(|&t| t <= MAX_SWEEP_POINTS);
    if total.is_none() {
        return Err(Error::Input(format!(
            "the sweep grid has {} points; at most {MAX_SWEEP_POINTS} are accepted: give fewer points per --vary (:N)",
            varies
                .iter()
                .map(|v| v.values.len().to_string())
                .collect::<Vec<_>>()
                .join(" × ")
        )));
    }
    Ok(())
}

/// The grid's points in row-major order (the last varied key fastest), each the varied values.
fn grid(varies: &[Vary]) -> Vec<Vec<f64>> {
    let mut grid: Vec<Vec<f64>> = vec![vec![]];
    for v in varies {
        grid = grid
            .into_iter()
            .flat_map(|prefix| {
                v.values.iter().map(move |&x| {
                    let mut p = prefix.clone();
                    p.push(x);
                    p
                })
            })
            .collect();
    }
    grid
}

/// One point of the sweep: the base configuration with the varied values set, run for the
/// metrics; a failure (or a metric that is not finite) gives a failed point.
fn run_point(
    base: &Config,
    varies: &[Vary],
    metrics: &[Metric],
    stroke: Option<f64>,
    values: Vec<f64>,
) -> Point {
    let mut cfg = base.clone();
    let result = varies
        .iter()
        .zip(&values)
        .try_for_each(|(v, &x)| cfg.set_number(&v.key, x).map_err(Error::from))
        .and_then(|_| evaluate(&cfg, metrics, stroke))
        .and_then(|m| {
            // a metric that is not a finite number is a failed point, never a NaN in the CSV
            match metrics
                .iter()
                .zip(&m)
                .find(|(_, x)| x.is_ok_and(|x| !x.is_finite()))
            {
                Some((name, x)) => Err(Error::Run(format!(
                    "metric {} is not finite ({})",
                    name.name(),
                    x.unwrap_or(f64::NAN)
                ))),
                None => Ok(m),
            }
        });
    match result {
        Ok(m) => Point {
            values,
            metrics: m.iter().map(|x| x.ok()).collect(),
            error: None,
            gaps: m.iter().map(|x| x.err()).collect(),
        },
        Err(e) => Point {
            values,
            metrics: vec![None; metrics.len()],
            error: Some(e.to_string()),
            gaps: vec![Some(Gap::Failed); metrics.len()],
        },
    }
}
