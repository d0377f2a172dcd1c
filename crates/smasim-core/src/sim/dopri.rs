//! Dormand–Prince 5(4) explicit Runge–Kutta with FSAL, step-size control and the order-4 continuous
//! extension of Hairer, Nørsett & Wanner (Solving ODEs I, §II.6, code DOPRI5/CONTD5).
//!
//! Hand-written rather than taken from a crate because the simulator needs three things together that
//! the small ODE crates do not offer: integration restarted exactly at drive discontinuities, dense
//! output at arbitrary instants independent of the steps, and a right-hand side that may fail with a
//! typed error (a lost equilibrium).

use crate::error::{Error, Result, Setting};

/// A first-order system y' = f(t, y) of fixed dimension N.
pub trait OdeSystem<const N: usize> {
    /// Evaluates f(t, y); may fail (at an accepted point the error aborts the integration; at a trial
    /// stage it rejects the step).
    fn rhs(&mut self, t: f64, y: &[f64; N]) -> Result<[f64; N]>;

    /// Whether a trial stage lies in the model's domain (default: every component finite). A stage
    /// outside it rejects the step, which is retried with a smaller one.
    fn admissible(&self, y: &[f64; N]) -> bool {
        y.iter().all(|v| v.is_finite())
    }

    /// The state in words, for error messages.
    fn describe(&self, y: &[f64; N]) -> String {
        format!("{y:?}")
    }

    /// At a state of rest (a stable steady state under an unchanging input, held to tolerance), the
    /// rates with which the state moves on: zero for the states, the constant rates of the integrals.
    /// Then the integrator steps straight to the end of the segment, where an explicit method would
    /// otherwise crawl at its stability limit. Default: never at rest.
    fn rest_rates(
        &mut self,
        _t: f64,
        _y: &[f64; N],
        _dy: &[f64; N],
        _tol: &Tolerances<N>,
    ) -> Option<[f64; N]> {
        None
    }

    /// After a trial step from y0 that passed the error test and whose last evaluation was at its
    /// end y1: the fraction f ∈ (0, 1) of the step at which the right-hand side has a kink the
    /// step straddles (a switch of the model's law), if any. The step is then retried to end just
    /// past it, so that no step straddles it by more than a sliver. Default: none.
    fn kink_fraction(&mut self, _y0: &[f64; N], _y1: &[f64; N]) -> Option<f64> {
        None
    }

    /// Called after every accepted step with its end (t, y) and y'(t), before the step is reported:
    /// the place to update history variables (a hysteresis memory). Returns true if that changed the
    /// right-hand side, so that y'(t) is evaluated afresh for the next step. Default: nothing.
    fn accepted(&mut self, _t: f64, _y: &[f64; N], _dy: &[f64; N]) -> bool {
        false
    }
}

/// Tolerances and limits of the integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances<const N: usize> {
    pub rtol: f64,
    /// Absolute tolerance of each component; an infinite one marks a component the model keeps
    /// frozen, left out of the error norm (which is the RMS over the others).
    pub atol: [f64; N],
    pub max_step: f64,
    /// If set, take fixed steps of this size (no error control): for convergence-order tests.
    pub fixed_step: Option<f64>,
    /// Work budget: most steps (accepted and rejected) over the whole run.
    pub max_steps: u64,
    /// Components that are running integrals (energy in, heat lost): they keep growing at rest.
    pub integral: [bool; N],
}

/// Counters of the work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub steps: u64,
    pub rejected: u64,
    pub evaluations: u64,
}

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// One accepted step with its continuous extension: y(t0 + θh) for θ in [0, 1].
#[derive(Debug, Clone, Copy)]
pub struct DenseStep<const N: usize> {
    pub t0: f64,
    pub h: f64,
    r: [[f64; N]; 5],
    /// The state at the end of the step, exactly as accepted.
    pub y1: [f64; N],
}

impl<const N: usize> DenseStep<N> {
    /// Order-4 interpolant y(t) inside the step [Hairer CONTD5].
    pub fn eval(&self, t: f64) -> [f64; N] {
        let th = ((t - self.t0) / self.h).clamp(0.0, 1.0);
        let th1 = 1.0 - th;
        let mut y = [0.0; N];
        for i in 0..N {
            let r = &self.r;
            y[i] = r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])));
        }
        y
    }

    /// End of the step.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }
}

#[inline]
fn axpy<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    let mut out = *y;
    for (c, k) in terms {
        let hc = h * c;
        for i in 0..N {
            out[i] += hc * k[i];
        }
    }
    out
}

