//! One run from t = 0 to the duration: segment by segment between the drive's breakpoints, with the
//! step size chosen afresh after each discontinuity, the trace written from the continuous extension
//! and the summary probed on every accepted step (its start, midpoint and end), so that neither depends
//! on the output interval.

use super::dopri::{integrate, DenseStep, Stats, Tolerances};
use super::state::{frac, strain, temp, ENERGY_IN, HEAT_LOST, LENGTH, UNITS, VELOCITY};
use super::summary::{self, Probe};
use super::{Sample, System, N};
use crate::error::{Error, Invalid, Result, Setting};
use crate::model::constitutive::StressStrainLaw;
use crate::model::drive::{Drive, Source, Supply};
use crate::model::thermal::ZERO_CELSIUS;
use crate::scenario::{Ends, Scenario};

/// Result of a simulation: the trace, its summary and the integrator's work.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub samples: Vec<Sample>,
    pub summary: summary::Summary,
    pub stats: Stats,
}

/// Absolute tolerance of the transformation strain ε_t, –: ε_t ≈ H ξ with H ≈ 5 %, so 5 % of the
/// fraction's (atol_T / 100 K).
pub(crate) fn strain_atol(s: &crate::scenario::SimulationSettings) -> f64 {
    0.05 * (s.atol_temperature / 100.0)
}

/// Tolerances for the state vector from the simulation settings.
fn tolerances(sc: &Scenario, energy_scale: f64) -> Tolerances<N> {
    let s = &sc.simulation;
    let at = s.atol_temperature;
    let ax = at / 100.0;
    // length to 1e-12 m and velocity to 1e-9 m/s at least (the relative part dominates)
    let mut atol = [0.0; N];
    let mut integral = [false; N];
    let integrated = sc.simulation.sublayers.carries_transformation_strain();
    for k in 0..UNITS {
        atol[temp(k)] = at;
        atol[frac(k)] = ax;
        // a frozen ε_t (the sublayer laws) is left out of the error norm
        atol[strain(k)] = if integrated {
            strain_atol(s)
        } else {
            f64::INFINITY
        };
    }
    for i in [ENERGY_IN, HEAT_LOST] {
        atol[i] = energy_scale * ax;
        integral[i] = true;
    }
    atol[LENGTH] = 1e-12;
    atol[VELOCITY] = 1e-9;
    Tolerances {
        rtol: s.rtol,
        atol,
        max_step: s.max_step,
        fixed_step: None,
        max_steps: s.max_steps,
        integral,
    }
}

/// Simulates a scenario with its own settings.
pub fn simulate(sc: &Scenario) -> Result<Outcome> {
    simulate_with(sc, None)
}

/// The run-stopping error of a fibre of unit k above [`Setting::MAX_TEMPERATURE`].
fn overheated(sys: &mut System, t: f64, y: &[f64; N], k: usize, limit: f64) -> Error {
    let temp = y[temp(k)];
    let r = sys.terminal_resistance_at(k, y).unwrap_or(f64::NAN);
    let i = sys.terminal_current(k, t, r);
    let u = &sys.units[k];
    let (paths, per_path) = (u.spec.paths, u.spec.fibers_per_path());
    let limit_setting = Setting::MAX_TEMPERATURE;
    let message = format!(
        "the {} fibres reach {:.0} °C at t = {t:.6} s, the limit {limit_setting} = {:.0} °C: {:.4} A per fibre ({:.4} A at the terminals, wired as {} parallel path{} of {} fibre{} in series); lower the current or raise the limit",
        if k == 0 { "actuator's" } else { "antagonist's" },
        temp - ZERO_CELSIUS,
        limit - ZERO_CELSIUS,
        i / paths as f64,
        i,
        paths,
        if paths == 1 { "" } else { "s" },
        per_path,
        if per_path == 1.0 { "" } else { "s" },
    );
    Error::Stopped {
        limit: limit_setting,
        message,
    }
}

