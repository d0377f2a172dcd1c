//! One run from t = 0 to the duration: segment by segment between the drive's breakpoints, with the
//! step size chosen afresh after each discontinuity, the trace written from the continuous extension
//! and the summary probed on every accepted step (its start, midpoint and end), so that neither depends
//! on the output interval.

use super::dopri::{integrate, Stats, Tolerances};
use super::summary::{self, Probe};
use super::{Sample, System, MAX_SAMPLES, N};
use crate::error::{Error, Result};
use crate::model::drive::Drive;
use crate::model::thermal::ZERO_CELSIUS;
use crate::scenario::Scenario;

/// Result of a simulation: the trace, its summary and the integrator's work.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub samples: Vec<Sample>,
    pub summary: summary::Summary,
    pub stats: Stats,
}

/// Tolerances for the state vector from the simulation settings.
fn tolerances(sc: &Scenario, energy_scale: f64) -> Tolerances<N> {
    let s = &sc.simulation;
    let at = s.atol_temperature;
    let ax = at / 100.0;
    // length to 1e-12 m and velocity to 1e-9 m/s at least (the relative part dominates)
    Tolerances {
        rtol: s.rtol,
        atol: [
            at,
            ax,
            at,
            ax,
            energy_scale * ax,
            energy_scale * ax,
            1e-12,
            1e-9,
        ],
        max_step: s.max_step,
        fixed_step: None,
        max_steps: s.max_steps,
        integral: [false, false, false, false, true, true, false, false],
    }
}

/// Simulates a scenario with its own settings.
pub fn simulate(sc: &Scenario) -> Result<Outcome> {
    simulate_with(sc, None)
}

/// What the temperature limit needs to name a runaway: each unit's drive and wiring.
struct Wiring {
    drive: Drive,
    paths: u32,
    per_path: f64,
}

/// The run-stopping error of a fibre above `simulation.max_temperature`.
fn overheated(t: f64, temp: f64, unit: usize, w: &Wiring, seg: (f64, f64), limit: f64) -> Error {
    let i = w.drive.current_in(t, seg.0, seg.1);
    Error::Run(format!(
        "the {} fibres reach {:.0} °C at t = {t:.6} s, above simulation.max_temperature = {:.0} °C: {:.4} A per fibre ({:.4} A at the terminals, wired as {} parallel path{} of {} fibre{} in series); lower the current or raise the limit",
        if unit == 0 { "actuator's" } else { "antagonist's" },
        temp - ZERO_CELSIUS,
        limit - ZERO_CELSIUS,
        i / w.paths as f64,
        i,
        w.paths,
        if w.paths == 1 { "" } else { "s" },
        w.per_path,
        if w.per_path == 1.0 { "" } else { "s" },
    ))
}