/// Integrates from (t0, y0) to t1 without crossing t1, calling `on_step` after every accepted step
/// (with the system, which it may use between steps).
/// `h` is the proposed first step (0 = choose afresh, as after a discontinuity); returns the state at
/// t1 and the last full step size taken (not the one cut short to land on t1).
///
/// A trial stage outside the system's domain, a failed or non-finite stage evaluation and a non-finite
/// error estimate all reject the step; the run fails only when the step falls below 1e-14 of the time
/// scale, naming the time and the state, or when the work budget is spent.
#[allow(clippy::too_many_arguments)]
pub fn integrate<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: [f64; N],
    t1: f64,
    h_guess: f64,
    tol: &Tolerances<N>,
    stats: &mut Stats,
    mut on_step: impl FnMut(&mut S, &DenseStep<N>) -> Result<()>,
) -> Result<([f64; N], f64)> {
    let mut t = t0;
    let mut y = y0;
    let span = t1 - t0;
    if span <= 0.0 {
        return Ok((y, h_guess));
    }
    let mut k1 = first_rates(sys, t, &y, stats)?;
    let mut h = match tol.fixed_step {
        Some(hf) => hf,
        None if h_guess > 0.0 => h_guess,
        None => initial_step(&y, &k1, tol, span),
    }
    .min(tol.max_step)
    .min(span);
    let min_step = 1e-14 * t1.abs().max(span);
    let mut last_h = h;
    let mut quiet = 0u32;
    loop {
        let remaining = t1 - t;
        if remaining <= 1e-15 * t1.abs().max(1e-300) {
            break;
        }
        // a long run of steps that change nothing: test for rest, and if so step to the end at once
        if quiet >= 16 && tol.fixed_step.is_none() {
            quiet = 0;
            if let Some(rates) = sys.rest_rates(t, &y, &k1, tol) {
                let step = rest_step(t, &mut y, remaining, &rates);
                stats.steps += 1;
                on_step(sys, &step)?;
                break;
            }
        }
        if stats.steps + stats.rejected >= tol.max_steps {
            return Err(budget_spent(sys, t, t1, &y, tol));
        }
        let last = h >= remaining * (1.0 - 1e-12);
        if last {
            h = remaining;
        }
        let trial = attempt(
            sys,
            t,
            &y,
            &k1,
            h,
            if last { t1 } else { t + h },
            tol,
            stats,
        );
        let (y_new, k7, err, dense) = match trial {
            Ok(v) => v,
            Err(reason) => {
                // out of the domain or not finite: reject and retry well inside
                stats.rejected += 1;
                h *= 0.25;
                if tol.fixed_step.is_some() || h < min_step {
                    return Err(collapse(sys, t, &y, min_step, &reason));
                }
                continue;
            }
        };
        // a kink inside a step near enough the solution to place it (error within 100 tolerances;
        // further out the trial's end is no guide): retry it to end just past the kink, 2 % of the
        // part before, so that no step straddles the kink by more than a sliver
        if tol.fixed_step.is_none() && err <= 100.0 {
            if let Some(f) = sys.kink_fraction(&y, &y_new) {
                if f < 0.9 && h * f > min_step * 100.0 {
                    stats.rejected += 1;
                    h *= 1.02 * f;
                    continue;
                }
            }
        }
        if tol.fixed_step.is_some() || err <= 1.0 {
            let step = DenseStep {
                t0: t,
                h,
                r: dense,
                y1: y_new,
            };
            stats.steps += 1;
            quiet = if still(&y, &y_new, tol) { quiet + 1 } else { 0 };
            t = if last { t1 } else { t + h };
            y = y_new;
            k1 = if sys.accepted(t, &y, &k7) && !last {
                stats.evaluations += 1;
                sys.rhs(t, &y)?
            } else {
                k7
            };
            on_step(sys, &step)?;
            if last {
                break;
            }
            last_h = h;
            if tol.fixed_step.is_none() {
                let fac = if err == 0.0 {
                    5.0
                } else {
                    (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                };
                h = (h * fac).min(tol.max_step);
            }
        } else {
            stats.rejected += 1;
            h *= (0.9 * err.powf(-0.2)).clamp(0.1, 0.9);
            if h < min_step {
                let reason = format!("error estimate {err:.3e} times the tolerance");
                return Err(collapse(sys, t, &y, min_step, &reason));
            }
        }
    }
    Ok((y, last_h))
}

/// The rates at the start, counted as an evaluation; refused when not finite.
#[inline]
fn first_rates<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t: f64,
    y: &[f64; N],
    stats: &mut Stats,
) -> Result<[f64; N]> {
    let k1 = sys.rhs(t, y)?;
    stats.evaluations += 1;
    if !k1.iter().all(|v| v.is_finite()) {
        return Err(Error::Run(format!(
            "the model's rates are not finite at t = {t:.6e} s ({})",
            sys.describe(y)
        )));
    }
    Ok(k1)
}

/// The step to the end at rest: y advances linearly at `rates` over `remaining` (in place), and
/// its dense output is that line.
#[inline]
fn rest_step<const N: usize>(
    t: f64,
    y: &mut [f64; N],
    remaining: f64,
    rates: &[f64; N],
) -> DenseStep<N> {
    let mut r = [[0.0; N]; 5];
    for i in 0..N {
        r[0][i] = y[i];
        r[1][i] = remaining * rates[i];
        y[i] += remaining * rates[i];
    }
    DenseStep {
        t0: t,
        h: remaining,
        r,
        y1: *y,
    }
}

