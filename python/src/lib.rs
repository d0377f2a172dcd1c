//! `smasim._smasim`: the native half of the `smasim` Python package (pyo3, abi3). The pure-Python
//! package (python/smasim) wraps it: this module takes and returns plain data (strings, numbers,
//! lists, JSON text and little-endian f64 bytes that become NumPy arrays), builds scenarios through
//! the configuration layer exactly as the command line does, and releases the GIL during every run.

use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use smasim_config::key;
use smasim_config::Config;
use smasim_core::scenario::Scenario;
use smasim_core::sim::{self, Sample};
use smasim_core::units::Dimension;
use smasim_core::Error;
use std::path::PathBuf;
use std::sync::Mutex;

pyo3::create_exception!(
    _smasim,
    SmasimError,
    PyException,
    "Base class of every error smasim raises."
);
pyo3::create_exception!(
    _smasim,
    InputError,
    SmasimError,
    "Bad input: a malformed or impossible value (the command line's exit status 2)."
);
pyo3::create_exception!(
    _smasim,
    ConfigError,
    InputError,
    "A configuration error, with the attributes `file`, `line` (or None), `key` (or None) and `message`."
);
pyo3::create_exception!(
    _smasim,
    RunError,
    SmasimError,
    "The run itself failed: no equilibrium, no convergence, overheating, no feasible design (exit status 1)."
);

/// The Python exception for a configuration error, its parts as attributes.
fn config_err(py: Python<'_>, e: &smasim_config::ConfigError) -> PyErr {
    let err = ConfigError::new_err(e.to_string());
    let v = err.value(py);
    let _ = v.setattr("file", e.file.clone());
    let _ = v.setattr("line", e.line);
    let _ = v.setattr("key", e.key.clone());
    let _ = v.setattr("message", e.message.clone());
    err
}

/// The Python exception for a library error: `Invalid` (a located configuration error) →
/// ConfigError with its parts, `Input` → InputError, `Run` and `Io` → RunError.
fn lib_err(py: Python<'_>, e: Error) -> PyErr {
    match e {
        Error::Invalid {
            ref file,
            line,
            ref key,
            ref message,
        } => {
            let err = ConfigError::new_err(e.to_string());
            let v = err.value(py);
            let _ = v.setattr("file", file.clone());
            let _ = v.setattr("line", line);
            let _ = v.setattr("key", key.clone());
            let _ = v.setattr("message", message.clone());
            err
        }
        Error::Input(m) => {
            let err = InputError::new_err(m.clone());
            let _ = err.value(py).setattr("message", m);
            err
        }
        other => {
            let m = other.to_string();
            let err = RunError::new_err(m.clone());
            let _ = err.value(py).setattr("message", m);
            err
        }
    }
}

fn input(m: impl Into<String>) -> Error {
    Error::Input(m.into())
}

fn json_text<T: serde::Serialize + ?Sized>(what: &str, v: &T) -> Result<String, Error> {
    serde_json::to_string(v).map_err(|e| Error::Run(format!("{what}: {e}")))
}

/// A value within [lo, hi], or an input error naming the argument (the bounds of the command line).
fn within(name: &str, v: f64, lo: f64, hi: f64) -> Result<f64, Error> {
    if v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(input(format!(
            "{name} = {v}: expected a value from {lo} to {hi} (SI)"
        )))
    }
}

/// The dimension of that name.
fn dimension(name: &str) -> Result<Dimension, Error> {
    Ok(match name {
        "dimensionless" => Dimension::Dimensionless,
        "length" => Dimension::Length,
        "angle" => Dimension::Angle,
        "time" => Dimension::Time,
        "current" => Dimension::Current,
        "temperature" => Dimension::Temperature,
        "temperature_difference" => Dimension::TemperatureDifference,
        "force" => Dimension::Force,
        "stiffness" => Dimension::Stiffness,
        "pressure" => Dimension::Pressure,
        "speed" => Dimension::Speed,
        other => return Err(input(format!("no dimension `{other}`"))),
    })
}

