//! PID gains by optimisation (`simulate --tune`): the gains (K_p, K_i, K_d) that minimise the
//! integral of the absolute tracking error over the set-point profile, IAE = ∫|r − y| dt ≈
//! Σ_k |e_k| Δt over the ticks, by the same bounded Levenberg–Marquardt as `fit`
//! ([`crate::fit::least_squares`]) on the residuals r_k = √(|e_k| Δt), so that Σ r_k² is the IAE.
//! Every evaluation is a closed-loop run, so the temperature cut-off holds for every candidate.
//! With duty output the search runs on the power-averaged PWM plant ([`Plant::PowerAveraged`]: no
//! edge is a breakpoint, about 7× fewer steps on the wire example), and the chosen gains' figures
//! come from one run of the PWM plant itself.

use super::{run_on, ClosedLoop, ControlSpec, Law, Output, Pid, Plant};
use crate::error::{Error, Invalid, Result};
use crate::fit::{least_squares, Bound, Options};
use crate::scenario::Scenario;
use crate::sim::Simulation;

/// The chosen gains and how they were found.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuned {
    pub pid: Pid,
    /// Σ_k |r_k − y_k| Δt at the chosen gains on the plant itself (measured unit · s).
    pub iae: f64,
    /// The plant the search ran on (the power-averaged one for duty output).
    pub searched_on: Plant,
    /// The IAE at the chosen gains on the searched plant (measured unit · s).
    pub search_iae: f64,
    /// The box searched: K_p, K_i, K_d.
    pub bounds: [Bound; 3],
    /// Closed-loop runs of the search, on `searched_on` (the one run on the PWM plant at the chosen
    /// gains that gives `iae` is not counted).
    pub evaluations: usize,
    /// Whether the search met its convergence test (not only its evaluation cap).
    pub converged: bool,
}

impl Tuned {
    /// The gains that ended on the upper edge of their box (within 1e-9 of its width), by name:
    /// there the box, not the IAE, chose them, and the IAE may fall further beyond.
    pub fn on_upper_edge(&self) -> Vec<&'static str> {
        let gains = [self.pid.kp, self.pid.ki, self.pid.kd];
        ["kp", "ki", "kd"]
            .into_iter()
            .zip(gains.iter().zip(&self.bounds))
            .filter(|(_, (g, b))| b.hi > b.lo && **g >= b.hi - 1e-9 * (b.hi - b.lo))
            .map(|(name, _)| name)
            .collect()
    }

    /// The warning for gains on the upper edge of the box, if any.
    pub fn edge_warning(&self) -> Option<String> {
        let edge = self.on_upper_edge();
        if edge.is_empty() {
            return None;
        }
        let b = &self.bounds;
        Some(format!(
            "--tune: {} ended on the search box's upper edge (kp ≤ {:.4e} = 20 U/E, ki ≤ {:.4e} = 20 kp_max/T, kd ≤ {:.4e} = kp_max T/20): the box chose {}, and the IAE may fall further with larger gains",
            edge.join(" and "),
            b[0].hi,
            b[1].hi,
            b[2].hi,
            if edge.len() == 1 { "it" } else { "them" }
        ))
    }
}

/// The search box from the plant's scales: with U the largest command and E the largest distance
/// of the set-point from the initial measurement over the ticks, K_p ≤ 20 U/E (full command at 5 %
/// of the span), K_i ≤ K_p,max · 20/T (integral time ≥ T/20, T the duration) and K_d ≤ K_p,max T/20.
pub fn bounds(sc: &Scenario, spec: &ControlSpec) -> Result<[Bound; 3]> {
    let mut sim = Simulation::new(sc)?;
    let y0 = spec.truth(&sim.sample()?);
    let duration = sc.simulation.duration;
    let ticks = ((duration * spec.rate).ceil() as usize).max(1);
    let span = (0..ticks)
        .map(|k| (spec.setpoint.value(k as f64 / spec.rate) - y0).abs())
        .fold(0.0, f64::max);
    if !(span > 0.0 && span.is_finite()) {
        return Err(Invalid::message(
            "control",
            "setpoint",
            None,
            span,
            "--tune needs a set-point that differs from the initial measurement somewhere",
        )
        .into());
    }
    let kp = 20.0 * spec.limit() / span;
    Ok([
        Bound::new(0.0, kp),
        Bound::new(0.0, kp * 20.0 / duration),
        Bound::new(0.0, kp * duration / 20.0),
    ])
}