/// Simulates a scenario; `fixed_step` forces constant steps (no error control) for convergence studies.
pub fn simulate_with(sc: &Scenario, fixed_step: Option<f64>) -> Result<Outcome> {
    if matches!(sc.simulation.ends, Ends::Clamped { .. }) && fixed_step.is_none() {
        return super::axial::simulate(sc);
    }
    let mut run = Simulation::new(sc)?;
    run.tol.fixed_step = fixed_step;
    run.advance_to(sc.simulation.duration)?;
    run.finish()
}

/// A simulation advanced step by step: create it from a scenario, advance it to a time, read the
/// present sample, change the input (a controller's tick), continue; `finish` gives the same
/// outcome as `simulate` would for the inputs it was given. Every instant it is advanced to is a
/// breakpoint: the step size is chosen afresh there, so an input changed at a tick takes effect
/// exactly at the tick.
#[derive(Debug, Clone)]
pub struct Simulation {
    sys: System,
    tol: Tolerances<N>,
    duration: f64,
    output_interval: f64,
    rows: usize,
    next_row: usize,
    t: f64,
    y: [f64; N],
    y0: [f64; N],
    l0: f64,
    /// Drive breakpoints after `t` and the duration, latest first (the next one is popped).
    breakpoints: Vec<f64>,
    samples: Vec<Sample>,
    probe: Probe,
    stats: Stats,
    /// Terminal resistances at `t` (for the power at a segment's start), Ω.
    resistances: [f64; 2],
    started: Clock,
    /// Why a step failed: the run then refuses to go on (its state is the failed step's).
    failed: Option<String>,
}

/// The largest magnitudes [`Simulation::set_current`] takes: a configuration's bounds of
/// `[drive] current`, `[drive] voltage` and `[drive] power`.
const MAX_SET_CURRENT: f64 = 1e4;
const MAX_SET_VOLTAGE: f64 = 1e5;
const MAX_SET_POWER: f64 = 1e6;

impl Simulation {
    /// Validates the scenario (`Scenario::validate`), builds the system and solves the initial state
    /// (the first trace row is written when the run first moves, with the input set by then).
    pub fn new(sc: &Scenario) -> Result<Self> {
        let started = Clock::now();
        // the physical checks hold for a scenario built in code as for one from a file
        sc.validate()?;
        if matches!(sc.simulation.ends, Ends::Clamped { .. }) {
            return Err(Invalid::message(
                "actuator",
                "ends",
                None,
                f64::NAN,
                "\"clamped\" runs as a whole simulation only (`simulate`, a sweep): a run stepped by a controller, a cycle-rate search or a design's speed needs ends = \"insulated\"",
            )
            .into());
        }
        let mut sys = System::new(sc)?;
        let y0 = sys.initial_state()?;
        let duration = sc.simulation.duration;
        let dt_out = sc.simulation.output_interval;
        // energy scale: heat capacity of all fibres times one kelvin
        let energy_scale: f64 = sys
            .units
            .iter()
            .map(|u| u.fibers * u.segment_mass * sys.material.specific_heat)
            .sum();
        let tol = tolerances(sc, energy_scale);
        let rows = super::trace_rows(&sc.simulation)?;
        let l0 = sys.equilibrium(y0[frac(0)], y0[frac(1)])?.length;
        let probe = Probe::new(sc, &sys, duration);
        let mut run = Simulation {
            tol,
            duration,
            output_interval: dt_out,
            rows,
            next_row: 1,
            t: 0.0,
            y: y0,
            y0,
            l0,
            breakpoints: Vec::new(),
            samples: Vec::with_capacity(rows + 2),
            probe,
            stats: Stats::default(),
            resistances: [0.0; 2],
            started,
            sys,
            failed: None,
        };
        run.update_breakpoints();
        Ok(run)
    }