/// Parses a quantity with a unit (`"100 um"`, `"20 degC"`, `"4 bar"`) into its SI value.
#[pyfunction]
fn parse_quantity(py: Python<'_>, text: &str, dim: &str) -> PyResult<f64> {
    let d = dimension(dim).map_err(|e| lib_err(py, e))?;
    smasim_core::units::parse(text, d)
        .map(|p| p.value)
        .map_err(|e| lib_err(py, input(format!("`{text}`: {e}"))))
}

/// The embedded examples: (name, description) pairs.
#[pyfunction]
fn examples() -> Vec<(String, String)> {
    smasim_config::examples::EXAMPLES
        .iter()
        .map(|e| (e.name.to_string(), e.description.to_string()))
        .collect()
}

/// The TOML text of an embedded example.
#[pyfunction]
fn example_text(py: Python<'_>, name: &str) -> PyResult<String> {
    smasim_config::examples::example(name)
        .map(|e| e.text.to_string())
        .ok_or_else(|| {
            lib_err(
                py,
                input(smasim_config::examples::unknown_example_message(name)),
            )
        })
}

/// Formats numbers as the command line's CSV files do (shortest round-trip digits, positional for
/// 1e-4 ≤ |v| < 1e15, exponent form otherwise).
#[pyfunction]
fn format_f64(v: f64) -> String {
    smasim_core::trace::format_f64(v)
}

