//! The cycle rate of a pulse-driven actuator (PHYSICS §5.6): the highest frequency at
//! which a train of the configured heating pulse still makes every cycle reach [`REACH_FRACTION`] of
//! the full stroke and return to within [`RETURN_FRACTION`] of it of the start length.
//!
//! # What is kept and what is varied
//! The pulse is kept: its amplitude (current, voltage or power, through the configured supply) and
//! its on-time (`[drive] width` of a pulse, `[drive] duty × [drive] period` of a PWM). Only the off-time
//! shrinks as the frequency rises, f = 1/(t_on + t_off). Heating is set by the pulse; what limits the
//! rate is cooling, and keeping the duty instead would shorten the heating too and mix both limits.
//!
//! # The full stroke
//! The stroke of one pulse from the relaxed start (ambient, on the cooling branch, in the static
//! balance): the first cycle of a train slow enough to relax fully. It is simulated once, with
//! [`REFERENCE_TIME_CONSTANTS`] thermal time constants 1/a = ρ c_p V/(h A) (`check`'s, at a 90 °C
//! surface) after the pulse, which also gives the time t_r the stroke takes to fall back under 10 % of
//! its peak (the run's fall time). No train can be faster than 1/(t_on + t_r): its first cycle would
//! not have returned when the second pulse starts.
//!
//! # The search
//! A trial at f simulates a train of the pulse, cycle by cycle through [`Simulation`], from the
//! relaxed start: at least [`MIN_CYCLES`], until the peak and end strokes change by less than
//! [`PERIODIC_TOLERANCE`] of the full stroke, and the temperature at a cycle's end by less than
//! [`PERIODIC_TEMPERATURE`], from one cycle to the next (the periodic cycle), at most
//! [`MAX_CYCLES`]; it passes when every cycle's peak reaches 90 % and every cycle's end stroke is back
//! under 10 % of the full stroke. The wire keeps more heat from cycle to cycle at higher f, so the
//! criterion is monotone: the bracket [1/(t_on + 2ᵏ·2 t_r), 1/(t_on + t_r)] (the lower end verified,
//! k ≤ 3) is bisected geometrically until its ends are within [`FREQUENCY_TOLERANCE`]; the answer is
//! the highest frequency verified to pass. Work is bounded by [`MAX_SIMULATIONS`],
//! [`MAX_SIMULATED_TIME`] and [`MAX_SEARCH_STEPS`].

use crate::check::thermal_constants;
use crate::error::{Error, Invalid, Result};
use crate::model::drive::{Drive, Source};
use crate::model::load::Load;
use crate::scenario::Scenario;
use crate::sim::{simulate, Simulation};
use crate::units::fmt_num;

/// Every cycle's peak stroke must reach this fraction of the full stroke, –.
pub const REACH_FRACTION: f64 = 0.9;
/// Every cycle's end stroke (from the start length) must be back under this fraction of it, –.
pub const RETURN_FRACTION: f64 = 0.1;
/// Cycles a trial simulates at least.
pub const MIN_CYCLES: u32 = 5;
/// Cycles a trial simulates at most (the answer says when the train was not yet periodic).
pub const MAX_CYCLES: u32 = 30;
/// A train is periodic when its peak and end strokes change by less than this fraction of the full
/// stroke from one cycle to the next, –, and its temperature at the end of a cycle by less than
/// [`PERIODIC_TEMPERATURE`].
pub const PERIODIC_TOLERANCE: f64 = 0.0025;
/// The end-of-cycle temperature change of a periodic train, K.
pub const PERIODIC_TEMPERATURE: f64 = 0.1;
/// The search stops when the failing frequency is within this fraction above the passing one, –.
pub const FREQUENCY_TOLERANCE: f64 = 0.005;
/// Thermal time constants the reference pulse is followed for (e⁻²⁰ ≈ 2e-9 of its heat left).
pub const REFERENCE_TIME_CONSTANTS: f64 = 20.0;
/// Most simulations of one search (the reference, the lower end, the bisection).
pub const MAX_SIMULATIONS: u32 = 24;
/// Most simulated time of one search, s.
pub const MAX_SIMULATED_TIME: f64 = 1.0e5;
/// Most integrator steps (accepted and rejected) of one search.
pub const MAX_SEARCH_STEPS: u64 = 4_000_000;
/// Least share of the martensite the reference pulse must transform for there to be a stroke, –.
pub const MIN_TRANSFORMED: f64 = 0.05;
/// Share of the martensite below which a pulse is said not to contract the wire fully, –.
pub const FULL_TRANSFORMATION: f64 = 0.9;
/// A full stroke under this fraction of the actuator's length gets a warning, –.
pub const SMALL_STROKE: f64 = 0.005;
/// Times the lower end of the bracket is moved down (its off-time doubled) before the search gives up.
const LOWER_END_ATTEMPTS: u32 = 4;