    /// The first trace row, written when the run first moves, with the input then in force.
    fn start(&mut self) -> Result<()> {
        self.sys.segment = (0.0, self.next_breakpoint());
        let (y0, l0) = (self.y0, self.l0);
        let (first, r) = self.sys.probe_point(0.0, &y0, l0)?;
        self.probe.point_without_step(&first);
        self.samples.push(first);
        self.resistances = r;
        Ok(())
    }

    /// The simulated time reached, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The end of the run (`[simulation] duration`), s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The trace rows written so far.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// The sample at the present instant, with the input that applies from now on.
    pub fn sample(&mut self) -> Result<Sample> {
        self.sys.segment = (self.t, self.next_breakpoint());
        let (t, y, l0) = (self.t, self.y, self.l0);
        self.sys.sample(t, &y, l0)
    }

    /// Replaces the drive of unit `k` (0 the actuator, 1 the antagonist) from now on; the drive is
    /// in absolute time, and only its part after the present instant matters.
    pub fn set_drive(&mut self, k: usize, drive: Drive) -> Result<()> {
        if k >= self.sys.units.len() {
            return Err(Error::Input(format!(
                "no unit {k}: the system has {} (0 the actuator, 1 an antagonist)",
                self.sys.units.len()
            )));
        }
        self.sys.units[k].drive = drive;
        self.update_breakpoints();
        Ok(())
    }

    /// Sets what unit `k`'s waveform prescribes (current, voltage behind a source resistance, power)
    /// and the supply's limits, from now on.
    pub fn set_supply(&mut self, k: usize, supply: Supply) -> Result<()> {
        if k >= self.sys.units.len() {
            return Err(Error::Input(format!("no unit {k}")));
        }
        self.sys.units[k].supply = supply;
        Ok(())
    }

    /// Holds a constant terminal current (A) on unit `k` from now on (or, with another source, a
    /// constant voltage or power), within what a configuration accepts: |I| ≤ 1e4 A, |V| ≤ 1e5 V,
    /// 0 ≤ P ≤ 1e6 W.
    pub fn set_current(&mut self, k: usize, current: f64) -> Result<()> {
        let source = self.sys.units.get(k).map(|u| u.supply.source);
        let (what, unit, max) = match source {
            Some(Source::Voltage { .. }) => ("voltage", "V", MAX_SET_VOLTAGE),
            Some(Source::Power) => ("power", "W", MAX_SET_POWER),
            _ => ("current", "A", MAX_SET_CURRENT),
        };
        if !(current.is_finite() && current.abs() <= max) {
            return Err(Error::Input(format!(
                "the {what} must be finite and of magnitude at most {max:e} {unit}, found {current}"
            )));
        }
        if matches!(source, Some(Source::Power)) && current < 0.0 {
            return Err(Error::Input(format!(
                "the power must be ≥ 0 W (the heat I²R into the wire), found {current} W"
            )));
        }
        self.set_drive(k, Drive::Constant { current })
    }

    /// The breakpoints of every unit's drive after now, and the duration.
    fn update_breakpoints(&mut self) {
        let mut bps: Vec<f64> = Vec::new();
        for u in &self.sys.units {
            bps.extend(u.drive.breakpoints(self.duration));
        }
        bps.retain(|&b| b > self.t);
        bps.push(self.duration);
        bps.sort_by(|a, b| b.total_cmp(a));
        bps.dedup();
        self.breakpoints = bps;
    }

    /// The next breakpoint after now (the duration at the latest).
    fn next_breakpoint(&self) -> f64 {
        self.breakpoints.last().copied().unwrap_or(self.duration)
    }

    /// Advances to `t_target` (at most the duration) through the drive's breakpoints; returns the
    /// time reached.
    /// An earlier time is refused (the run cannot go back), and so is every call after a step
    /// failed (the state is the failed step's).
    pub fn advance_to(&mut self, t_target: f64) -> Result<f64> {
        self.usable()?;
        if t_target.is_nan() {
            return Err(Error::Input("the time to advance to is NaN".into()));
        }
        if t_target < self.t {
            return Err(Error::Input(format!(
                "cannot advance to {t_target} s: the run is at {} s already, and it does not go back",
                self.t
            )));
        }
        let target = t_target.min(self.duration);
        let advanced = self.advance(target);
        if let Err(e) = &advanced {
            self.failed = Some(e.to_string());
        }
        advanced
    }