/// A table of numbers (row-major little-endian f64 `raw`, `rows` × the header's width) as the text
/// the command line's CSV files hold: the same header, digits ([`format_f64`]) and line ends.
#[pyfunction]
fn csv_text(py: Python<'_>, header: Vec<String>, rows: usize, raw: &[u8]) -> PyResult<String> {
    let width = header.len();
    if raw.len() != rows * width * 8 {
        return Err(lib_err(
            py,
            Error::Input(format!(
                "csv: {} bytes for {rows} rows of {width} numbers",
                raw.len()
            )),
        ));
    }
    let mut text = header.join(",");
    text.push('\n');
    for row in raw.chunks_exact((width * 8).max(1)).take(rows) {
        let cells: Vec<String> = row
            .chunks_exact(8)
            .map(|b| format_f64(f64::from_le_bytes(b.try_into().expect("8 bytes"))))
            .collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    Ok(text)
}

/// A configuration given as JSON (a Python dict through `json.dumps`) as TOML text: objects become
/// tables, arrays arrays, and numbers keep their integer or float kind.
#[pyfunction]
fn toml_text(py: Python<'_>, json: &str) -> PyResult<String> {
    let value: serde_json::Value = serde_json::from_str(json)
        .map_err(|e| lib_err(py, Error::Input(format!("the configuration dict: {e}"))))?;
    toml::to_string(&value)
        .map_err(|e| lib_err(py, Error::Input(format!("the configuration dict: {e}"))))
}

/// The text of an input file as the command line reads it: a regular file of at most 16 MB in
/// UTF-8 (a FIFO or a device is refused, not read forever). None and the reason when it cannot be.
#[pyfunction]
fn read_input(py: Python<'_>, path: PathBuf) -> (Option<String>, Option<String>) {
    match py.detach(|| smasim_config::read_input(&path)) {
        Ok(text) => (Some(text), None),
        Err(why) => (None, Some(why)),
    }
}

/// The trace's column names (those of trace.csv).
#[pyfunction]
fn trace_header(antagonist: bool) -> Vec<String> {
    smasim_core::trace::header(antagonist)
        .into_iter()
        .map(String::from)
        .collect()
}

/// A built scenario: the configuration it came from and the validated scenario.
#[pyclass(module = "smasim._smasim", frozen)]
struct NativeScenario {
    config: Config,
    scenario: Scenario,
    warnings: Vec<String>,
    /// The `[control]` table, when the configuration has one: `simulate` runs the closed loop.
    control: Option<smasim_config::ControlConfig>,
    /// The covariance of fitted keys carried by the last fragment that has one (for `bands`).
    covariance: Option<smasim_config::calibrate::FitCovariance>,
}

/// Builds a scenario from TOML text: `name` is the configuration's name in messages (a file's
/// path), `base_dir` the base of relative paths, `sets` the `KEY=VALUE` overrides in order and
/// `scenario_name` the name of the outputs, and `fragments` the (name, text) of fitted fragments
/// merged in order before the overrides, as `--with` merges them.
#[pyfunction]
#[pyo3(signature = (name, text, base_dir, sets, scenario_name, fragments=Vec::new()))]
fn build(
    py: Python<'_>,
    name: &str,
    text: &str,
    base_dir: Option<PathBuf>,
    sets: Vec<String>,
    scenario_name: &str,
    fragments: Vec<(String, String)>,
) -> PyResult<NativeScenario> {
    let mut config =
        Config::from_str(name, text, base_dir.as_deref()).map_err(|e| config_err(py, &e))?;
    let mut covariance = None;
    for (frag_name, frag_text) in &fragments {
        let (frag, cov) = Config::fragment_from_str(frag_name, frag_text, None)
            .map_err(|e| config_err(py, &e))?;
        config.merge(&frag);
        if cov.is_some() {
            covariance = cov;
        }
    }
    for s in &sets {
        config.set(s).map_err(|e| config_err(py, &e))?;
    }
    let built = config.build().map_err(|e| config_err(py, &e))?;
    let mut scenario = built.scenario;
    scenario.name = scenario_name.to_string();
    Ok(NativeScenario {
        config,
        scenario,
        warnings: built.warnings,
        control: built.control,
        covariance,
    })
}

/// A finished run as plain data: header, row count, the rows as little-endian f64 bytes (row-major)
/// and the summary as JSON text (summary.json's keys).
type RunData = (Vec<String>, usize, Py<PyBytes>, String);

fn run_data(
    py: Python<'_>,
    sc: &Scenario,
    load_warnings: &[String],
    out: &sim::Outcome,
) -> PyResult<RunData> {
    let antagonist = sc.antagonist.is_some();
    let rows = out
        .samples
        .iter()
        .map(|s| smasim_core::trace::row(s, antagonist));
    let header = trace_header(antagonist);
    rows_data(py, sc, load_warnings, out, header, rows, None)
}

/// [`run_data`] of any rows (the closed loop's carry three more columns) and extra summary keys.
fn rows_data(
    py: Python<'_>,
    sc: &Scenario,
    load_warnings: &[String],
    out: &sim::Outcome,
    header: Vec<String>,
    rows: impl Iterator<Item = Vec<f64>>,
    extra: Option<serde_json::Value>,
) -> PyResult<RunData> {
    let width = header.len();
    // written straight into the Python bytes object, row by row
    let bytes = PyBytes::new_with(py, out.samples.len() * width * 8, |buf| {
        for (row, chunk) in rows.zip(buf.chunks_exact_mut(width * 8)) {
            for (v, b) in row.iter().zip(chunk.chunks_exact_mut(8)) {
                b.copy_from_slice(&v.to_le_bytes());
            }
        }
        Ok(())
    })?;
    let run_warnings = sim::run_warnings(&out.summary);
    let mut summary = serde_json::to_value(&out.summary)
        .map_err(|e| lib_err(py, Error::Run(format!("summary: {e}"))))?;
    if let serde_json::Value::Object(m) = &mut summary {
        m.insert("name".into(), sc.name.clone().into());
        m.insert("samples".into(), out.samples.len().into());
        if let Some(serde_json::Value::Object(x)) = extra {
            m.extend(x);
        }
        let all: Vec<String> = load_warnings.iter().chain(&run_warnings).cloned().collect();
        m.insert("warnings".into(), all.into());
    }
    Ok((
        header,
        out.samples.len(),
        bytes.unbind(),
        summary.to_string(),
    ))
}

/// The closed loop of a scenario with `[control]`, as `smasim simulate` runs it (without
/// `--tune`): the trace with setpoint, measured and command, the summary with the tracking figures.
fn closed_loop_data(
    py: Python<'_>,
    sc: &Scenario,
    load_warnings: &[String],
    ctl: &smasim_config::ControlConfig,
) -> PyResult<RunData> {
    if ctl.untuned {
        return Err(lib_err(
            py,
            Error::Input(format!(
                "{}: the PID gains kp, ki and kd are all 0; give them (or choose them with \
                     `smasim simulate --tune`)",
                key::control::kp
            )),
        ));
    }
    let run = py.detach(|| -> Result<_, Error> {
        let spec = ctl.resolve(sc)?;
        let cl = smasim_core::control::run(sc, &spec)?;
        Ok((spec, cl))
    });
    let (spec, cl) = run.map_err(|e| lib_err(py, e))?;
    let antagonist = sc.antagonist.is_some();
    let mut header = trace_header(antagonist);
    header.extend(smasim_core::control::ClosedLoop::COLUMNS.map(String::from));
    let mut extra = serde_json::to_value(&cl.summary)
        .map_err(|e| lib_err(py, Error::Run(format!("summary: {e}"))))?;
    if let serde_json::Value::Object(m) = &mut extra {
        m.insert(
            "control".into(),
            serde_json::json!({
                "kind": spec.kind.kind(), "measure": spec.measure.name(),
                "output": spec.output.name(), "rate_Hz": spec.rate, "ticks": cl.records.len(),
                "error_unit": spec.error_unit(), "command_unit": spec.command_unit(),
            }),
        );
    }
    let rows: Vec<Vec<f64>> = cl.rows(&spec, antagonist).collect();
    rows_data(
        py,
        sc,
        load_warnings,
        &cl.outcome,
        header,
        rows.into_iter(),
        Some(extra),
    )
}

fn sample_row(s: &Sample, antagonist: bool) -> Vec<f64> {
    smasim_core::trace::row(s, antagonist)
}

#[pymethods]
impl NativeScenario {
    /// The scenario's name (outputs).
    #[getter]
    fn name(&self) -> String {
        self.scenario.name.clone()
    }

    /// Warnings of the configuration layer.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Whether the scenario has an antagonist (and the trace its three columns).
    #[getter]
    fn antagonist(&self) -> bool {
        self.scenario.antagonist.is_some()
    }

    /// The simulated duration, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.scenario.simulation.duration
    }

    /// A numeric configuration value in SI, or None when the key has no numeric value.
    fn get_number(&self, key: &str) -> Option<f64> {
        self.config.get_number(key)
    }

    /// `smasim check --json` (the application layer's report: the derived quantities, every
    /// warning, the `[control]` loop's description), as JSON text.
    fn check(&self, py: Python<'_>) -> PyResult<String> {
        let (sc, ctl, warnings) = (&self.scenario, self.control.as_ref(), &self.warnings);
        let req = smasim_app::check::CheckRequest::default();
        let rep = py.detach(|| req.run(sc, ctl, warnings).and_then(|r| r.json()));
        let rep = rep.map_err(|e| lib_err(py, e))?;
        json_text("check", &rep).map_err(|e| lib_err(py, e))
    }

    /// `smasim simulate`: the whole run (GIL released); the closed loop with `[control]`.
    fn simulate(&self, py: Python<'_>) -> PyResult<RunData> {
        let sc = &self.scenario;
        if let Some(ctl) = &self.control {
            return closed_loop_data(py, sc, &self.warnings, ctl);
        }
        let out = py
            .detach(|| sim::simulate(sc))
            .map_err(|e| lib_err(py, e))?;
        run_data(py, sc, &self.warnings, &out)
    }

    /// `smasim simulate --samples N --seed S`: the prediction bands from the fitted fragment's
    /// covariance (GIL released), as bands.csv's header and rows and summary.json's "band".
    fn bands(&self, py: Python<'_>, samples: usize, seed: u64) -> PyResult<RunData> {
        let sc = &self.scenario;
        if self.control.is_some() {
            return Err(lib_err(
                py,
                Error::Input(
                    "bands: the scenario has a [control] table; prediction bands are drawn for open-loop runs".into(),
                ),
            ));
        }
        let antagonist = sc.antagonist.is_some();
        let header = trace_header(antagonist);
        let run = py.detach(|| -> Result<_, Error> {
            let nominal = sim::simulate(sc)?;
            let bands = smasim_app::bands::run(&smasim_app::bands::BandRequest {
                config: &self.config,
                scenario: sc,
                covariance: self.covariance.as_ref(),
                samples,
                seed,
                cells: nominal.samples.len() * header.len(),
            })?;
            Ok(bands)
        });
        let bands = run.map_err(|e| lib_err(py, e))?;
        let names: Vec<&str> = header.iter().map(String::as_str).collect();
        let band_header = smasim_app::bands::Bands::header(&names);
        let width = band_header.len();
        let rows = bands.trace.len();
        let bytes = PyBytes::new_with(py, rows * width * 8, |buf| {
            for (row, chunk) in bands.rows().zip(buf.chunks_exact_mut(width * 8)) {
                for (v, b) in row.iter().zip(chunk.chunks_exact_mut(8)) {
                    b.copy_from_slice(&v.to_le_bytes());
                }
            }
            Ok(())
        })?;
        Ok((
            band_header,
            rows,
            bytes.unbind(),
            bands.summary_json().to_string(),
        ))
    }

    /// The summary alone (no trace crosses into Python): for Monte Carlo runs and benchmarks.
    fn simulate_summary(&self, py: Python<'_>) -> PyResult<String> {
        let sc = &self.scenario;
        if let Some(ctl) = &self.control {
            return closed_loop_data(py, sc, &self.warnings, ctl).map(|d| d.3);
        }
        let out = py
            .detach(|| sim::simulate(sc))
            .map_err(|e| lib_err(py, e))?;
        json_text("summary", &out.summary).map_err(|e| lib_err(py, e))
    }

    /// Benchmark: seconds of `n` runs of the Rust call `smasim_core::sim::simulate` (GIL released),
    /// with nothing crossing into Python.
    fn time_simulate(&self, py: Python<'_>, n: usize) -> PyResult<f64> {
        let sc = &self.scenario;
        let r = py.detach(|| -> Result<f64, Error> {
            let start = std::time::Instant::now();
            for _ in 0..n {
                std::hint::black_box(sim::simulate(std::hint::black_box(sc))?);
            }
            Ok(start.elapsed().as_secs_f64())
        });
        r.map_err(|e| lib_err(py, e))
    }

    /// `smasim curves`: the command's options as text (`--fractions`, `--temperatures`,
    /// `--extension`), drawn, checked and limited by the application layer as the CLI's are. JSON
    /// text: `curves --json`'s document.
    #[pyo3(signature = (fractions=None, temperatures=None, extension=None))]
    fn curves(
        &self,
        py: Python<'_>,
        fractions: Option<String>,
        temperatures: Option<String>,
        extension: Option<String>,
    ) -> PyResult<String> {
        let sc = &self.scenario;
        let req = smasim_app::curves::CurvesRequest {
            fractions,
            temperatures,
            extension,
        };
        let r = py.detach(|| -> Result<String, Error> {
            let report = req.run(sc)?;
            json_text("curves", &report.json()?)
        });
        r.map_err(|e| lib_err(py, e))
    }

    /// `smasim sweep`: one or two `KEY=A..B[:N]` specifications, metric names and the stroke of
    /// `force_at_stroke` (text with its unit), planned and limited by the application layer as
    /// the CLI's are. JSON text: the points in row-major order (GIL released; in parallel).
    #[pyo3(signature = (vary, metrics, stroke=None))]
    fn sweep(
        &self,
        py: Python<'_>,
        vary: Vec<String>,
        metrics: Vec<String>,
        stroke: Option<String>,
    ) -> PyResult<String> {
        let config = &self.config;
        let req = smasim_app::sweep::SweepRequest {
            vary,
            metric: metrics,
            stroke,
        };
        let r = py.detach(|| -> Result<String, Error> {
            let report = req.plan()?.run(config, &|| {})?;
            let keys: Vec<&str> = report.plan.varies.iter().map(|v| v.key.as_str()).collect();
            let names: Vec<&str> = report.plan.metrics.iter().map(|m| m.name()).collect();
            let pts: Vec<serde_json::Value> = report
                .points
                .iter()
                .map(|p| {
                    serde_json::json!({
                        "values": p.values,
                        "metrics": p.metrics,
                        "error": p.error,
                    })
                })
                .collect();
            json_text(
                "sweep",
                &serde_json::json!({ "keys": keys, "metrics": names, "points": pts }),
            )
        });
        r.map_err(|e| lib_err(py, e))
    }

    /// A stepping simulation of this scenario.
    fn simulation(&self, py: Python<'_>) -> PyResult<NativeSimulation> {
        let sc = &self.scenario;
        let run = py
            .detach(|| sim::Simulation::new(sc))
            .map_err(|e| lib_err(py, e))?;
        Ok(NativeSimulation {
            run: Mutex::new(Some(run)),
            antagonist: sc.antagonist.is_some(),
            scenario: sc.clone(),
            warnings: self.warnings.clone(),
        })
    }
}

