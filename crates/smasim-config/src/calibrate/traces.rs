//! Traces: any numeric keys against measured trace columns, through full simulations driven by
//! the measured current, voltage or temperature (`fit thermal` and `fit response`).

use super::*;

/// The keys `fit thermal` varies for this configuration: the lumped C and a, or the heat-transfer
/// coefficient (and its quadratic term), or the flow speed of a cross-flow, and the resistivities when the data hold a resistance: the
/// austenite's and the martensite's that the wire carries, which under the transformation-strain law
/// and a load is the detwinned ρ_D (the twinned ρ_M is then barely seen, PHYSICS §1.3).
pub fn thermal_keys(sc: &Scenario, data: &Dataset) -> Vec<String> {
    let mut keys: Vec<Param> = Vec::new();
    if Param::ThermalC.get(sc).is_some() {
        keys.extend([Param::ThermalC, Param::ThermalA]);
    } else if Param::HeatTransfer.get(sc).is_some() {
        keys.push(Param::HeatTransfer);
        if Param::HeatTransferQuadratic
            .get(sc)
            .is_some_and(|v| v > 0.0)
        {
            keys.push(Param::HeatTransferQuadratic);
        }
    } else if Param::FlowSpeed.get(sc).is_some() {
        keys.push(Param::FlowSpeed);
    }
    if data.column(Quantity::Resistance).is_some() {
        let loaded = !matches!(sc.load, Load::None);
        let martensite = if sc.simulation.sublayers.carries_transformation_strain() && loaded {
            Param::ResistivityDetwinned
        } else {
            Param::ResistivityMartensite
        };
        keys.extend([martensite, Param::ResistivityAustenite]);
    }
    keys.into_iter().map(|p| p.key().to_string()).collect()
}

/// The trace columns a fit can match, in the order they are taken from the data.
pub const TRACE_TARGETS: &[Quantity] = &[
    Quantity::Stroke,
    Quantity::Force,
    Quantity::Temperature,
    Quantity::Resistance,
    Quantity::Strain,
];

pub(super) fn sample_value(q: Quantity, s: &Sample) -> f64 {
    match q {
        Quantity::Stroke => s.stroke,
        Quantity::Force => s.force,
        Quantity::Temperature => s.temperature,
        Quantity::Resistance => s.resistance,
        Quantity::Strain => s.strain,
        Quantity::Current => s.current,
        Quantity::Voltage => s.voltage,
        Quantity::Stress => s.stress,
        Quantity::Time => s.time,
    }
}

/// What drives a trace simulation: the measured current, else the voltage, else the temperature.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveColumn {
    Current,
    Voltage,
    Temperature,
}

/// A measured trace prepared for fitting.
#[derive(Debug, Clone)]
pub struct TraceData {
    pub data: Dataset,
    pub drive: DriveColumn,
    pub targets: Vec<Quantity>,
}

impl TraceData {
    /// The measured target columns, in the order of `targets`.
    fn measured(&self) -> Vec<&[f64]> {
        self.targets
            .iter()
            .map(|q| self.data.column(*q).unwrap())
            .collect()
    }

    /// Chooses the drive column and the targets (every trace column present other than the
    /// drive; `only` restricts them).
    pub fn new(data: Dataset, only: Option<&[Quantity]>) -> Result<TraceData, CalibrationError> {
        data.require(Quantity::Time, "a trace is sampled in time")?;
        let drive = if data.column(Quantity::Current).is_some() {
            DriveColumn::Current
        } else if data.column(Quantity::Voltage).is_some() {
            DriveColumn::Voltage
        } else if data.column(Quantity::Temperature).is_some() {
            DriveColumn::Temperature
        } else {
            return Err(DataError::file(
                &data.file,
                None,
                "no drive column: the simulation is driven by the measured current_A, voltage_V or (for an oven) temperature_C/temperature_K",
            )
            .into());
        };
        let targets: Vec<Quantity> = TRACE_TARGETS
            .iter()
            .copied()
            .filter(|q| data.column(*q).is_some())
            .filter(|q| !(drive == DriveColumn::Temperature && *q == Quantity::Temperature))
            .filter(|q| only.is_none_or(|o| o.contains(q)))
            .collect();
        if targets.is_empty() {
            let wanted: Vec<String> = only
                .unwrap_or(TRACE_TARGETS)
                .iter()
                .map(|q| q.names().join("/"))
                .collect();
            return Err(DataError::file(
                &data.file,
                None,
                format!(
                    "no measured column to fit: expected one of {}",
                    wanted.join(", ")
                ),
            )
            .into());
        }
        Ok(TraceData {
            data,
            drive,
            targets,
        })
    }
}