    fn advance(&mut self, target: f64) -> Result<f64> {
        if self.samples.is_empty() {
            self.start()?;
        }
        while self.t < target {
            let b = self.next_breakpoint().min(target);
            self.segment(b)?;
            if b >= self.next_breakpoint() && self.breakpoints.len() > 1 {
                self.breakpoints.pop();
            }
        }
        Ok(self.t)
    }

    /// Refuses to go on after a failed step.
    fn usable(&self) -> Result<()> {
        match &self.failed {
            Some(m) => Err(Error::Run(format!(
                "the run failed earlier and cannot go on or be summarised: {m}"
            ))),
            None => Ok(()),
        }
    }

    /// Integrates one segment from now to b, where the drive is smooth.
    fn segment(&mut self, b: f64) -> Result<()> {
        let t = self.t;
        let sys = &mut self.sys;
        sys.segment = (t, b);
        // the state at a segment's start is the previous segment's end: only the current differs
        let mut p_prev = sys.power_at(t, self.resistances);
        let (probe, resistances) = (&mut self.probe, &mut self.resistances);
        let mut trace = Trace {
            samples: &mut self.samples,
            next: &mut self.next_row,
            rows: self.rows,
            dt_out: self.output_interval,
            duration: self.duration,
            l0: self.l0,
        };
        let max_temperature = sys.scenario.simulation.max_temperature;
        let mut tol = self.tol;
        tol.max_step = tol.max_step.min(sys.ramp_step_limit(t, b));
        // after a discontinuity the step size is chosen afresh (h = 0), never inherited across it
        let (y_end, _) = integrate(
            sys,
            t,
            self.y,
            b,
            0.0,
            &tol,
            &mut self.stats,
            |sys, step| {
                // states at eight points inside the step: peaks of T and ξ, and the temperature limit
                for j in 1..=8 {
                    let tj = step.t0 + step.h * j as f64 / 8.0;
                    let yj = step.eval(tj);
                    probe.state(&yj);
                    for k in 0..sys.units.len() {
                        if yj[temp(k)] > max_temperature {
                            // the crossing itself, by bisection on the continuous extension
                            let (mut lo, mut hi) = (step.t0 + step.h * (j - 1) as f64 / 8.0, tj);
                            for _ in 0..60 {
                                let mid = 0.5 * (lo + hi);
                                if step.eval(mid)[temp(k)] > max_temperature {
                                    hi = mid;
                                } else {
                                    lo = mid;
                                }
                            }
                            return Err(overheated(sys, hi, &step.eval(hi), k, max_temperature));
                        }
                    }
                }
                let (p1, r1) = trace.step(sys, step, probe, p_prev)?;
                p_prev = p1;
                *resistances = r1;
                Ok(())
            },
        )?;
        self.t = b;
        self.y = y_end;
        Ok(())
    }

    /// Ends the run where it is (normally at the duration): the last row and the summary.
    pub fn finish(mut self) -> Result<Outcome> {
        self.usable()?;
        if self.samples.is_empty() {
            self.start()?;
        }
        if self
            .samples
            .last()
            .is_some_and(|s| s.time < self.t * (1.0 - 1e-12))
        {
            let (t, y, l0) = (self.t, self.y, self.l0);
            let s = self.sys.sample(t, &y, l0)?;
            self.samples.push(s);
        }
        let (y0, y, l0) = (self.y0, self.y, self.l0);
        let summary = self.probe.summarize(
            self.stats,
            self.started.elapsed(),
            &mut self.sys,
            &y0,
            &y,
            l0,
        )?;
        Ok(Outcome {
            samples: self.samples,
            summary,
            stats: self.stats,
        })
    }
}