/// The stepping simulation: advance, read, change the input, continue.
#[pyclass(module = "smasim._smasim", frozen)]
struct NativeSimulation {
    run: Mutex<Option<sim::Simulation>>,
    antagonist: bool,
    scenario: Scenario,
    warnings: Vec<String>,
}

impl NativeSimulation {
    fn with<R>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut sim::Simulation) -> Result<R, Error> + Send,
    ) -> PyResult<R>
    where
        R: Send,
    {
        let r = py.detach(|| {
            let mut guard = self.run.lock().unwrap_or_else(|p| p.into_inner());
            match guard.as_mut() {
                Some(run) => f(run),
                None => Err(input("the simulation is finished")),
            }
        });
        r.map_err(|e| lib_err(py, e))
    }
}

#[pymethods]
impl NativeSimulation {
    /// The simulated time reached, s.
    #[getter]
    fn time(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |r| Ok(r.time()))
    }

    /// The end of the run, s.
    #[getter]
    fn duration(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |r| Ok(r.duration()))
    }

    /// Advances to `t` (at most the duration); returns the time reached (GIL released).
    fn advance_to(&self, py: Python<'_>, t: f64) -> PyResult<f64> {
        self.with(py, |r| r.advance_to(t))
    }

    /// Holds a constant terminal current on unit `unit` (0 the actuator, 1 the antagonist).
    #[pyo3(signature = (current, unit=0))]
    fn set_current(&self, py: Python<'_>, current: f64, unit: usize) -> PyResult<()> {
        self.with(py, |r| r.set_current(unit, current))
    }

    /// The present sample as a row of the trace's columns.
    fn sample(&self, py: Python<'_>) -> PyResult<Vec<f64>> {
        let a = self.antagonist;
        self.with(py, move |r| r.sample().map(|s| sample_row(&s, a)))
    }

    /// Rows written so far.
    fn rows(&self, py: Python<'_>) -> PyResult<usize> {
        self.with(py, |r| Ok(r.samples().len()))
    }

    /// Ends the run where it is: the same data as `NativeScenario.simulate`.
    fn finish(&self, py: Python<'_>) -> PyResult<RunData> {
        let taken = {
            let mut guard = self.run.lock().unwrap_or_else(|p| p.into_inner());
            guard.take()
        };
        let Some(run) = taken else {
            return Err(lib_err(py, input("the simulation is finished")));
        };
        let out = py.detach(|| run.finish()).map_err(|e| lib_err(py, e))?;
        run_data(py, &self.scenario, &self.warnings, &out)
    }
}