/// The stop when the work budget of steps is spent, at time `t` of the segment ending at `t1`.
#[cold]
fn budget_spent<const N: usize, S: OdeSystem<N>>(
    sys: &S,
    t: f64,
    t1: f64,
    y: &[f64; N],
    tol: &Tolerances<N>,
) -> Error {
    let (limit, duration) = (Setting::MAX_STEPS, Setting::DURATION);
    Error::Stopped {
        limit,
        message: format!(
            "the work budget of {} integrator steps ({limit}) is spent at t = {t:.6e} s of {t1:.6e} s ({}); raise {limit}, or shorten {duration}",
            tol.max_steps,
            sys.describe(y)
        ),
    }
}

/// Whether an accepted step changed nothing: every component but the running integrals moved by
/// at most a tenth of its tolerance, atol + rtol |y|.
#[inline]
fn still<const N: usize>(y: &[f64; N], y_new: &[f64; N], tol: &Tolerances<N>) -> bool {
    (0..N).all(|i| {
        (y_new[i] - y[i]).abs() <= 0.1 * (tol.atol[i] + tol.rtol * y[i].abs()) || tol.integral[i]
    })
}

/// The error when the step size has collapsed: time, state and the last reason for rejection.
fn collapse<const N: usize, S: OdeSystem<N>>(
    sys: &S,
    t: f64,
    y: &[f64; N],
    min_step: f64,
    reason: &str,
) -> Error {
    Error::Run(format!(
        "integrator step fell below {min_step:.3e} s at t = {t:.6e} s ({}); last rejection: {reason} (the model is too stiff or discontinuous there)",
        sys.describe(y)
    ))
}

/// One trial step of size h from (t, y): the new state, its derivative (FSAL), the scaled error and
/// the dense-output coefficients; or why the step must be rejected.
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn attempt<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t: f64,
    y: &[f64; N],
    k1: &[f64; N],
    h: f64,
    t_new: f64,
    tol: &Tolerances<N>,
    stats: &mut Stats,
) -> std::result::Result<([f64; N], [f64; N], f64, [[f64; N]; 5]), String> {
    let mut stage = |sys: &mut S, ts: f64, ys: [f64; N]| -> std::result::Result<[f64; N], String> {
        if !sys.admissible(&ys) {
            return Err(format!(
                "trial stage at t = {ts:.6e} s left the domain ({})",
                sys.describe(&ys)
            ));
        }
        stats.evaluations += 1;
        let k = sys.rhs(ts, &ys).map_err(|e| e.to_string())?;
        if k.iter().all(|v| v.is_finite()) {
            Ok(k)
        } else {
            Err(format!(
                "non-finite rates at a trial stage at t = {ts:.6e} s"
            ))
        }
    };
    let k2 = stage(sys, t + C2 * h, axpy(y, h, &[(A21, k1)]))?;
    let k3 = stage(sys, t + C3 * h, axpy(y, h, &[(A31, k1), (A32, &k2)]))?;
    let k4 = stage(
        sys,
        t + C4 * h,
        axpy(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]),
    )?;
    let k5 = stage(
        sys,
        t + C5 * h,
        axpy(y, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
    )?;
    let y6 = axpy(
        y,
        h,
        &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
    );
    let k6 = stage(sys, t_new, y6)?;
    let y_new = axpy(
        y,
        h,
        &[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
    );
    let k7 = stage(sys, t_new, y_new)?;
    let mut err = 0.0;
    for i in 0..N {
        let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        let sc = tol.atol[i] + tol.rtol * y[i].abs().max(y_new[i].abs());
        err += (e / sc) * (e / sc);
    }
    let err = (err / active(tol) as f64).sqrt();
    if !err.is_finite() {
        return Err("non-finite error estimate".into());
    }
    let mut r = [[0.0; N]; 5];
    for i in 0..N {
        let ydiff = y_new[i] - y[i];
        let bspl = h * k1[i] - ydiff;
        r[0][i] = y[i];
        r[1][i] = ydiff;
        r[2][i] = bspl;
        r[3][i] = ydiff - h * k7[i] - bspl;
        r[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
    Ok((y_new, k7, err, r))
}

/// Components in the error norm: those with a finite absolute tolerance (at least one).
#[inline]
fn active<const N: usize>(tol: &Tolerances<N>) -> usize {
    tol.atol.iter().filter(|a| a.is_finite()).count().max(1)
}

/// Hairer's starting-step heuristic from the first derivative alone.
fn initial_step<const N: usize>(y: &[f64; N], f: &[f64; N], tol: &Tolerances<N>, span: f64) -> f64 {
    let mut d0 = 0.0;
    let mut d1 = 0.0;
    for i in 0..N {
        let sc = tol.atol[i] + tol.rtol * y[i].abs();
        d0 += (y[i] / sc).powi(2);
        d1 += (f[i] / sc).powi(2);
    }
    let d0 = (d0 / active(tol) as f64).sqrt();
    let d1 = (d1 / active(tol) as f64).sqrt();
    let h = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6 * span
    } else {
        0.01 * d0 / d1
    };
    h.min(span).min(tol.max_step)
}