/// Simulates a scenario; `fixed_step` forces constant steps (no error control) for convergence studies.
pub fn simulate_with(sc: &Scenario, fixed_step: Option<f64>) -> Result<Outcome> {
    let started = Clock::now();
    let mut sys = System::new(sc)?;
    let y0 = sys.initial_state()?;
    let duration = sc.simulation.duration;
    let dt_out = sc.simulation.output_interval;
    let max_temperature = sc.simulation.max_temperature;
    // energy scale: heat capacity of all fibres times one kelvin
    let energy_scale: f64 = sys
        .units
        .iter()
        .map(|u| u.fibers * u.segment_mass * sys.material.specific_heat)
        .sum();
    let mut tol = tolerances(sc, energy_scale);
    tol.fixed_step = fixed_step;
    let rows = (duration / dt_out * (1.0 + 1e-12)).floor();
    if !(rows.is_finite() && rows <= MAX_SAMPLES as f64) {
        return Err(Error::Input(format!(
            "the trace would have {rows:.3e} rows (simulation.duration / simulation.output_interval); at most {MAX_SAMPLES:.0e}: raise simulation.output_interval"
        )));
    }
    let n_out = rows as usize;
    let out_time = |k: usize| (k as f64 * dt_out).min(duration);
    let wiring: Vec<Wiring> = sys
        .units
        .iter()
        .map(|u| Wiring {
            drive: u.drive.clone(),
            paths: u.spec.paths,
            per_path: u.spec.fibers_per_path(),
        })
        .collect();
    let mut samples = Vec::with_capacity(n_out + 2);
    let l0 = sys.equilibrium(y0[1], y0[3])?.length;
    let mut bps: Vec<f64> = Vec::new();
    for u in &sys.units {
        bps.extend(u.drive.breakpoints(duration));
    }
    bps.push(duration);
    bps.sort_by(f64::total_cmp);
    bps.dedup();
    let mut probe = Probe::new(sc, &sys, duration);
    let mut stats = Stats::default();
    let mut t = 0.0;
    let mut y = y0;
    let mut next = 1usize;
    let mut resistances = [0.0; 2];
    for &b in &bps {
        if b <= t {
            continue;
        }
        sys.segment = (t, b);
        // the start of a segment, on its own side of the discontinuity: the state is the previous
        // segment's end, so only the current differs
        if t == 0.0 {
            let (first, r) = sys.probe_point(t, &y, l0)?;
            probe.point_without_step(&first);
            samples.push(first);
            resistances = r;
        }
        let mut p_prev = sys.power_at(t, resistances);
        let seg = (t, b);
        // after a discontinuity the step size is chosen afresh (h = 0), never inherited across it
        let (y_end, _) = integrate(&mut sys, t, y, b, 0.0, &tol, &mut stats, |sys, step| {
            // states at eight points inside the step: peaks of T and ξ, and the temperature limit
            for j in 1..=8 {
                let tj = step.t0 + step.h * j as f64 / 8.0;
                let yj = step.eval(tj);
                probe.state(&yj);
                for (k, w) in wiring.iter().enumerate() {
                    if yj[2 * k] > max_temperature {
                        return Err(overheated(tj, yj[2 * k], k, w, seg, max_temperature));
                    }
                }
            }
            // the force balance at the midpoint and the end, and the trace rows in the step, in time
            // order (the balance's warm start follows): Simpson's rule for the electrical energy on
            // the written path, extremes and crossings
            let (tm, t1) = (step.t0 + 0.5 * step.h, step.t1());
            let mut rows = |sys: &mut System, until: f64, probe: &mut Probe| -> Result<()> {
                while next <= n_out && out_time(next) <= until * (1.0 + 1e-14) {
                    let tk = out_time(next);
                    if tk < step.t0 {
                        break;
                    }
                    let s = sys.sample(tk, &step.eval(tk), l0)?;
                    probe.point(&s, step);
                    samples.push(s);
                    next += 1;
                }
                Ok(())
            };
            rows(sys, tm * (1.0 - 1e-15), &mut probe)?;
            let (sm, rm) = sys.probe_point(tm, &step.eval(tm), l0)?;
            let pm = sys.power_at(tm, rm);
            probe.point(&sm, step);
            rows(sys, t1, &mut probe)?;
            let (s1, r1) = sys.probe_point(t1, &step.eval(t1), l0)?;
            let p1 = sys.power_at(t1, r1);
            probe.point(&s1, step);
            probe.energy(step.t0, t1, p_prev, pm, p1);
            p_prev = p1;
            resistances = r1;
            Ok(())
        })?;
        t = b;
        y = y_end;
    }
    if samples
        .last()
        .is_some_and(|s| s.time < duration * (1.0 - 1e-12))
    {
        samples.push(sys.sample(duration, &y, l0)?);
    }
    let summary = probe.summarize(stats, started.elapsed(), &mut sys, &y0, &y, l0)?;
    Ok(Outcome {
        samples,
        summary,
        stats,
    })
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
                let i = self.terminal_current(k, t);
                i * i * resistances[k]
            })
            .sum()
    }
}

/// Wall-clock time where there is a clock (not on wasm32, where `Instant::now` panics).
struct Clock(#[cfg(not(target_arch = "wasm32"))] std::time::Instant);

impl Clock {
    fn now() -> Self {
        Clock(
            #[cfg(not(target_arch = "wasm32"))]
            std::time::Instant::now(),
        )
    }

    /// Seconds since `now`, or 0 without a clock.
    fn elapsed(&self) -> f64 {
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