/// `smasim compare`: the command's options as text with units, read, checked and run by the
/// application layer as the CLI's are. JSON text of compare.json.
#[pyfunction]
#[pyo3(signature = (diameter, length, stroke, force, pressure, current, fiber, material,
    max_stress, top, medium, flow_speed))]
#[allow(clippy::too_many_arguments)]
fn compare(
    py: Python<'_>,
    diameter: String,
    length: String,
    stroke: String,
    force: Option<String>,
    pressure: String,
    current: Option<String>,
    fiber: Vec<String>,
    material: String,
    max_stress: String,
    top: usize,
    medium: String,
    flow_speed: Option<String>,
) -> PyResult<String> {
    let req = smasim_app::compare::CompareRequest {
        diameter,
        length,
        stroke,
        force,
        pressure,
        current,
        fiber,
        material,
        max_stress,
        top,
        medium,
        flow_speed,
    };
    let r =
        py.detach(move || -> Result<String, Error> { json_text("compare", &req.run()?.json()?) });
    r.map_err(|e| lib_err(py, e))
}

/// A finished fit for Python: the report (`fit … --json`), the fragment `--write` writes and every
/// series point by point, each as text (JSON, TOML, JSON).
type FitData = (String, String, String);

fn fit_data(
    py: Python<'_>,
    command: &str,
    cal: &smasim_config::calibrate::Calibration,
) -> PyResult<FitData> {
    use smasim_config::fit_report;
    let warnings = fit_report::warnings(command, cal);
    let report = fit_report::json(command, cal, &warnings);
    let text = |v: &serde_json::Value| json_text("fit", v).map_err(|e| lib_err(py, e));
    Ok((
        text(&report)?,
        smasim_config::calibrate::fragment_toml(command, cal),
        text(&fit_report::residuals_json(cal))?,
    ))
}