impl System {
    /// A sample at (t, y) and the terminal resistance of every unit, Ω.
    fn probe_point(&mut self, t: f64, y: &[f64; N], l0: f64) -> Result<(Sample, [f64; 2])> {
        let s = self.sample(t, y, l0)?;
        let mut r = [s.resistance, 0.0];
        if self.has_antagonist() {
            r[1] = self.terminal_resistance_at(1, y)?;
        }
        Ok((s, r))
    }

    /// Electrical power on the written path, Σ I_k² R_k with the terminal currents at t, W.
    fn power_at(&self, t: f64, resistances: [f64; 2]) -> f64 {
        (0..self.units.len())
            .map(|k| {
                let i = self.terminal_current(k, t, resistances[k]);
                i * i * resistances[k]
            })
            .sum()
    }
}

/// Wall-clock time where there is a clock (not on wasm32, where `Instant::now` panics).
#[derive(Debug, Clone)]
pub(super) struct Clock(#[cfg(not(target_arch = "wasm32"))] std::time::Instant);

impl Clock {
    pub(super) fn now() -> Self {
        Clock(
            #[cfg(not(target_arch = "wasm32"))]
            std::time::Instant::now(),
        )
    }

    /// Seconds since `now`, or 0 without a clock.
    pub(super) fn elapsed(&self) -> f64 {
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.0.elapsed().as_secs_f64()
        }
        #[cfg(target_arch = "wasm32")]
        {
            0.0
        }
    }
}

/// The trace rows of a run as its steps write them: the rows so far, the next row's index and
/// the output grid (rows + 1 times dt_out apart, the last at the duration).
struct Trace<'a> {
    samples: &'a mut Vec<Sample>,
    next: &'a mut usize,
    rows: usize,
    dt_out: f64,
    duration: f64,
    l0: f64,
}

impl Trace<'_> {
    /// The time of row k, s.
    #[inline]
    fn time(&self, k: usize) -> f64 {
        (k as f64 * self.dt_out).min(self.duration)
    }

    /// The rows of an accepted step due up to `until`, from its continuous extension, each probed.
    #[inline]
    fn rows_until(
        &mut self,
        sys: &mut System,
        step: &DenseStep<N>,
        until: f64,
        probe: &mut Probe,
    ) -> Result<()> {
        while *self.next <= self.rows && self.time(*self.next) <= until * (1.0 + 1e-14) {
            let tk = self.time(*self.next);
            if tk < step.t0 {
                break;
            }
            let s = sys.sample(tk, &step.eval(tk), self.l0)?;
            probe.point(&s, step);
            self.samples.push(s);
            *self.next += 1;
        }
        Ok(())
    }

    /// The force balance at an accepted step's midpoint and end, and the trace rows in it, in time
    /// order (the balance's warm start follows): Simpson's rule for the electrical energy from the
    /// power at its start `p0`, on the written path, extremes and crossings. Returns the power and
    /// the terminal resistances at its end.
    #[inline]
    fn step(
        &mut self,
        sys: &mut System,
        step: &DenseStep<N>,
        probe: &mut Probe,
        p0: f64,
    ) -> Result<(f64, [f64; 2])> {
        let (tm, t1) = (step.t0 + 0.5 * step.h, step.t1());
        self.rows_until(sys, step, tm * (1.0 - 1e-15), probe)?;
        let (sm, rm) = sys.probe_point(tm, &step.eval(tm), self.l0)?;
        let pm = sys.power_at(tm, rm);
        probe.point(&sm, step);
        self.rows_until(sys, step, t1, probe)?;
        let (s1, r1) = sys.probe_point(t1, &step.y1, self.l0)?;
        let p1 = sys.power_at(t1, r1);
        probe.point(&s1, step);
        probe.energy(step.t0, t1, p0, pm, p1);
        Ok((p1, r1))
    }
}
