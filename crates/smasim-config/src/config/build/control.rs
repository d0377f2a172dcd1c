//! The `[control]` table: from its keys to a validated [`ControlSpec`]. Set-points and
//! the *measured* keys take the units of `[control] measure`; the law's keys are checked against
//! `[control] kind` by the schema, the profile's against `[control] profile` here.

use super::super::schema::PROFILE_KEYS;
use super::super::Raw;
use super::{csv_rows, quantity_of, ConfigError, B};
use crate::config::key;
use crate::control::{Calibrate, ControlSpec, Law, Measure, Noise, Output, Pid, Profile};
use crate::scenario::Scenario;
use crate::units::{self, Dimension};

/// A closed loop as configured: the spec and, for self-sensing, how its calibration is taken
/// (from the open-loop run of `[drive]`, made by [`ControlConfig::resolve`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlConfig {
    pub spec: ControlSpec,
    pub calibrate: Option<Calibrate>,
    /// The ambient of the calibration's open-loop run, K (None: the scenario's own): a calibration
    /// taken at one ambient and used at another.
    pub calibration_ambient: Option<f64>,
    /// The PID gains were all left at 0 (only `simulate --tune` can run it).
    pub untuned: bool,
}

impl ControlConfig {
    /// The spec ready to run on `sc`: with its calibration taken from the open-loop run of the
    /// scenario's own drive when `calibration` is set (at `calibration_ambient` when given).
    pub fn resolve(&self, sc: &Scenario) -> crate::Result<ControlSpec> {
        let mut spec = self.spec.clone();
        if let Some(how) = self.calibrate {
            let mut rig = sc.clone();
            if let Some(t) = self.calibration_ambient {
                rig.environment.ambient = t;
            }
            spec.calibration = Some(crate::control::calibrate(&rig, how)?);
        }
        Ok(spec)
    }
}

/// The dimensions a measured value may have.
const MEASURED_DIMS: [Dimension; 4] = [
    Dimension::Length,
    Dimension::Force,
    Dimension::Temperature,
    Dimension::Resistance,
];

/// A measured value checked alone (as `--set` does): a plain number, or a quantity of one of the
/// measured dimensions; the measure decides which at build time.
pub(super) fn any_measured(raw: &Raw) -> Result<f64, String> {
    let mut first = None;
    for d in MEASURED_DIMS
        .into_iter()
        .chain([Dimension::TemperatureDifference])
    {
        match quantity_of(raw, d) {
            Ok(p) => return Ok(p.value),
            Err(e) => {
                first.get_or_insert(e);
            }
        }
    }
    Err(format!(
        "expected a length, force, temperature or resistance (the units of {measure}, e.g. \"1 mm\", \"60 degC\"), found {}",
        raw.describe()
    , measure = key::control::measure))
}

/// `[[time, value], ...]`: the shape only (the values are read in the measure's units at build).
pub(super) fn series_shape(raw: &Raw) -> Result<(), (String, Option<usize>)> {
    let Raw::Array(items) = raw else {
        return Err((
            format!(
                "expected an array of [time, value] pairs (e.g. [[0, \"0 mm\"], [\"1 s\", \"1 mm\"]]), found {}",
                raw.describe()
            ),
            None,
        ));
    };
    if items.is_empty() {
        return Err(("needs at least one [time, value] pair".into(), None));
    }
    if items.len() > super::MAX_DRIVE_POINTS {
        return Err((
            format!(
                "{} points; at most {} are accepted",
                items.len(),
                super::MAX_DRIVE_POINTS
            ),
            None,
        ));
    }
    for (n, (item, line)) in items.iter().enumerate() {
        match item {
            Raw::Array(p) if p.len() == 2 => {}
            other => {
                return Err((
                    format!(
                        "point {}: expected a [time, value] pair, found {}",
                        n + 1,
                        other.describe()
                    ),
                    *line,
                ))
            }
        }
    }
    Ok(())
}

/// A strictly increasing time in a profile table.
fn increasing(out: &[(f64, f64)], t: f64, what: &str) -> Result<(), String> {
    match out.last() {
        Some(&(t0, _)) if t <= t0 => Err(format!(
            "{what}: time {} s is not after the previous one's {} s (times must be strictly increasing)",
            units::fmt_num(t),
            units::fmt_num(t0)
        )),
        _ => Ok(()),
    }
}