fn fit_settings(
    starts: usize,
    seed: u64,
) -> Result<smasim_config::calibrate::Settings<'static>, Error> {
    let mut s = smasim_config::calibrate::Settings::default();
    let max = smasim_config::calibrate::MAX_STARTS;
    s.options.starts = within("starts", starts as f64, 1.0, max as f64)? as usize;
    s.options.seed = seed;
    Ok(s)
}

fn fit_requests(params: &[String]) -> Result<Vec<smasim_config::calibrate::Request>, Error> {
    params
        .iter()
        .map(|t| smasim_config::calibrate::Request::parse(t).map_err(Error::from))
        .collect()
}

/// `smasim fit isobaric`: `files` as on the command line (`FILE` with a stress column, or
/// `FILE@150MPa`), from `config`'s material or the preset `material`.
#[pyfunction]
#[pyo3(signature = (files, config, material, moduli, params, fix, starts, seed))]
#[allow(clippy::too_many_arguments)]
fn fit_isobaric(
    py: Python<'_>,
    files: Vec<String>,
    config: Option<PyRef<'_, NativeScenario>>,
    material: &str,
    moduli: bool,
    params: Vec<String>,
    fix: Vec<String>,
    starts: usize,
    seed: u64,
) -> PyResult<FitData> {
    use smasim_config::calibrate::{isobaric, IsobaricSpec};
    use smasim_config::data::{file_argument, Dataset};
    let start =
        smasim_config::fit_report::isobaric_start(config.as_ref().map(|c| &c.config), material)
            .map_err(|e| lib_err(py, e))?;
    let built = start.build().map_err(|e| config_err(py, &e))?;
    let mut data = Vec::new();
    for f in &files {
        let (path, stress) = file_argument(f).map_err(|e| lib_err(py, e.into()))?;
        let d = Dataset::from_file(&path).map_err(|e| lib_err(py, e.into()))?;
        data.push((d, stress));
    }
    let spec = IsobaricSpec {
        moduli,
        extra: fit_requests(&params).map_err(|e| lib_err(py, e))?,
        fixed: fix,
    };
    let settings = fit_settings(starts, seed).map_err(|e| lib_err(py, e))?;
    let sc = &built.scenario;
    let cal = py
        .detach(|| isobaric(sc, &data, &spec, &settings))
        .map_err(|e| lib_err(py, e.into()))?;
    fit_data(py, "isobaric", &cal)
}