/// The answer, SI (temperatures in °C where the name says so).
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CycleRate {
    /// What the search keeps and varies.
    pub rule: &'static str,
    /// The highest frequency verified to pass, Hz.
    pub max_frequency_Hz: f64,
    /// Its period, off-time and duty (the on-time is the pulse's), s, s, –.
    pub period_s: f64,
    pub off_time_s: f64,
    pub duty: f64,
    /// The lowest frequency known to fail (the upper end of the final bracket), Hz.
    pub failing_frequency_Hz: f64,
    /// What fails there: "return", "reach", or "first cycle" (the single-cycle bound, not simulated).
    pub limited_by: &'static str,
    /// 1/(t_on + t_r): the bound set by one pulse's return from the relaxed start, Hz.
    pub single_cycle_frequency_Hz: f64,
    /// The pulse: its amplitude (in `pulse_unit`) and on-time, s.
    pub pulse_amplitude: f64,
    pub pulse_unit: &'static str,
    pub on_time_s: f64,
    /// The configured train's own frequency (a PWM drive), Hz.
    pub configured_frequency_Hz: Option<f64>,
    /// The reference: one pulse's peak stroke from the relaxed start, m.
    pub full_stroke_m: f64,
    /// Its return time t_r (from the end of the pulse until the stroke is under 10 % of it), s.
    pub return_time_s: f64,
    /// 1/a at a 90 °C surface (`check`'s time constant), s.
    pub time_constant_s: f64,
    /// Martensite fraction at the start and at the end of the reference pulse, –.
    pub start_martensite_fraction: f64,
    pub pulse_martensite_fraction: f64,
    pub reference_peak_temperature_C: f64,
    /// At the answer: the least peak stroke of any cycle and the largest end stroke, m.
    pub stroke_at_max_m: f64,
    pub return_at_max_m: f64,
    pub peak_temperature_at_max_C: f64,
    /// Cycles simulated at the answer, and whether the last ones were periodic.
    pub cycles_at_max: u32,
    pub periodic_at_max: bool,
    /// The search's work.
    pub simulations: u32,
    pub simulated_time_s: f64,
    pub steps: u64,
    pub warnings: Vec<String>,
}

/// What the search keeps from the configured drive.
#[derive(Debug, Clone, Copy)]
struct Pulse {
    amplitude: f64,
    on_time: f64,
    configured_frequency: Option<f64>,
}

/// The drive kind as the configuration names it.
fn kind_name(sc: &Scenario) -> &'static str {
    if matches!(sc.supply.source, Source::Temperature) {
        return "temperature";
    }
    match sc.drive {
        Drive::Off => "off",
        Drive::Constant { .. } => "constant",
        Drive::Pulse { .. } => "pulse",
        Drive::Pwm { .. } => "pwm",
        Drive::Table { .. } => "table (or csv)",
    }
}