/// The scenario of `config` driven by the measured trace (table drive, the measured duration).
pub fn driven_scenario(mut sc: Scenario, t: &TraceData) -> Scenario {
    let time = t.data.column(Quantity::Time).unwrap();
    let (col, source) = match t.drive {
        DriveColumn::Current => (Quantity::Current, Source::Current),
        DriveColumn::Voltage => (
            Quantity::Voltage,
            match sc.supply.source {
                Source::Voltage { source_resistance } => Source::Voltage { source_resistance },
                _ => Source::Voltage {
                    source_resistance: 0.0,
                },
            },
        ),
        DriveColumn::Temperature => (Quantity::Temperature, Source::Temperature),
    };
    let v = t.data.column(col).unwrap();
    let t0 = time[0];
    let points: Vec<(f64, f64)> = time.iter().zip(v).map(|(a, b)| (a - t0, *b)).collect();
    let scale = v.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-30);
    sc.drive = Drive::Table {
        points: compress_path(&points, 1e-9 * scale),
    };
    sc.supply = Supply {
        source,
        ..sc.supply
    };
    let duration = time.last().unwrap() - t0;
    sc.simulation.duration = duration.max(1e-9);
    // the trace at the data's own spacing (its median), interpolated at the data's instants
    let mut dt: Vec<f64> = time.windows(2).map(|w| w[1] - w[0]).collect();
    dt.sort_by(f64::total_cmp);
    let median = dt.get(dt.len() / 2).copied().unwrap_or(duration);
    sc.simulation.output_interval = median.max(duration / 200_000.0).min(sc.simulation.duration);
    sc
}

/// The model's trace columns at the data's instants.
pub fn trace_model(sc: &Scenario, t: &TraceData) -> crate::Result<Vec<Vec<f64>>> {
    let out = simulate(sc)?;
    let time = t.data.column(Quantity::Time).unwrap();
    let t0 = time[0];
    Ok(t.targets
        .iter()
        .map(|q| {
            time.iter()
                .map(|&ti| interpolate(&out.samples, ti - t0, |s| sample_value(*q, s)))
                .collect()
        })
        .collect())
}