impl B<'_> {
    /// The key's value in the measure's dimension `d`.
    fn measured(&self, key: &str, d: Dimension) -> Result<Option<f64>, ConfigError> {
        let Some(e) = self.cfg.entry(key) else {
            return Ok(None);
        };
        let v = quantity_of(&e.value, d).map_err(|m| {
            self.err(
                key,
                format!(
                    "{m} (the units of {measure}: {})",
                    d.name(),
                    measure = key::control::measure
                ),
            )
        })?;
        Ok(Some(v.value))
    }

    fn measured_req(&self, key: &str, d: Dimension, ctx: &str) -> Result<f64, ConfigError> {
        self.measured(key, d)?.ok_or_else(|| {
            self.err(
                key,
                format!("is required {ctx} (e.g. {key} = \"{}\")", d.example()),
            )
        })
    }

    fn flag(&self, key: &str, default: bool) -> bool {
        match self.cfg.entry(key).map(|e| &e.value) {
            Some(Raw::Bool(b)) => *b,
            _ => default,
        }
    }

    /// A `true`/`false` key's value, or its declared default.
    fn flag_def(&self, key: &str) -> Result<bool, ConfigError> {
        let default = self
            .doc(key)?
            .default_flag()
            .ok_or_else(|| self.err(key, "internal error: the key has no true/false default"))?;
        Ok(self.flag(key, default))
    }

    /// A measured key's value in the dimension `d`, or its declared default.
    fn measured_def(&self, key: &str, d: Dimension) -> Result<f64, ConfigError> {
        match self.measured(key, d)? {
            Some(v) => Ok(v),
            None => self.default_of(key),
        }
    }

    /// The `[control]` table, or None when there is none.
    pub(super) fn control(&mut self, sc: &Scenario) -> Result<Option<ControlConfig>, ConfigError> {
        let any = self.cfg.has_table("control")
            || self.cfg.entries().keys().any(|k| k.starts_with("control."));
        if !any {
            return Ok(None);
        }
        let kind = self.text(&key::control::kind)?;
        self.check_applies("control", &key::control::kind, kind)?;
        let measure = match self.text(&key::control::measure)? {
            "stroke" => Measure::Stroke,
            "force" => Measure::Force,
            "temperature" => Measure::Temperature,
            _ => Measure::Resistance,
        };
        let (calibrate, calibration_ambient) = self.calibration(sc, measure)?;
        // the measure's dimensions: absolute and difference
        let (abs, diff) = match (measure, calibrate.is_some()) {
            (Measure::Stroke, _) | (Measure::Resistance, true) => {
                (Dimension::Length, Dimension::Length)
            }
            (Measure::Force, _) => (Dimension::Force, Dimension::Force),
            (Measure::Temperature, _) => (Dimension::Temperature, Dimension::TemperatureDifference),
            (Measure::Resistance, false) => (Dimension::Resistance, Dimension::Resistance),
        };
        let setpoint = self.profile(abs, diff)?;
        let law = self.law(kind, diff)?;
        let untuned = matches!(law, Law::Pid(p) if p.kp == 0.0 && p.ki == 0.0 && p.kd == 0.0);
        let output = self.output()?;
        let rate = self.q_def(&key::control::rate)?;
        let mut spec = ControlSpec::new(law, measure, setpoint, rate, output);
        spec.max_current = self.q(&key::control::max_current)?.unwrap_or(f64::INFINITY);
        spec.max_voltage = self.q(&key::control::max_voltage)?.unwrap_or(f64::INFINITY);
        spec.max_temperature = self.q_def(&key::control::max_temperature)?;
        spec.pwm_voltage = self.q(&key::control::supply_voltage)?;
        spec.source_resistance = self.q_def(&key::control::source_resistance)?;
        spec.antagonistic = self.flag(&key::control::antagonistic, sc.antagonist.is_some());
        spec.invert = self.flag_def(&key::control::invert)?;
        let noise = self.measured_def(&key::control::noise, diff)?;
        if noise != 0.0 {
            spec.noise = Some(Noise {
                std_dev: noise,
                seed: self.int_def(&key::control::seed)? as u64,
            });
        }
        spec.quantisation = self.measured_def(&key::control::quantisation, diff)?;
        // the checks of the spec, at the key of the field each names; zero PID gains are left
        // to --tune
        let mut check = spec.clone();
        if let (true, Law::Pid(p)) = (untuned, law) {
            check.kind = Law::Pid(Pid { kp: 1.0, ..p });
        }
        check
            .validate_for(sc)
            .map_err(|e| self.located(&e, |f| format!("control.{f}")))?;
        Ok(Some(ControlConfig {
            spec,
            calibrate,
            calibration_ambient,
            untuned,
        }))
    }

    /// A self-sensing calibration (`calibration`, with measure = "resistance") and the ambient of
    /// its open-loop run, checked against the measure and the scenario's temperature limit.
    fn calibration(
        &mut self,
        sc: &Scenario,
        measure: Measure,
    ) -> Result<(Option<Calibrate>, Option<f64>), ConfigError> {
        let calibration = self.text(&key::control::calibration)?;
        let calibrate = match calibration {
            "table" => Some(Calibrate::Table {
                max_points: self.int_def(&key::control::calibration_points)? as usize,
            }),
            "line" => Some(Calibrate::Line),
            _ => None,
        };
        if calibrate.is_some() && measure != Measure::Resistance {
            return Err(self.err(
                &key::control::calibration,
                format!(
                    "maps a resistance to a stroke: it needs {measure} = \"resistance\", found \"{}\"",
                    measure.name()
                , measure = key::control::measure),
            ));
        }
        let calibration_ambient = self.q(&key::control::calibration_ambient)?;
        if calibration_ambient.is_some() && calibrate.is_none() {
            return Err(self.err(
                &key::control::calibration_ambient,
                format!(
                    "applies only with a {} (\"table\" or \"line\")",
                    key::control::calibration
                ),
            ));
        }
        if let Some(t) = calibration_ambient {
            if t <= 0.0 || t >= sc.simulation.max_temperature {
                return Err(self.err(
                    &key::control::calibration_ambient,
                    format!(
                        "expected a temperature above 0 K and below {max_temperature} ({})",
                        crate::units::format_quantity(
                            sc.simulation.max_temperature,
                            Dimension::Temperature
                        ),
                        max_temperature = key::simulation::max_temperature
                    ),
                ));
            }
        }
        if self.is_set(&key::control::calibration_points) && calibration != "table" {
            return Err(self.err(
                &key::control::calibration_points,
                format!("applies only to {} = \"table\"", key::control::calibration),
            ));
        }
        Ok((calibrate, calibration_ambient))
    }

    /// The control law of `kind` and its gains (a measured key in the difference dimension `diff`).
    fn law(&mut self, kind: &str, diff: Dimension) -> Result<Law, ConfigError> {
        Ok(match kind {
            "pid" => Law::Pid(Pid {
                kp: self.q_def(&key::control::kp)?,
                ki: self.q_def(&key::control::ki)?,
                kd: self.q_def(&key::control::kd)?,
                anti_windup: self.flag_def(&key::control::anti_windup)?,
            }),
            "onoff" => Law::OnOff {
                hysteresis: self.measured_def(&key::control::hysteresis, diff)?,
            },
            _ => Law::Vsc {
                lambda: self.q_def(&key::control::lambda)?,
                boundary_layer: self.measured_def(&key::control::boundary_layer, diff)?,
            },
        })
    }

    /// What the command is at the plant (`output`; `carrier` only for a duty).
    fn output(&mut self) -> Result<Output, ConfigError> {
        let output_name = self.text(&key::control::output)?;
        let output = match output_name {
            "voltage" => Output::Voltage,
            "duty" => Output::Duty {
                carrier: self.q_def(&key::control::carrier)?,
            },
            _ => Output::Current,
        };
        if self.is_set(&key::control::carrier) && output_name != "duty" {
            return Err(self.err(
                &key::control::carrier,
                format!(
                    "applies only to {output} = \"duty\", found \"{output_name}\"",
                    output = key::control::output
                ),
            ));
        }
        Ok(output)
    }

    /// The set-point profile (`[control] profile` and its keys).
    fn profile(&mut self, abs: Dimension, diff: Dimension) -> Result<Profile, ConfigError> {
        let profile = self.text(&key::control::profile)?;
        for (name, profiles) in PROFILE_KEYS {
            let key = format!("control.{name}");
            if self.is_set(&key) && !profiles.contains(&profile) {
                let kinds: Vec<String> = profiles.iter().map(|p| format!("\"{p}\"")).collect();
                return Err(self.err(
                    &key,
                    format!(
                        "does not apply to {control_profile} = \"{profile}\"{}; it is for {}",
                        if self.is_set(&key::control::profile) {
                            ""
                        } else {
                            ", the default"
                        },
                        kinds.join(" or "),
                        control_profile = key::control::profile
                    ),
                ));
            }
        }
        let ctx = format!(
            "for {control_profile} = \"{profile}\"",
            control_profile = key::control::profile
        );
        let sp = |b: &Self| b.measured_req(&key::control::setpoint, abs, &ctx);
        let init = |b: &Self| b.measured_req(&key::control::initial, abs, &ctx);
        let p = match profile {
            "step" => Profile::Step {
                initial: init(self)?,
                value: sp(self)?,
                at: self.q_def(&key::control::at)?,
            },
            "ramp" => Profile::Ramp {
                from: init(self)?,
                to: sp(self)?,
                start: self.q_def(&key::control::at)?,
                duration: self.q_req(&key::control::ramp_time, &ctx)?,
            },
            "sine" => Profile::Sine {
                offset: sp(self)?,
                amplitude: self.measured_req(&key::control::amplitude, diff, &ctx)?,
                frequency: self.q_req(&key::control::frequency, &ctx)?,
                phase: self.q_def(&key::control::phase)?,
            },
            "square" => Profile::Square {
                low: init(self)?,
                high: sp(self)?,
                period: self.q_req(&key::control::period, &ctx)?,
                duty: self.q_def(&key::control::duty)?,
            },
            "table" => self.table_profile(abs, &ctx)?,
            "csv" => self.csv_profile(abs, &ctx)?,
            _ => Profile::Step {
                initial: sp(self)?,
                value: sp(self)?,
                at: 0.0,
            },
        };
        Ok(p)
    }

    /// A set-point table, `points`: `[time, value]` pairs, times increasing, values of `abs`.
    fn table_profile(&self, abs: Dimension, ctx: &str) -> Result<Profile, ConfigError> {
        let key = &key::control::points;
        let Some(e) = self.cfg.entry(key) else {
            return Err(self.err(
                key,
                format!("is required {ctx} (e.g. {key} = [[0, \"0 mm\"], [\"1 s\", \"1 mm\"]])"),
            ));
        };
        series_shape(&e.value).map_err(|(m, l)| self.cfg.error_at_line(key, l, m))?;
        let Raw::Array(items) = &e.value else {
            return Err(self.err(key, "expected an array"));
        };
        let mut points: Vec<(f64, f64)> = Vec::with_capacity(items.len());
        for (n, (item, line)) in items.iter().enumerate() {
            let fail = |m: String| self.cfg.error_at_line(key, *line, m);
            let Raw::Array(pair) = item else {
                return Err(fail(format!("point {}: expected a pair", n + 1)));
            };
            let t = quantity_of(&pair[0].0, Dimension::Time)
                .map_err(|m| fail(format!("point {}: time: {m}", n + 1)))?
                .value;
            let v = quantity_of(&pair[1].0, abs)
                .map_err(|m| fail(format!("point {}: value: {m}", n + 1)))?
                .value;
            increasing(&points, t, &format!("point {}", n + 1)).map_err(fail)?;
            points.push((t, v));
        }
        Ok(Profile::Table { points })
    }

    /// A set-point CSV, `file`: `time, value` rows, values of `abs`.
    fn csv_profile(&self, abs: Dimension, ctx: &str) -> Result<Profile, ConfigError> {
        let points =
            self.data_file(&key::control::file, ctx, "setpoint.csv", "set-point", |t| {
                parse_series(t, abs)
            })?;
        Ok(Profile::Table { points })
    }
}

/// Rows of `time, value` (the value of dimension `d`) from a CSV text, header optional; errors
/// carry the 1-based row.
fn parse_series(text: &str, d: Dimension) -> Result<super::Points, (Option<usize>, String)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (row, l, fields) in csv_rows(text) {
        if fields.len() != 2 {
            return Err((
                Some(row),
                format!(
                    "expected two columns (time, value), found {}: \"{}\"",
                    fields.len(),
                    super::super::clip(l, super::super::MAX_QUOTE_CHARS)
                ),
            ));
        }
        let t = units::parse(fields[0], Dimension::Time)
            .map_err(|e| (Some(row), format!("time: {}", e.0)))?
            .value;
        let v = units::parse(fields[1], d)
            .map_err(|e| (Some(row), format!("value: {}", e.0)))?
            .value;
        increasing(&out, t, "row").map_err(|m| (Some(row), m))?;
        if out.len() == super::MAX_DRIVE_POINTS {
            return Err((
                Some(row),
                format!("more than {} rows", super::MAX_DRIVE_POINTS),
            ));
        }
        out.push((t, v));
    }
    if out.is_empty() {
        return Err((None, "holds no rows of time, value".into()));
    }
    Ok(out)
}
