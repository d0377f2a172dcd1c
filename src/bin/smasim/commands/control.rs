//! Closed-loop control from the command line: `simulate` on a configuration with a `[control]`
//! table runs the sampled controller instead of `[drive]`, and `simulate --tune` first chooses PID
//! gains (the `fit` optimiser on the integral of |error|). Kept apart from simulate.rs, which calls
//! [`simulate`] when the table is there.

use super::common::{finite_json, print_json, report_written, warn_all, Loaded};
use smasim::config::key;
use smasim::config::ControlConfig;
use smasim::control::{ClosedLoop, ControlSpec, Law, Measure, Output};
use smasim::model::thermal::ZERO_CELSIUS;
use smasim::output::{write_atomic, write_csv_stream, write_json};
use smasim::plot::{write_panels, Chart, Style};
use std::path::PathBuf;

/// The `[control]` of a loaded configuration, if it has one (the configuration is built again:
/// the scenario is the one loaded).
pub fn of(loaded: &Loaded) -> anyhow::Result<Option<ControlConfig>> {
    Ok(loaded.config.build().map_err(smasim::Error::from)?.control)
}

/// The law and its gains, as JSON.
fn law_json(spec: &ControlSpec) -> serde_json::Value {
    serde_json::to_value(smasim_app::check::LawReport::of(&spec.kind))
        .unwrap_or(serde_json::Value::Null)
}

/// A field the core refused at run time (the control rate), located at its key's file and line.
pub(super) fn at_key(loaded: &Loaded, e: smasim::Error) -> smasim::Error {
    match e {
        smasim::Error::Invalid {
            file,
            key: Some(key),
            message,
            ..
        } if file.is_empty() => loaded.config.error_at(&key, message).into(),
        e => e,
    }
}

/// `simulate` with a `[control]` table: the closed loop, its files and summary. `tune` chooses
/// the PID gains first.
pub fn simulate(
    loaded: &Loaded,
    ctl: &ControlConfig,
    tune: bool,
    out: &std::path::Path,
    json: bool,
    no_plots: bool,
) -> anyhow::Result<u8> {
    warn_all(&loaded.warnings);
    let sc = &loaded.scenario;
    let mut spec = ctl.resolve(sc).map_err(|e| at_key(loaded, e))?;
    // the tuner's closed loop at its gains is the run to report: it is not run again
    let (tuned, cl) = match choose_gains(loaded, ctl, &mut spec, tune)? {
        Some((t, run)) => (Some(t), run),
        None => (None, smasim::control::run(sc, &spec)?),
    };
    let set = smasim::output::OutputSet::begin(out)?;
    let dir = set.dir().to_path_buf();
    let antagonist = sc.antagonist.is_some();
    let mut header = smasim::trace::header(antagonist);
    header.extend(ClosedLoop::COLUMNS);
    let mut written: Vec<PathBuf> = Vec::new();
    let trace = dir.join("trace.csv");
    write_csv_stream(&trace, &header, cl.rows(&spec, antagonist))?;
    written.push(trace);
    let run_warnings = smasim::sim::run_warnings(&cl.outcome.summary);
    warn_all(&run_warnings);
    let summary = summary_json(loaded, &spec, &cl, tuned.as_ref(), &run_warnings)?;
    let sp = dir.join("summary.json");
    write_json(&sp, &summary)?;
    written.push(sp);
    if let Some(t) = &tuned {
        let gains = dir.join("gains.toml");
        write_atomic(&gains, gains_toml(sc, &spec, t).as_bytes())?;
        written.push(gains);
    }
    if !no_plots {
        written.extend(super::response::response_plots(
            sc,
            &cl.outcome,
            &dir,
            None,
        )?);
        written.extend(plots(sc, &spec, &cl, &dir)?);
    }
    if json {
        print_json(&summary)?;
    } else {
        print_human(sc, &spec, &cl, tuned.as_ref());
    }
    let written = set.commit(&written)?;
    report_written(&written);
    Ok(0)
}

/// The PID gains the run uses: with `tune`, the tuner's (put into `spec`, warning when one ends
/// on the search box's upper edge) with its closed loop at them; without, the configuration's,
/// refused at `kp` when all are 0.
fn choose_gains(
    loaded: &Loaded,
    ctl: &ControlConfig,
    spec: &mut ControlSpec,
    tune: bool,
) -> anyhow::Result<Option<(smasim::control::Tuned, ClosedLoop)>> {
    if tune {
        eprintln!("tuning the PID gains (each evaluation is a closed-loop run) …");
        let (t, run) = smasim::control::tune_and_run(&loaded.scenario, spec, 3)
            .map_err(|e| at_key(loaded, e))?;
        if let Some(w) = t.edge_warning() {
            warn_all(std::slice::from_ref(&w));
        }
        spec.kind = Law::Pid(t.pid);
        Ok(Some((t, run)))
    } else {
        if ctl.untuned {
            let e: smasim::Error = loaded
                .config
                .error_at(
                    &key::control::kp,
                    "the PID gains kp, ki and kd are all 0; give them or run `simulate --tune` to choose them",
                )
                .into();
            return Err(e.into());
        }
        Ok(None)
    }
}