/// The heating pulse of a pulse or PWM drive, or an input error saying why there is none.
fn pulse_of(sc: &Scenario) -> Result<Pulse> {
    let refuse = |part: &'static str, field: &'static str, why: String| {
        Err(Invalid::message(
            part,
            field,
            None,
            f64::NAN,
            format!("--max-frequency: {why}"),
        )
        .into())
    };
    let kind = kind_name(sc);
    if matches!(sc.supply.source, Source::Temperature) {
        return refuse(
            "drive",
            "kind",
            "\"temperature\" prescribes the fibre temperature (an oven or a bath), so no cooling \
             limits the rate; the cycle rate needs a heating pulse: a drive of kind \"pulse\" or \"pwm\""
                .into(),
        );
    }
    let pulse = match sc.drive {
        Drive::Pulse { current, width, .. } => Pulse {
            amplitude: current,
            on_time: width,
            configured_frequency: None,
        },
        Drive::Pwm {
            current,
            period,
            duty,
            ..
        } => {
            if duty >= 1.0 {
                return refuse("drive", "duty", format!(
                    "100 % is a constant current, not a pulse train; give the duty the pulse should have (its on-time is duty × {} s)",
                    fmt_num(period)
                ));
            }
            Pulse {
                amplitude: current,
                on_time: duty * period,
                configured_frequency: Some(1.0 / period),
            }
        }
        _ => {
            return refuse("drive", "kind", format!(
                "the cycle rate needs a heating pulse to repeat: a drive of kind \"pulse\" or \"pwm\", found \"{kind}\""
            ))
        }
    };
    if pulse.amplitude == 0.0 {
        return refuse(
            "drive",
            "current",
            format!("the {kind} drive's amplitude is zero: there is no heating pulse to repeat"),
        );
    }
    if matches!(sc.load, Load::Blocked) {
        return refuse(
            "load",
            "kind",
            "a blocked output (kind \"blocked\") has no stroke to reach or return".into(),
        );
    }
    if sc
        .antagonist
        .as_ref()
        .is_some_and(|a| !matches!(a.drive, Drive::Off))
    {
        return refuse(
            "antagonist_drive",
            "kind",
            "the antagonist has its own drive; the cycle rate repeats the actuator's pulse against a cold antagonist (a drive of kind \"off\")".into(),
        );
    }
    Ok(pulse)
}

/// Work done so far, against the search's budgets.
#[derive(Debug, Default)]
struct Work {
    simulations: u32,
    simulated_time: f64,
    steps: u64,
}

impl Work {
    /// Refuses another simulation beyond [`MAX_SIMULATIONS`] or the step budget.
    fn next(&mut self) -> Result<()> {
        if self.simulations >= MAX_SIMULATIONS {
            return Err(Error::Run(format!(
                "the cycle-rate search used its {MAX_SIMULATIONS} simulations without an answer"
            )));
        }
        if self.steps >= MAX_SEARCH_STEPS {
            return Err(Error::Run(format!(
                "the cycle-rate search spent its budget of {MAX_SEARCH_STEPS} integrator steps after {} simulations",
                self.simulations
            )));
        }
        self.simulations += 1;
        Ok(())
    }

    /// The step budget of the next run: the scenario's own, or what is left of the search's.
    fn max_steps(&self, sc: &Scenario) -> u64 {
        sc.simulation
            .max_steps
            .min(MAX_SEARCH_STEPS.saturating_sub(self.steps).max(1))
    }
}

/// One cycle of a trial: its peak stroke and its stroke at the end (when the next pulse starts), m,
/// and the temperature there, K.
#[derive(Debug, Clone, Copy)]
struct Cycle {
    peak: f64,
    end: f64,
    end_temperature: f64,
}

/// What a train at one frequency did.
#[derive(Debug, Clone)]
struct Trial {
    frequency: f64,
    pass: bool,
    /// On a failure: "reach" or "return".
    failure: Option<&'static str>,
    cycles: Vec<Cycle>,
    periodic: bool,
    peak_temperature_c: f64,
}

impl Trial {
    fn least_peak(&self) -> f64 {
        self.cycles
            .iter()
            .map(|c| c.peak)
            .fold(f64::INFINITY, f64::min)
    }

