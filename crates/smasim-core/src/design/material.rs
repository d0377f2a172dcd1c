//! The converse design question of LGH97 §2: the material a geometry needs. Given a scenario (an
//! actuator, its load and drive, an ambient) and a target, the shift Δ of all four transformation
//! temperatures (A_s, A_f, M_s, M_f + Δ, as an alloy's composition or heat treatment moves them
//! together) at which simulated runs just meet the target, by Brent's method (`roots` crate) on the
//! simulated metric; the answer is then checked by simulating it.

use crate::error::{Error, Result};
use crate::model::drive::Drive;
use crate::model::material::Material;
use crate::scenario::Scenario;
use crate::sim::simulate;

/// What the actuator must do.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MaterialTarget {
    /// One cycle, the scenario's heating (a pulse's width, a PWM train's on-time) then the return
    /// under 10 % of the stroke (`fall_time_s`, after the last fall), within `time` (s), with a
    /// stroke of at least `min_stroke` (m; a pulse that barely moves the actuator is not a
    /// cycle). Needs a `pulse` or `pwm` drive.
    CycleTime { time: f64, min_stroke: f64 },
    /// At least this stroke from the scenario's drive, m.
    Stroke(f64),
    /// Undriven at the scenario's ambient, the martensite fraction stays at least 0.99 (the
    /// actuator holds its cold state) over the scenario's duration.
    Hold,
}

/// Least martensite fraction a held actuator keeps.
pub const HOLD_FRACTION: f64 = 0.99;

/// The material that meets a target.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MaterialAnswer {
    pub target: MaterialTarget,
    /// Shift of all four transformation temperatures from the scenario's material, K (the
    /// limiting one, on the side that meets the target, to 0.01 K).
    pub shift_K: f64,
    /// The shifted temperatures, °C.
    pub austenite_start_C: f64,
    pub austenite_finish_C: f64,
    pub martensite_start_C: f64,
    pub martensite_finish_C: f64,
    /// The target's metric (cycle time s, stroke m, least martensite fraction) simulated at the
    /// answer and with the material unshifted.
    pub metric_at_answer: f64,
    pub metric_unshifted: f64,
    /// Whether the answer, simulated, meets the target.
    pub meets: bool,
    /// Whether higher temperatures meet it (a lower bound on the shift) or lower ones.
    pub shift_is_minimum: bool,
    pub simulations: u32,
}

/// The material with A_s, A_f, M_s, M_f raised by `shift`, K.
pub fn shifted(m: &Material, shift: f64) -> Material {
    let mut m = m.clone();
    m.austenite_start += shift;
    m.austenite_finish += shift;
    m.martensite_start += shift;
    m.martensite_finish += shift;
    m
}

/// The target's metric at a shift: the cycle time (s; the duration doubled when it does not
/// return), the largest stroke (m) or the least martensite fraction of the undriven scenario.
pub fn metric(sc: &Scenario, target: MaterialTarget, shift: f64) -> Result<f64> {
    let mut s = sc.clone();
    s.material = shifted(&sc.material, shift);
    match target {
        MaterialTarget::CycleTime { time, min_stroke } => {
            // the heating of one cycle: a pulse's width, a PWM train's on-time (its last cycle's
            // return is the fall time, from the drive's last fall)
            let on = match sc.drive {
                Drive::Pulse { width, .. } => width,
                Drive::Pwm { period, duty, .. } => duty * period,
                _ => {
                    return Err(Error::Input(
                        "--cycle-time needs a pulse or pwm drive: the cycle is its on-time plus the return".into(),
                    ))
                }
            };
            // simulated long enough to see a return up to three target times after the last fall
            let last_fall = match sc.drive {
                Drive::Pulse { width, start, .. } => Some(start + width),
                Drive::Pwm {
                    period,
                    duty,
                    count: Some(n),
                    start,
                    ..
                } => Some(start + (n as f64 - 1.0) * period + duty * period),
                _ => None,
            };
            if let Some(t) = last_fall {
                s.simulation.duration = s.simulation.duration.max(t + 3.0 * time);
            }
            let out = simulate(&s)?;
            Ok(match out.summary.fall_time_s {
                Some(f) if out.summary.max_stroke_m >= min_stroke => on + f,
                _ => 2.0 * s.simulation.duration.max(time),
            })
        }
        MaterialTarget::Stroke(_) => Ok(simulate(&s)?.summary.max_stroke_m),
        MaterialTarget::Hold => {
            s.drive = Drive::Off;
            Ok(simulate(&s)?.summary.min_martensite_fraction)
        }
    }
}

fn meets(target: MaterialTarget, v: f64) -> bool {
    match target {
        MaterialTarget::CycleTime { time, .. } => v <= time,
        MaterialTarget::Stroke(x) => v >= x,
        MaterialTarget::Hold => v >= HOLD_FRACTION,
    }
}

/// Shifts scanned for a change of whether the target is met, K apart at most.
pub const SCAN_STEP: f64 = 10.0;