/// `smasim fit thermal` (`kind` "thermal", `targets` unused) or `smasim fit response` of a scenario
/// against the trace file `data`; returns the fit and the thermal fit's note (or None).
#[pyfunction]
#[pyo3(signature = (kind, scenario, data, params, targets, starts, seed))]
#[allow(clippy::too_many_arguments)]
fn fit_trace(
    py: Python<'_>,
    kind: &str,
    scenario: PyRef<'_, NativeScenario>,
    data: PathBuf,
    params: Vec<String>,
    targets: Vec<String>,
    starts: usize,
    seed: u64,
) -> PyResult<(FitData, Option<String>)> {
    use smasim_config::fit_report;
    let d = smasim_config::data::Dataset::from_file(&data).map_err(|e| lib_err(py, e.into()))?;
    let reqs = fit_requests(&params).map_err(|e| lib_err(py, e))?;
    let (config, trace, reqs, note) = match kind {
        "thermal" => fit_report::thermal_setup(&scenario.config, d, &reqs),
        _ => targets
            .iter()
            .map(|t| fit_report::target(t))
            .collect::<Result<Vec<_>, _>>()
            .and_then(|t| fit_report::response_setup(&scenario.config, d, &reqs, &t))
            .map(|(c, tr)| (c, tr, reqs, None)),
    }
    .map_err(|e| lib_err(py, e))?;
    let settings = fit_settings(starts, seed).map_err(|e| lib_err(py, e))?;
    let cal = py
        .detach(|| smasim_config::calibrate::trace(&config, &trace, &reqs, &settings))
        .map_err(|e| lib_err(py, e.into()))?;
    let command = if kind == "thermal" {
        "thermal"
    } else {
        "response"
    };
    Ok((fit_data(py, command, &cal)?, note))
}