    fn largest_end(&self) -> f64 {
        self.cycles
            .iter()
            .map(|c| c.end)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// A run error of the search, saying where it happened (input errors pass unchanged).
fn during(e: Error, what: &str, capped: Option<u64>) -> Error {
    let context = |m: String| {
        match capped {
        Some(n) => format!("{what}: {m} (the run was limited to the {n} steps left of the cycle-rate search's {MAX_SEARCH_STEPS})"),
        None => format!("{what}: {m}"),
    }
    };
    match e {
        Error::Run(m) => Error::Run(context(m)),
        Error::Stopped { limit, message } => Error::Stopped {
            limit,
            message: context(message),
        },
        other => other,
    }
}

/// Simulates a train of the pulse at frequency `f` (Hz) from the relaxed start, cycle by cycle, until
/// it fails, is periodic after [`MIN_CYCLES`], or reaches [`MAX_CYCLES`]; strokes against the full
/// stroke `full` (m).
fn trial(sc: &Scenario, pulse: Pulse, f: f64, full: f64, work: &mut Work) -> Result<Trial> {
    work.next()?;
    let period = 1.0 / f;
    let duty = pulse.on_time / period;
    let mut s = sc.clone();
    s.drive = Drive::Pwm {
        current: pulse.amplitude,
        period,
        duty,
        count: Some(MAX_CYCLES),
        start: 0.0,
    };
    s.simulation.duration = MAX_CYCLES as f64 * period;
    s.simulation.output_interval = period / 100.0;
    let steps = work.max_steps(sc);
    s.simulation.max_steps = steps;
    let capped = (steps < sc.simulation.max_steps).then_some(steps);
    let what = format!("the cycle-rate trial at {f:.6} Hz");
    let mut run = Simulation::new(&s).map_err(|e| during(e, &what, capped))?;
    let mut cycles: Vec<Cycle> = Vec::new();
    let (mut failure, mut periodic) = (None, false);
    let mut seen = 0;
    for k in 0..MAX_CYCLES {
        // the drive's own breakpoints, computed as `Drive::breakpoints` does
        let t0 = k as f64 * period;
        let (t_off, t1) = (t0 + duty * period, (k + 1) as f64 * period);
        if work.simulated_time + t1 > MAX_SIMULATED_TIME {
            return Err(Error::Run(format!(
                "the cycle-rate search would simulate more than {MAX_SIMULATED_TIME:.0} s (at {f:.6} Hz, cycle {} of a {period:.4} s period, after {} simulations): the cycle is too slow to search",
                k + 1,
                work.simulations
            )));
        }
        let err = |e| during(e, &what, capped);
        let c = run_cycle(&mut run, t0, t_off, t1, &mut seen, &err)?;
        let (peak, end) = (c.peak, c.end);
        cycles.push(c);
        if peak < REACH_FRACTION * full {
            failure = Some("reach");
            break;
        }
        if end > RETURN_FRACTION * full {
            failure = Some("return");
            break;
        }
        if settled(&cycles, full) {
            periodic = true;
            break;
        }
    }
    let reached = run.time();
    let out = run.finish().map_err(|e| during(e, &what, capped))?;
    work.simulated_time += reached;
    work.steps += out.stats.steps + out.stats.rejected;
    Ok(Trial {
        frequency: f,
        pass: failure.is_none(),
        failure,
        cycles,
        periodic,
        peak_temperature_c: out.summary.peak_temperature_C,
    })
}

/// One cycle of a train, advanced through its pulse (ending at `t_off`) and its cooling (ending at
/// `t1`): its peak (the end of the pulse, or a later trace row: a mass on the output overshoots),
/// its end stroke and temperature. `seen` counts the trace rows already looked at.
fn run_cycle(
    run: &mut Simulation,
    t0: f64,
    t_off: f64,
    t1: f64,
    seen: &mut usize,
    err: &dyn Fn(Error) -> Error,
) -> Result<Cycle> {
    run.advance_to(t_off).map_err(err)?;
    let at_off = run.sample().map_err(err)?.stroke;
    run.advance_to(t1).map_err(err)?;
    let at_end = run.sample().map_err(err)?;
    let rows = &run.samples()[*seen..];
    *seen += rows.len();
    let peak = rows
        .iter()
        .filter(|r| r.time >= t0)
        .map(|r| r.stroke)
        .fold(at_off, f64::max);
    Ok(Cycle {
        peak,
        end: at_end.stroke,
        end_temperature: at_end.temperature,
    })
}

/// Whether a train has settled to its periodic cycle: at least [`MIN_CYCLES`], and the last two
/// cycles' peak and end strokes within [`PERIODIC_TOLERANCE`] of the full stroke `full` and their
/// end temperatures within [`PERIODIC_TEMPERATURE`].
fn settled(cycles: &[Cycle], full: f64) -> bool {
    let tol = PERIODIC_TOLERANCE * full;
    match cycles {
        [.., a, b] => {
            cycles.len() >= MIN_CYCLES as usize
                && (b.peak - a.peak).abs() <= tol
                && (b.end - a.end).abs() <= tol
                && (b.end_temperature - a.end_temperature).abs() <= PERIODIC_TEMPERATURE
        }
        _ => false,
    }
}

/// The highest frequency at which a train of the scenario's heating pulse (its amplitude and on-time
/// kept, the off-time shortened) makes every cycle reach [`REACH_FRACTION`] of the full stroke and
/// return within [`RETURN_FRACTION`] of it, found by bisection on simulated trains (PHYSICS §5.6).
/// Input errors: not a pulse or PWM drive, a blocked output, a driven antagonist. Run errors: no
/// stroke, no return after one pulse, a budget spent, a failed run.
pub fn max_frequency(sc: &Scenario) -> Result<CycleRate> {
    sc.validate()?;
    let pulse = pulse_of(sc)?;
    let t_on = pulse.on_time;
    let a = thermal_constants(sc, &sc.actuator).1;
    let tau = 1.0 / a;
    let mut work = Work::default();
    let mut warnings = Vec::new();

    // 1. the reference: one pulse from the relaxed start, followed for 20 time constants
    let reference = reference(sc, pulse, tau, &mut work, &mut warnings)?;
    let Reference { full, t_return, .. } = reference;
    let single = 1.0 / (t_on + t_return);

    // 2. the lower end: a slower train must pass; the first cycle's bound is the upper end
    let (mut pass, mut fail_f, mut limited_by) =
        lower_end(sc, pulse, &reference, single, &mut work)?;

    // 3. geometric bisection between the passing and the failing frequency
    while fail_f / pass.frequency - 1.0 > FREQUENCY_TOLERANCE {
        if work.simulations >= MAX_SIMULATIONS {
            warnings.push(format!(
                "the search stopped at its {MAX_SIMULATIONS} simulations with the limit between {:.4} Hz (passes) and {fail_f:.4} Hz (fails)",
                pass.frequency
            ));
            break;
        }
        let f = (pass.frequency * fail_f).sqrt();
        let t = trial(sc, pulse, f, full, &mut work)?;
        if t.pass {
            pass = t;
        } else {
            fail_f = f;
            limited_by = t.failure.unwrap_or("return");
        }
    }
    if !pass.periodic {
        warnings.push(format!(
            "at {:.4} Hz the train had not settled to a periodic cycle after {MAX_CYCLES} cycles (strokes still changing by more than {:.2} % of the full stroke a cycle); later cycles may return less",
            pass.frequency,
            PERIODIC_TOLERANCE * 100.0
        ));
    }
    let f = pass.frequency;
    Ok(CycleRate {
        rule: "pulse kept (amplitude and on-time), off-time shortened",
        max_frequency_Hz: f,
        period_s: 1.0 / f,
        off_time_s: 1.0 / f - t_on,
        duty: t_on * f,
        failing_frequency_Hz: fail_f,
        limited_by,
        single_cycle_frequency_Hz: single,
        pulse_amplitude: pulse.amplitude,
        pulse_unit: unit(sc),
        on_time_s: t_on,
        configured_frequency_Hz: pulse.configured_frequency,
        full_stroke_m: full,
        return_time_s: t_return,
        time_constant_s: tau,
        start_martensite_fraction: reference.xi0,
        pulse_martensite_fraction: reference.xi_min,
        reference_peak_temperature_C: reference.peak_temperature_c,
        stroke_at_max_m: pass.least_peak(),
        return_at_max_m: pass.largest_end(),
        peak_temperature_at_max_C: pass.peak_temperature_c,
        cycles_at_max: pass.cycles.len() as u32,
        periodic_at_max: pass.periodic,
        simulations: work.simulations,
        simulated_time_s: work.simulated_time,
        steps: work.steps,
        warnings,
    })
}

/// A passing train at the lower end of the bracket, its off-time twice the reference's return
/// and doubled until it passes ([`LOWER_END_ATTEMPTS`] tries), with the lowest frequency known to
/// fail (the single-cycle bound `single` where none did) and what failed there.
fn lower_end(
    sc: &Scenario,
    pulse: Pulse,
    reference: &Reference,
    single: f64,
    work: &mut Work,
) -> Result<(Trial, f64, &'static str)> {
    let (t_on, t_return) = (pulse.on_time, reference.t_return);
    let mut fail_f = single;
    let mut limited_by = "first cycle";
    let mut t_off = 2.0 * t_return.max(1e-3 * t_on);
    for _ in 0..LOWER_END_ATTEMPTS {
        let t = trial(sc, pulse, 1.0 / (t_on + t_off), reference.full, work)?;
        if t.pass {
            return Ok((t, fail_f, limited_by));
        }
        fail_f = t.frequency;
        limited_by = t.failure.unwrap_or("return");
        t_off *= 2.0;
    }
    Err(Error::Run(format!(
        "a train of {} fails even with {:.4} s off ({:.1} times the single pulse's {t_return:.4} s return): the heat the wire keeps from cycle to cycle stops it returning at any rate the search tried",
        reference.pulse_text,
        t_off / 2.0,
        t_off / 2.0 / t_return.max(1e-300)
    )))
}

/// What the reference pulse did from the relaxed start.
struct Reference {
    /// Its peak stroke, the full stroke, m.
    full: f64,
    /// Its return time t_r (from the end of the pulse until the stroke is under 10 % of it), s.
    t_return: f64,
    /// The martensite fraction at the start and at the end of the pulse, –.
    xi0: f64,
    xi_min: f64,
    peak_temperature_c: f64,
    /// "the pulse (… for … s)", for the messages.
    pulse_text: String,
}

/// The reference pulse's full stroke and return ([`reference_run`]); refused where it gives no
/// stroke or does not return, warned where it transforms only part of the martensite or strokes
/// little.
fn reference(
    sc: &Scenario,
    pulse: Pulse,
    tau: f64,
    work: &mut Work,
    warnings: &mut Vec<String>,
) -> Result<Reference> {
    let t_on = pulse.on_time;
    let (reference, horizon) = reference_run(sc, pulse, tau, work)?;
    let sm = &reference.summary;
    let full = sm.max_stroke_m;
    let xi0 = reference
        .samples
        .first()
        .map_or(1.0, |s| s.martensite_fraction);
    let xi_min = sm.min_martensite_fraction;
    let transformed = if xi0 > 0.0 { (xi0 - xi_min) / xi0 } else { 0.0 };
    let pulse_text = format!(
        "the pulse ({} for {} s)",
        amplitude_text(sc, pulse),
        fmt_num(t_on)
    );
    if full.is_nan() || full <= 0.0 || transformed < MIN_TRANSFORMED {
        return Err(Error::Run(format!(
            "{pulse_text} transforms {:.1} % of the martensite (ξ {xi0:.3} → {xi_min:.3}, peak {:.1} °C) and contracts the actuator by {:.3e} m from the relaxed start: there is no stroke to cycle; raise the current or lengthen the pulse",
            transformed * 100.0,
            sm.peak_temperature_C,
            full.max(0.0)
        )));
    }
    if transformed < FULL_TRANSFORMATION {
        warnings.push(format!(
            "{pulse_text} transforms only {:.0} % of the martensite (ξ {xi0:.3} → {xi_min:.3}): the full stroke here is that pulse's, {:.3} mm, not the wire's; a longer or stronger pulse contracts it further",
            transformed * 100.0,
            full * 1e3
        ));
    }
    let length = reference.samples.first().map_or(f64::NAN, |s| s.length);
    if full < SMALL_STROKE * length {
        warnings.push(format!(
            "the full stroke, {:.4} mm, is only {:.3} % of the actuator's {:.1} mm: the load barely stretches the cold wire (wires work at 3–5 %)",
            full * 1e3,
            full / length * 100.0,
            length * 1e3
        ));
    }
    let Some(t_return) = sm.fall_time_s else {
        let last = reference.samples.last().map_or(f64::NAN, |s| s.stroke);
        return Err(Error::Run(format!(
            "after {pulse_text} the stroke does not return under {:.0} % of its {:.3} mm peak within {REFERENCE_TIME_CONSTANTS} time constants ({:.3} s): it is still {:.3} mm ({:.0} %), so no train of this pulse returns",
            RETURN_FRACTION * 100.0,
            full * 1e3,
            horizon - t_on,
            last * 1e3,
            last / full * 100.0
        )));
    };
    Ok(Reference {
        full,
        t_return: t_return.max(0.0),
        xi0,
        xi_min,
        peak_temperature_c: sm.peak_temperature_C,
        pulse_text,
    })
}

/// The reference run: one pulse from the relaxed start, followed for
/// [`REFERENCE_TIME_CONSTANTS`] time constants τ; its outcome and duration, s.
fn reference_run(
    sc: &Scenario,
    pulse: Pulse,
    tau: f64,
    work: &mut Work,
) -> Result<(crate::sim::Outcome, f64)> {
    let t_on = pulse.on_time;
    let horizon = t_on + REFERENCE_TIME_CONSTANTS * tau;
    if !(horizon.is_finite() && horizon <= MAX_SIMULATED_TIME / 10.0) {
        return Err(Error::Run(format!(
            "the reference pulse would need {horizon:.4e} s of simulation ({t_on:.4} s on, then {REFERENCE_TIME_CONSTANTS} time constants of {tau:.4} s): more than the cycle-rate search's {:.0} s allows for it",
            MAX_SIMULATED_TIME / 10.0
        )));
    }
    work.next()?;
    let mut r = sc.clone();
    r.drive = Drive::Pulse {
        current: pulse.amplitude,
        width: t_on,
        start: 0.0,
    };
    r.simulation.duration = horizon;
    r.simulation.output_interval = horizon / 2000.0;
    r.simulation.max_steps = work.max_steps(sc);
    let reference = simulate(&r).map_err(|e| during(e, "the cycle-rate reference pulse", None))?;
    work.simulated_time += horizon;
    work.steps += reference.stats.steps + reference.stats.rejected;
    Ok((reference, horizon))
}

/// The unit of the drive's waveform under its supply: A, V or W.
fn unit(sc: &Scenario) -> &'static str {
    match sc.supply.source {
        Source::Current => "A",
        Source::Voltage { .. } => "V",
        Source::Power => "W",
        Source::Temperature => "K",
    }
}

/// "400 mA"-style text of the pulse's amplitude.
fn amplitude_text(sc: &Scenario, p: Pulse) -> String {
    let (v, u) = (p.amplitude, unit(sc));
    if v.abs() < 1.0 {
        format!("{} m{u}", fmt_num(v * 1e3))
    } else {
        format!("{} {u}", fmt_num(v))
    }
}