/// The shift in [lo, hi] K at which the simulated metric meets the target: the range is scanned
/// in steps of at most [`SCAN_STEP`] for the first (lowest) change between missing and meeting it
/// (a cycle-time target has a window: too low a shift never returns, too high never heats),
/// then Brent's method on metric − target inside that step; the answer is taken on the side that
/// meets it and checked by simulating it.
pub fn solve_material(
    sc: &Scenario,
    target: MaterialTarget,
    lo: f64,
    hi: f64,
) -> Result<MaterialAnswer> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi && hi - lo <= 1000.0) {
        return Err(Error::Input(format!(
            "--range {lo}..{hi} K: expected A..B with A < B, at most 1000 K apart"
        )));
    }
    let goal = goal(target)?;
    let count = std::cell::Cell::new(0u32);
    let failure: std::cell::RefCell<Option<Error>> = std::cell::RefCell::new(None);
    let g = |x: f64| -> f64 {
        count.set(count.get() + 1);
        match metric(sc, target, x) {
            Ok(v) => v - goal,
            Err(e) => {
                failure.borrow_mut().get_or_insert(e);
                f64::NAN
            }
        }
    };
    let (vals, bracket) = scan(&g, &failure, target, goal, lo, hi)?;
    let Some((a, b, ok_hi)) = bracket else {
        let all = meets(target, vals[0] + goal);
        return Err(Error::Run(format!(
            "no shift in {lo}..{hi} K changes whether the target is met ({} at every shift scanned; metric {} at {lo} K, {} at {hi} K)",
            if all { "met" } else { "missed" },
            vals[0] + goal,
            vals[vals.len() - 1] + goal
        )));
    };
    let mut conv = roots::SimpleConvergency {
        eps: 1e-3,
        max_iter: 60,
    };
    let root = roots::find_root_brent(a, b, g, &mut conv);
    if let Some(e) = failure.borrow_mut().take() {
        return Err(e);
    }
    // a metric that jumps (the cycle that starts to return) has no zero but a sign change
    let root = root.unwrap_or(if ok_hi { b } else { a });
    let mut count = count.get();
    let (shift, v) = meeting_side(sc, target, (a, b), root, ok_hi, &mut count)?;
    let unshifted = metric(sc, target, 0.0)?;
    let m = shifted(&sc.material, shift);
    let c = |k: f64| k - crate::constants::ZERO_CELSIUS;
    Ok(MaterialAnswer {
        target,
        shift_K: shift,
        austenite_start_C: c(m.austenite_start),
        austenite_finish_C: c(m.austenite_finish),
        martensite_start_C: c(m.martensite_start),
        martensite_finish_C: c(m.martensite_finish),
        metric_at_answer: v,
        metric_unshifted: unshifted,
        meets: meets(target, v),
        shift_is_minimum: ok_hi,
        simulations: count + 1 + vals.len() as u32,
    })
}

/// The metric's target value, the target validated.
fn goal(target: MaterialTarget) -> Result<f64> {
    Ok(match target {
        MaterialTarget::CycleTime { time, min_stroke } => {
            if !(time > 0.0 && time.is_finite() && min_stroke >= 0.0 && min_stroke.is_finite()) {
                return Err(Error::Input(
                    "the cycle time must be > 0 and the stroke ≥ 0".into(),
                ));
            }
            time
        }
        MaterialTarget::Stroke(x) => {
            if !(x > 0.0 && x.is_finite()) {
                return Err(Error::Input("the stroke must be > 0".into()));
            }
            x
        }
        MaterialTarget::Hold => HOLD_FRACTION,
    })
}

/// A scanned step (a, b) where meeting the target changes, and whether b meets it.
type Bracket = (f64, f64, bool);

/// Scans [lo, hi] in equal steps of at most [`SCAN_STEP`] for the first change between missing and
/// meeting the target: the values of metric − goal scanned, and the step (a, b) where it changes
/// with whether b meets it.
fn scan(
    g: &impl Fn(f64) -> f64,
    failure: &std::cell::RefCell<Option<Error>>,
    target: MaterialTarget,
    goal: f64,
    lo: f64,
    hi: f64,
) -> Result<(Vec<f64>, Option<Bracket>)> {
    let n = ((hi - lo) / SCAN_STEP).ceil().max(1.0) as usize;
    let xs: Vec<f64> = (0..=n)
        .map(|k| lo + (hi - lo) * k as f64 / n as f64)
        .collect();
    let mut vals = Vec::with_capacity(xs.len());
    for (k, &x) in xs.iter().enumerate() {
        let v = g(x);
        if let Some(e) = failure.borrow_mut().take() {
            return Err(e);
        }
        vals.push(v);
        if k > 0 && meets(target, vals[k - 1] + goal) != meets(target, v + goal) {
            return Ok((vals, Some((xs[k - 1], x, meets(target, v + goal)))));
        }
    }
    Ok((vals, None))
}

/// The answer on the side that meets the target, to 0.01 K, and its metric: bisection on "meets"
/// from a 0.1 K bracket around Brent's root (or the scanned step (a, b), where that is no
/// bracket). `count` counts the simulations.
fn meeting_side(
    sc: &Scenario,
    target: MaterialTarget,
    (a, b): (f64, f64),
    root: f64,
    ok_hi: bool,
    count: &mut u32,
) -> Result<(f64, f64)> {
    let mut meets_at = |x: f64| -> Result<(bool, f64)> {
        *count += 1;
        let v = metric(sc, target, x)?;
        Ok((meets(target, v), v))
    };
    // (miss, meet): the ends of a bracket where the target is missed and met
    let (mut miss, mut hit) = if ok_hi { (a, b) } else { (b, a) };
    let (near_miss, near_hit) = if ok_hi {
        ((root - 0.05).max(a), (root + 0.05).min(b))
    } else {
        ((root + 0.05).min(b), (root - 0.05).max(a))
    };
    let mut v = f64::NAN;
    if !meets_at(near_miss)?.0 {
        let (ok, val) = meets_at(near_hit)?;
        if ok {
            miss = near_miss;
            hit = near_hit;
            v = val;
        }
    }
    while (hit - miss).abs() > 0.01 {
        let mid = 0.5 * (hit + miss);
        let (ok, val) = meets_at(mid)?;
        if ok {
            hit = mid;
            v = val;
        } else {
            miss = mid;
        }
    }
    if v.is_nan() {
        v = meets_at(hit)?.1;
    }
    Ok((hit, v))
}