/// summary.json: the open-loop run's summary, the closed loop's figures over it, the law with its
/// measure, output and rate, the tuner's result when there is one, and every warning.
fn summary_json(
    loaded: &Loaded,
    spec: &ControlSpec,
    cl: &ClosedLoop,
    tuned: Option<&smasim::control::Tuned>,
    run_warnings: &[String],
) -> anyhow::Result<serde_json::Value> {
    let sc = &loaded.scenario;
    let mut summary = finite_json("summary.json", &cl.outcome.summary)?;
    let control = finite_json("summary.json", &cl.summary)?;
    if let (serde_json::Value::Object(m), serde_json::Value::Object(c)) = (&mut summary, control) {
        m.insert("name".into(), sc.name.clone().into());
        m.insert("samples".into(), cl.outcome.samples.len().into());
        // the closed loop's figures (its peak temperature counts the antagonist at every tick)
        for (k, v) in c {
            m.insert(k, v);
        }
        let mut law = law_json(spec);
        if let serde_json::Value::Object(l) = &mut law {
            l.insert("measure".into(), spec.measure.name().into());
            l.insert("output".into(), spec.output.name().into());
            l.insert("rate_Hz".into(), spec.rate.into());
            l.insert("ticks".into(), cl.records.len().into());
            l.insert("error_unit".into(), spec.error_unit().into());
            l.insert("command_unit".into(), spec.command_unit().into());
        }
        m.insert("control".into(), law);
        if let Some(t) = tuned {
            m.insert(
                "tuned".into(),
                serde_json::json!({
                    "kp": t.pid.kp, "ki": t.pid.ki, "kd": t.pid.kd,
                    "iae": t.iae, "evaluations": t.evaluations, "converged": t.converged,
                    "searched_on": t.searched_on.name(), "search_iae": t.search_iae,
                    "kp_max": t.bounds[0].hi, "ki_max": t.bounds[1].hi, "kd_max": t.bounds[2].hi,
                    "on_upper_edge": t.on_upper_edge(),
                }),
            );
        }
        let edge: Vec<String> = tuned.iter().filter_map(|t| t.edge_warning()).collect();
        let all: Vec<String> = loaded
            .warnings
            .iter()
            .chain(&edge)
            .chain(run_warnings)
            .cloned()
            .collect();
        m.insert("warnings".into(), all.into());
    }
    Ok(summary)
}

/// gains.toml: the tuned gains as a `[control]` table to merge over the configuration.
fn gains_toml(
    sc: &smasim::scenario::Scenario,
    spec: &ControlSpec,
    t: &smasim::control::Tuned,
) -> String {
    format!(
        "# PID gains chosen by `smasim simulate --tune` for {} (IAE {:.6e} {}·s); merge over the configuration\n[control]\nkp = {:e}\nki = {:e}\nkd = {:e}\n",
        sc.name,
        t.iae,
        spec.error_unit(),
        t.pid.kp,
        t.pid.ki,
        t.pid.kd
    )
}

fn print_human(
    sc: &smasim::scenario::Scenario,
    spec: &ControlSpec,
    cl: &ClosedLoop,
    tuned: Option<&smasim::control::Tuned>,
) {
    let s = &cl.summary;
    let u = spec.error_unit();
    outln!(
        "{}: closed loop, {} on {} at {} Hz ({} ticks), {} output; {} samples, {} steps",
        sc.name,
        spec.kind.kind(),
        spec.measure.name(),
        spec.rate,
        cl.records.len(),
        spec.output.name(),
        cl.outcome.samples.len(),
        cl.outcome.summary.steps
    );
    if let Some(t) = tuned {
        outln!(
            "  tuned gains        kp = {:.6e}, ki = {:.6e}, kd = {:.6e} (IAE {:.4e} {u}·s, {} runs{}{})",
            t.pid.kp,
            t.pid.ki,
            t.pid.kd,
            t.iae,
            t.evaluations,
            match t.searched_on {
                smasim::control::Plant::Full => String::new(),
                p => format!(" searched on the {} plant", p.name()),
            },
            if t.converged { "" } else { ", not converged" }
        );
    }
    outln!("  tracking rms error {:.4e} {u}", s.tracking_rms_error);
    outln!("  tracking max error {:.4e} {u}", s.tracking_max_error);
    outln!(
        "  overshoot (last set-point move)     {}",
        s.overshoot
            .map_or("— (periodic set-point)".into(), |o| format!(
                "{:.2} %",
                o * 100.0
            ))
    );
    outln!(
        "  settling time (2 %, last move)      {}",
        s.settling_time_s
            .map_or("—".into(), |t| format!("{:.4} s", t))
    );
    outln!("  steady-state error {:.4e} {u}", s.steady_state_error);
    outln!("  sensing rms error  {:.4e} {u}", s.sensing_rms_error);
    outln!("  peak temperature   {:.2} °C", s.peak_temperature_C);
    outln!("  electrical energy  {:.4} J", s.energy_J);
}