/// Chooses PID gains for `spec` (whose kind must be "pid"; its gains, clamped into the box, are
/// the first start, or a tenth of the box in K_p and K_i when they are all 0) on the scenario.
pub fn tune(sc: &Scenario, spec: &ControlSpec, starts: usize) -> Result<Tuned> {
    tune_and_run(sc, spec, starts).map(|(tuned, _)| tuned)
}

/// [`tune`], with the closed loop on the full plant at the chosen gains that its `iae` is measured
/// on: the run `simulate --tune` reports, so that it is not run twice.
pub fn tune_and_run(
    sc: &Scenario,
    spec: &ControlSpec,
    starts: usize,
) -> Result<(Tuned, ClosedLoop)> {
    let (p0, untuned) = given_gains(sc, spec)?;
    let b = bounds(sc, spec)?;
    let dt = 1.0 / spec.rate;
    let ticks = ((sc.simulation.duration * spec.rate) * (1.0 - 1e-12))
        .ceil()
        .max(1.0) as usize;
    let gains = |x: &[f64]| Pid {
        kp: x[0].max(0.0),
        ki: x[1].max(0.0),
        kd: x[2].max(0.0),
        anti_windup: p0.anti_windup,
    };
    let with = |x: &[f64]| {
        let mut s = spec.clone();
        s.kind = Law::Pid(gains(x));
        s
    };
    let plant = search_plant(&spec.output);
    let residuals = |x: &[f64], r: &mut [f64]| -> std::result::Result<(), String> {
        let s = with(x);
        if s.kind.validate().is_err() {
            // all gains zero: no control, the error of the open plant
            r.iter_mut().for_each(|v| *v = 1e3);
            return Ok(());
        }
        let out = run_on(sc, &s, plant).map_err(|e| e.to_string())?;
        for (v, rec) in r.iter_mut().zip(&out.records) {
            *v = ((rec.setpoint - rec.truth).abs() * dt).sqrt();
        }
        Ok(())
    };
    let mid = |i: usize| 0.1 * b[i].hi;
    // the tuner's own first guess without gains: a tenth of the box in K_p and K_i
    let x0 = if untuned {
        [mid(0), mid(1), 0.0]
    } else {
        [p0.kp, p0.ki, p0.kd]
    };
    let opts = Options {
        starts: starts.max(1),
        seed: 1,
        max_evaluations: 80,
        relative_step: 1e-3,
        tolerance: 1e-6,
    };
    let sol = least_squares(&residuals, ticks, &x0, &b, &opts)
        .map_err(|e| Error::Run(format!("--tune: the optimiser failed: {e}")))?;
    let pid = gains(&sol.x);
    let run = run_on(sc, &with(&sol.x), Plant::Full)?;
    let tuned = Tuned {
        pid,
        iae: iae(&run, dt),
        searched_on: plant,
        search_iae: sol.sum_squares,
        bounds: b,
        evaluations: sol.evaluations,
        converged: sol.converged,
    };
    Ok((tuned, run))
}

/// The spec's PID gains and whether they are all 0 (how a configuration asks for tuning), after
/// refusing a law that is not PID and checking the rest of the spec (with a placeholder K_p = 1
/// when the gains are all 0: the first start replaces it).
fn given_gains(sc: &Scenario, spec: &ControlSpec) -> Result<(Pid, bool)> {
    let Law::Pid(p0) = spec.kind else {
        return Err(Invalid::message(
            "control",
            "kind",
            None,
            f64::NAN,
            format!(
                "--tune chooses PID gains; it needs kind = \"pid\", found \"{}\"",
                spec.kind.kind()
            ),
        )
        .into());
    };
    let untuned = p0.kp == 0.0 && p0.ki == 0.0 && p0.kd == 0.0;
    let mut check = spec.clone();
    if untuned {
        check.kind = Law::Pid(Pid { kp: 1.0, ..p0 });
    }
    check.validate_for(sc)?;
    Ok((p0, untuned))
}

/// The plant the search runs on: the power-averaged one for duty output (no PWM edge is a
/// breakpoint), the full one otherwise.
fn search_plant(output: &Output) -> Plant {
    match output {
        Output::Duty { .. } => Plant::PowerAveraged,
        Output::Current | Output::Voltage => Plant::Full,
    }
}

/// IAE = Σ_k |r_k − y_k| Δt over the ticks of a closed-loop run (measured unit · s).
fn iae(out: &super::ClosedLoop, dt: f64) -> f64 {
    out.records
        .iter()
        .map(|rec| (rec.setpoint - rec.truth).abs() * dt)
        .sum::<f64>()
}