/// `smasim design --json` through the application layer the command line prints through: `kind`
/// "woven" or "wire", `request` the JSON of the request's options (strings with units, as the
/// flags take them; absent options take the command line's defaults). Returns designs.json as
/// JSON text, each design's configuration text, and why nothing was found (or None).
#[pyfunction]
fn design_request(
    py: Python<'_>,
    kind: &str,
    request: &str,
) -> PyResult<(String, Vec<String>, Option<String>)> {
    let bad = |e: serde_json::Error| lib_err(py, input(format!("design options: {e}")));
    let (report, configs, why) = match kind {
        "wire" => {
            let req: smasim_app::wire::WireRequest = serde_json::from_str(request).map_err(bad)?;
            let r = py.detach(|| req.run()).map_err(|e| lib_err(py, e))?;
            let why = r.infeasible_message();
            (r.json().map_err(|e| lib_err(py, e))?, r.configs, why)
        }
        "woven" => {
            let req: smasim_app::woven::WovenRequest =
                serde_json::from_str(request).map_err(bad)?;
            let r = py.detach(|| req.run(None)).map_err(|e| lib_err(py, e))?;
            let why = r.infeasible_message();
            (r.json().map_err(|e| lib_err(py, e))?, r.configs, why)
        }
        other => {
            return Err(lib_err(
                py,
                input(format!("design kind `{other}`: expected woven or wire")),
            ))
        }
    };
    let text = json_text("design", &report).map_err(|e| lib_err(py, e))?;
    Ok((text, configs, why))
}

/// `smasim design material CONFIG --json` through the application layer: `request` the JSON of
/// the options (cycle_time, frequency, stroke, hold, ambient, range as the flags take them).
/// Returns the answer as JSON text and the fragment `--write` writes (None when the answer misses).
#[pyfunction]
fn design_material(
    py: Python<'_>,
    scenario: PyRef<'_, NativeScenario>,
    request: &str,
) -> PyResult<(String, Option<String>)> {
    let req: smasim_app::material::MaterialRequest = serde_json::from_str(request)
        .map_err(|e| lib_err(py, input(format!("design material options: {e}"))))?;
    let sc = &scenario.scenario;
    let report = py.detach(|| req.run(sc)).map_err(|e| lib_err(py, e))?;
    let json = report.json().map_err(|e| lib_err(py, e))?;
    let text = json_text("design material", &json).map_err(|e| lib_err(py, e))?;
    Ok((text, report.fragment))
}

/// The native module.
#[pymodule]
fn _smasim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SmasimError", py.get_type::<SmasimError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    m.add_class::<NativeScenario>()?;
    m.add_class::<NativeSimulation>()?;
    m.add_function(wrap_pyfunction!(build, m)?)?;
    m.add_function(wrap_pyfunction!(examples, m)?)?;
    m.add_function(wrap_pyfunction!(example_text, m)?)?;
    m.add_function(wrap_pyfunction!(parse_quantity, m)?)?;
    m.add_function(wrap_pyfunction!(format_f64, m)?)?;
    m.add_function(wrap_pyfunction!(csv_text, m)?)?;
    m.add_function(wrap_pyfunction!(toml_text, m)?)?;
    m.add_function(wrap_pyfunction!(read_input, m)?)?;
    m.add_function(wrap_pyfunction!(trace_header, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(fit_isobaric, m)?)?;
    m.add_function(wrap_pyfunction!(design_request, m)?)?;
    m.add_function(wrap_pyfunction!(design_material, m)?)?;
    m.add_function(wrap_pyfunction!(fit_trace, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