/// Fits configuration keys to a measured trace through full simulations; with several target
/// columns each residual is divided by its column's spread (standard deviation).
pub fn trace(
    config: &Config,
    trace: &TraceData,
    requests: &[Request],
    settings: &Settings,
) -> Result<Calibration, CalibrationError> {
    let began = Instant::now();
    if requests.is_empty() {
        return Err(FitError::NoParameters.into());
    }
    let cfg_err = |e: crate::config::ConfigError| CalibrationError::Input(e.to_string());
    let base = config.build().map_err(cfg_err)?.scenario;
    let mut keys = Vec::new();
    let mut starts = Vec::new();
    let mut bounds = Vec::new();
    let mut explicit = Vec::new();
    for r in requests {
        let dim = key_dimension(&r.key)?;
        let start = start_value(config, &base, &r.key, dim)?;
        keys.push(r.key.clone());
        starts.push(start);
        bounds.push(r.bound.unwrap_or_else(|| default_bound(dim, start)));
        explicit.push(r.bound.is_some());
    }
    let pairs = Pairs::find(&keys, &explicit);
    let (u0, ubounds) = pairs.internal(&starts, &bounds);
    let m_each = trace.data.len();
    let m = m_each * trace.targets.len();
    require_more_points(&trace.data.file, m, keys.len())?;
    let measured = trace.measured();
    let scaled = trace.targets.len() > 1;
    let scales = column_scales(&measured, scaled);
    let scenario_at = |u: &[f64]| -> Result<Scenario, String> {
        let x = pairs.external(u);
        let mut c = config.clone();
        for (k, v) in keys.iter().zip(&x) {
            c.set_number(k, *v).map_err(|e| e.to_string())?;
        }
        let sc = c.build().map_err(|e| e.to_string())?.scenario;
        Ok(driven_scenario(sc, trace))
    };
    let residuals = |x: &[f64], r: &mut [f64]| -> Result<(), String> {
        let sc = scenario_at(x)?;
        let model = trace_model(&sc, trace).map_err(|e| e.to_string())?;
        let mut k = 0;
        for ((mv, dv), s) in model.iter().zip(&measured).zip(&scales) {
            for (a, b) in mv.iter().zip(dv.iter()) {
                r[k] = (a - b) / s;
                k += 1;
            }
        }
        Ok(())
    };
    // a flat residual: the data cannot tell the parameters apart from a constant
    let sol = least_squares_observed(
        &residuals,
        m,
        &u0,
        &ubounds,
        &settings.options,
        settings.observe,
    )
    .map_err(|e| match e {
        FitError::Flat => flat_residual(trace, &keys),
        other => other.into(),
    })?;
    let sc = scenario_at(&sol.x).map_err(CalibrationError::Input)?;
    let sol = pairs.externalize(sol);
    let model = trace_model(&sc, trace).map_err(|e| CalibrationError::Input(e.to_string()))?;
    let series = trace_series(trace, model, &measured);
    let n = keys.len();
    Ok(Calibration {
        parameters: fitted(&keys, &starts, &bounds, &sol, n),
        solution: sol,
        series,
        elapsed_s: began.elapsed().as_secs_f64(),
        scaled,
    })
}

/// Where a trace fit starts `key`: the configuration's value, else the built scenario's, else the
/// key's documented default; an error asking for a value when none of them has one.
fn start_value(
    config: &Config,
    base: &Scenario,
    key: &str,
    dim: Dimension,
) -> Result<f64, CalibrationError> {
    config
        .get_number(key)
        .or_else(|| Param::from_key(key).and_then(|p| p.get(base)))
        .or_else(|| {
            // the key's documented default ("300 degC"), when it has one
            let d = key_doc(key)?;
            crate::units::parse(d.default, dim).ok().map(|p| p.value)
        })
        .ok_or_else(|| {
            CalibrationError::Input(format!(
                "--param `{key}`: the configuration gives no value to start from (set it, e.g. --set {key}=...)"
            ))
        })
}

/// The divisor of each target column's residuals: its standard deviation when several columns
/// are fitted together (its mean's magnitude when it is constant), 1 for a single column.
fn column_scales(measured: &[&[f64]], scaled: bool) -> Vec<f64> {
    measured
        .iter()
        .map(|v| {
            if !scaled {
                return 1.0;
            }
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
            if sd > 0.0 {
                sd
            } else {
                mean.abs().max(1e-30)
            }
        })
        .collect()
}

/// The error of a flat residual: the data cannot tell the parameters `keys` apart from a constant.
fn flat_residual(trace: &TraceData, keys: &[String]) -> CalibrationError {
    CalibrationError::Data(DataError::file(
        &trace.data.file,
        None,
        format!(
            "the residual against {} does not change with {}: these data cannot determine it; fit it to data it moves, or leave out its --param",
            trace
                .targets
                .iter()
                .map(|q| trace.data.header(*q).unwrap_or(""))
                .collect::<Vec<_>>()
                .join(", "),
            keys.join(", ")
        ),
    ))
}

/// The fitted model's columns against the measured ones, one series per target column.
fn trace_series(trace: &TraceData, model: Vec<Vec<f64>>, measured: &[&[f64]]) -> Vec<SeriesFit> {
    let time = trace.data.column(Quantity::Time).unwrap();
    trace
        .targets
        .iter()
        .zip(model)
        .zip(measured)
        .map(|((q, mv), dv)| SeriesFit {
            label: format!(
                "{}: {}",
                trace.data.file,
                trace.data.header(*q).unwrap_or("")
            ),
            quantity: *q,
            x: time.to_vec(),
            x_quantity: Quantity::Time,
            measured: dv.to_vec(),
            residual_rms: rms_diff(&mv, dv),
            model: mv,
        })
        .collect()
}