/// control.svg/png: the set-point against the response (true and measured), the command, and the
/// temperatures.
fn plots(
    sc: &smasim::scenario::Scenario,
    spec: &ControlSpec,
    cl: &ClosedLoop,
    dir: &std::path::Path,
) -> anyhow::Result<Vec<PathBuf>> {
    let quantity = match (spec.measure, spec.calibration.is_some()) {
        (Measure::Resistance, true) => "stroke",
        (m, _) => m.name(),
    };
    let tracking = tracking_chart(spec, cl, quantity);
    let command = command_chart(spec, cl);
    let temp = temperature_chart(sc, spec, cl);
    Ok(write_panels(
        &format!(
            "{}: closed loop ({} on {})",
            sc.name,
            spec.kind.kind(),
            quantity
        ),
        &[tracking, command, temp],
        1,
        &dir.join("control"),
    )?)
}

/// The set-point against the response, true and (with a calibration, noise or quantisation)
/// measured, in the measure's display unit.
fn tracking_chart(spec: &ControlSpec, cl: &ClosedLoop, quantity: &str) -> Chart {
    let (offset, scale, unit) = spec.display();
    let f = |v: f64| (v - offset) * scale;
    let recs = &cl.records;
    let mut tracking = Chart::new(
        "set-point and response",
        "time (s)",
        format!("{quantity} ({unit})"),
    )
    .series(
        "set-point",
        recs.iter().map(|r| (r.time, f(r.setpoint))),
        Style::Dashed,
    )
    .series(
        if spec.calibration.is_some() {
            "true stroke"
        } else {
            "response"
        },
        recs.iter().map(|r| (r.time, f(r.truth))),
        Style::Line,
    );
    if spec.calibration.is_some() || spec.noise.is_some() || spec.quantisation > 0.0 {
        tracking = tracking.series(
            if spec.calibration.is_some() {
                "estimated from R"
            } else {
                "measured"
            },
            recs.iter().map(|r| (r.time, f(r.measured))),
            Style::Dashed,
        );
    }
    tracking
}

/// The loop's command in its output's unit.
fn command_chart(spec: &ControlSpec, cl: &ClosedLoop) -> Chart {
    let recs = &cl.records;
    let (cname, cunit) = match spec.output {
        Output::Current => ("current", "A"),
        Output::Voltage => ("voltage", "V"),
        Output::Duty { .. } => ("duty", "–"),
    };
    Chart::new(
        if spec.antagonistic {
            "command (< 0 heats the antagonist)"
        } else {
            "command"
        },
        "time (s)",
        format!("{cname} ({cunit})"),
    )
    .series(
        "command",
        recs.iter().map(|r| (r.time, r.command)),
        Style::Line,
    )
}

/// The actuator's (and the antagonist's) temperature against the cut-off, °C.
fn temperature_chart(
    sc: &smasim::scenario::Scenario,
    spec: &ControlSpec,
    cl: &ClosedLoop,
) -> Chart {
    let samples = &cl.outcome.samples;
    let mut temp = Chart::new("temperature", "time (s)", "temperature (°C)").series(
        "actuator",
        samples
            .iter()
            .map(|s| (s.time, s.temperature - ZERO_CELSIUS)),
        Style::Line,
    );
    if sc.antagonist.is_some() {
        temp = temp.series(
            "antagonist",
            samples.iter().map(|s| {
                (
                    s.time,
                    s.antagonist.map_or(f64::NAN, |a| a.0 - ZERO_CELSIUS),
                )
            }),
            Style::Dashed,
        );
    }
    temp = temp.series(
        "cut-off",
        [0.0, sc.simulation.duration].map(|t| (t, spec.max_temperature - ZERO_CELSIUS)),
        Style::Dashed,
    );
    temp
}
