//! Bounded nonlinear least squares: the one optimiser behind `smasim fit` and `simulate --tune`.
//!
//! Minimises ½·Σ r_i(x)² over a box lo ≤ x ≤ hi by Levenberg–Marquardt (MINPACK's LMDIF with
//! MPFIT's bound handling, from the `rmpfit` crate), from several starts: the given one and
//! seeded draws inside the box. The Jacobian is by forward differences, its columns evaluated in
//! parallel (feature `parallel`), and so are the starts. The answer carries what a fit report
//! needs: standard errors from the covariance s²·(JᵀJ)⁻¹ with s² = Σr²/(m − n), Student-t 95 %
//! intervals, the correlation matrix, the residual RMS, the evaluations, and which parameters the
//! data cannot identify.
//!
//! ```
//! use smasim_core::fit::{least_squares, Bound, Options};
//! // y = a·exp(−b·t), sampled without noise: the fit returns a = 2, b = 0.5
//! let t: Vec<f64> = (0..20).map(|i| i as f64 * 0.25).collect();
//! let y: Vec<f64> = t.iter().map(|t| 2.0 * (-0.5 * t).exp()).collect();
//! let res = |x: &[f64], r: &mut [f64]| {
//!     for ((r, t), y) in r.iter_mut().zip(&t).zip(&y) {
//!         *r = x[0] * (-x[1] * t).exp() - y;
//!     }
//!     Ok(())
//! };
//! let b = [Bound::new(0.1, 10.0), Bound::new(0.01, 5.0)];
//! let sol = least_squares(&res, t.len(), &[1.0, 1.0], &b, &Options::default()).unwrap();
//! assert!((sol.x[0] - 2.0).abs() < 1e-6 && (sol.x[1] - 0.5).abs() < 1e-6);
//! ```

use rmpfit::{MPConfig, MPError, MPFitter, MPMaxFev, MPPar, MPSide, MPSuccess};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The box a parameter is searched in (both ends finite, lo < hi).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    pub lo: f64,
    pub hi: f64,
}

impl Bound {
    pub fn new(lo: f64, hi: f64) -> Self {
        Bound { lo, hi }
    }
}

/// How hard to search.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Starts: the given point, then `starts − 1` seeded uniform draws inside the bounds.
    pub starts: usize,
    /// Seed of the extra starts.
    pub seed: u64,
    /// Cap on residual evaluations per start (Jacobian columns included).
    pub max_evaluations: usize,
    /// Forward-difference step relative to the parameter's magnitude (or to 1e-3 of its range,
    /// whichever is larger). Residuals from a simulation carry the integrator's tolerance, so the
    /// step must be well above it.
    pub relative_step: f64,
    /// Relative change in Σr² that ends a start.
    pub tolerance: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            starts: 1,
            seed: 1,
            max_evaluations: 2000,
            relative_step: 1e-7,
            tolerance: 1e-10,
        }
    }
}

/// Why a fit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    #[error("{points} data points cannot determine {parameters} parameters: at least {parameters} points (and more for error estimates) are needed")]
    TooFewPoints { points: usize, parameters: usize },
    #[error("parameter {index}: the bounds {lo}..{hi} are not a finite interval with low < high")]
    BadBounds { index: usize, lo: f64, hi: f64 },
    #[error("no parameter to fit")]
    NoParameters,
    #[error("the residuals could not be evaluated at the start: {0}")]
    Start(String),
    #[error("the residual does not change with any parameter: the data cannot determine them")]
    Flat,
    #[error("every start failed; the last: {0}")]
    Failed(String),
}

/// A fitted parameter set with its uncertainties.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    pub x: Vec<f64>,
    /// One standard error, None where the covariance does not define one (at a bound, or
    /// a direction the data do not constrain).
    pub std_error: Vec<Option<f64>>,
    /// x ± t(0.975, m − n)·std_error.
    pub ci95: Vec<Option<[f64; 2]>>,
    /// s²·(JᵀJ)⁻¹, n × n (zeros on rows without a standard error).
    pub covariance: Vec<Vec<f64>>,
    /// covariance_ij / (se_i·se_j), n × n (NaN-free: 0 where undefined, 1 on the diagonal).
    pub correlation: Vec<Vec<f64>>,
    /// √(Σr²/m), in the residuals' units.
    pub residual_rms: f64,
    /// Σr² at the answer.
    pub sum_squares: f64,
    /// Residual evaluations over all starts.
    pub evaluations: usize,
    /// Degrees of freedom m − n.
    pub dof: usize,
    /// Parameters pressed against a bound.
    pub at_bound: Vec<bool>,
    /// Parameters the data cannot identify: no standard error although free, or one larger than
    /// half the search range or than the value itself.
    pub unidentified: Vec<bool>,
    /// The start that gave the answer (0 = the given one).
    pub best_start: usize,
    /// Whether that start met a convergence test (not only the evaluation cap).
    pub converged: bool,
}

/// The residual function: r(x) into `r` (length m), or a reason it cannot be evaluated there.
pub trait Residuals: Sync {
    fn eval(&self, x: &[f64], r: &mut [f64]) -> Result<(), String>;
}

impl<F> Residuals for F
where
    F: Fn(&[f64], &mut [f64]) -> Result<(), String> + Sync,
{
    fn eval(&self, x: &[f64], r: &mut [f64]) -> Result<(), String> {
        self(x, r)
    }
}

/// Minimise Σ r(x)² over the box from `x0` (clamped into it) and `opts.starts − 1` other starts.
pub fn least_squares<R: Residuals + ?Sized>(
    f: &R,
    m: usize,
    x0: &[f64],
    bounds: &[Bound],
    opts: &Options,
) -> Result<Solution, FitError> {
    least_squares_observed(f, m, x0, bounds, opts, &|_| {})
}

/// [`least_squares`] with an observer told the running count of evaluations (for a progress bar).
pub fn least_squares_observed<R: Residuals + ?Sized>(
    f: &R,
    m: usize,
    x0: &[f64],
    bounds: &[Bound],
    opts: &Options,
    observe: &(dyn Fn(usize) + Sync),
) -> Result<Solution, FitError> {
    validate_problem(m, x0.len(), bounds)?;
    let count = AtomicUsize::new(0);
    let first: Vec<f64> = x0
        .iter()
        .zip(bounds)
        .map(|(x, b)| {
            if x.is_finite() {
                x.clamp(b.lo, b.hi)
            } else {
                0.5 * (b.lo + b.hi)
            }
        })
        .collect();
    // the given start must evaluate: a model that fails there is a user error, reported as such
    let mut r0 = vec![0.0; m];
    f.eval(&first, &mut r0).map_err(FitError::Start)?;
    if let Some(i) = r0.iter().position(|v| !v.is_finite()) {
        return Err(FitError::Start(format!("residual {i} is not finite")));
    }
    count.fetch_add(1, Ordering::Relaxed);
    let mut starts = vec![first];
    let mut rng = fastrand::Rng::with_seed(opts.seed);
    for _ in 1..opts.starts.max(1) {
        starts.push(
            bounds
                .iter()
                .map(|b| b.lo + rng.f64() * (b.hi - b.lo))
                .collect(),
        );
    }
    let run = |x: &Vec<f64>| run_start(f, m, x, bounds, opts, &count, observe);
    #[cfg(feature = "parallel")]
    let results: Vec<Result<Start, String>> = {
        use rayon::prelude::*;
        starts.par_iter().map(run).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let results: Vec<Result<Start, String>> = starts.iter().map(run).collect();
    let (best_start, s) = best_start(results)?;
    let evaluations = count.load(Ordering::Relaxed);
    finish(f, m, bounds, opts, s, best_start, evaluations)
}

/// The problem's shape: at least one parameter, a finite lo < hi bound for each, at least as many
/// points as parameters.
fn validate_problem(m: usize, n: usize, bounds: &[Bound]) -> Result<(), FitError> {
    if n == 0 {
        return Err(FitError::NoParameters);
    }
    if bounds.len() != n {
        return Err(FitError::BadBounds {
            index: bounds.len().min(n),
            lo: f64::NAN,
            hi: f64::NAN,
        });
    }
    for (i, b) in bounds.iter().enumerate() {
        if !(b.lo.is_finite() && b.hi.is_finite() && b.lo < b.hi) {
            return Err(FitError::BadBounds {
                index: i,
                lo: b.lo,
                hi: b.hi,
            });
        }
    }
    if m < n {
        return Err(FitError::TooFewPoints {
            points: m,
            parameters: n,
        });
    }
    Ok(())
}

/// The start with the least sum of squares (the first of equals) and its index; where every start
/// failed, the last failure.
fn best_start(results: Vec<Result<Start, String>>) -> Result<(usize, Start), FitError> {
    let mut best: Option<(usize, Start)> = None;
    let mut last_err = String::new();
    for (i, r) in results.into_iter().enumerate() {
        match r {
            Ok(s) => {
                if best
                    .as_ref()
                    .is_none_or(|(_, b)| s.sum_squares < b.sum_squares)
                {
                    best = Some((i, s));
                }
            }
            Err(e) => last_err = e,
        }
    }
    best.ok_or(FitError::Failed(last_err))
}

struct Start {
    x: Vec<f64>,
    sum_squares: f64,
    converged: bool,
}

struct Problem<'a, R: ?Sized> {
    f: &'a R,
    m: usize,
    pars: Vec<MPPar>,
    config: MPConfig,
    bounds: &'a [Bound],
    relative_step: f64,
    count: &'a AtomicUsize,
    observe: &'a (dyn Fn(usize) + Sync),
    error: Mutex<Option<String>>,
    /// The optimiser's last evaluation (x, r(x)): its Jacobian is then taken at that very x (the
    /// accepted point), whose residuals need not be computed again.
    last: Mutex<Option<(Vec<f64>, Vec<f64>)>>,
}

impl<R: Residuals + ?Sized> Problem<'_, R> {
    fn call(&self, x: &[f64], r: &mut [f64]) -> Result<(), String> {
        let c = self.count.fetch_add(1, Ordering::Relaxed) + 1;
        (self.observe)(c);
        self.f.eval(x, r)?;
        match r.iter().position(|v| !v.is_finite()) {
            Some(i) => Err(format!("residual {i} is not finite")),
            None => Ok(()),
        }
    }
}

impl<R: Residuals + ?Sized> MPFitter for Problem<'_, R> {
    fn eval(&mut self, params: &[f64], deviates: &mut [f64]) -> rmpfit::MPResult<()> {
        let done = self.call(params, deviates);
        *self.last.lock().unwrap() = done.is_ok().then(|| (params.to_vec(), deviates.to_vec()));
        done.map_err(|e| {
            *self.error.lock().unwrap() = Some(e);
            MPError::Eval
        })
    }

    fn number_of_points(&self) -> usize {
        self.m
    }

    fn config(&self) -> &MPConfig {
        &self.config
    }

    fn parameters(&self) -> &[MPPar] {
        &self.pars
    }

    fn jacobian(
        &mut self,
        params: &[f64],
        deviates: &mut [f64],
        derivs: &mut [Option<Vec<f64>>],
    ) -> rmpfit::MPResult<()> {
        jacobian_columns(self, params, deviates, derivs).map_err(|e| {
            *self.error.lock().unwrap() = Some(e);
            MPError::Eval
        })
    }
}

/// r(x) into `deviates` and the forward-difference columns ∂r/∂x_j into `derivs[j]`, the base
/// point (unless it is the optimiser's last evaluation, bit for bit) and the columns evaluated in
/// parallel. A step that would leave the box goes the other way.
fn jacobian_columns<R: Residuals + ?Sized>(
    p: &Problem<'_, R>,
    x: &[f64],
    deviates: &mut [f64],
    derivs: &mut [Option<Vec<f64>>],
) -> Result<(), String> {
    let n = x.len();
    let steps: Vec<f64> = (0..n)
        .map(|j| {
            let b = p.bounds[j];
            let h = p.relative_step * x[j].abs().max(1e-3 * (b.hi - b.lo));
            if x[j] + h > b.hi {
                -h
            } else {
                h
            }
        })
        .collect();
    let eval_at = |j: Option<usize>| -> Result<Vec<f64>, String> {
        let mut xs = x.to_vec();
        if let Some(j) = j {
            xs[j] += steps[j];
        }
        let mut r = vec![0.0; p.m];
        p.call(&xs, &mut r)?;
        Ok(r)
    };
    let known = p.last.lock().unwrap().as_ref().and_then(|(xl, rl)| {
        (xl.len() == n && xl.iter().zip(x).all(|(a, b)| a.to_bits() == b.to_bits()))
            .then(|| rl.clone())
    });
    let wanted: Vec<Option<usize>> = known
        .is_none()
        .then_some(None)
        .into_iter()
        .chain((0..n).filter(|&j| derivs[j].is_some()).map(Some))
        .collect();
    #[cfg(feature = "parallel")]
    let evals: Vec<Result<Vec<f64>, String>> = {
        use rayon::prelude::*;
        wanted.par_iter().map(|j| eval_at(*j)).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let evals: Vec<Result<Vec<f64>, String>> = wanted.iter().map(|j| eval_at(*j)).collect();
    let mut evals = evals.into_iter();
    let r0 = match known {
        Some(r) => r,
        None => evals.next().expect("the base point is evaluated")?,
    };
    deviates.copy_from_slice(&r0);
    let columns = if wanted.first() == Some(&None) {
        &wanted[1..]
    } else {
        &wanted[..]
    };
    for (j, rj) in columns.iter().zip(evals) {
        let j = j.expect("columns after the base point");
        let rj = rj?;
        let col = derivs[j].as_mut().expect("a wanted column");
        for ((c, a), b) in col.iter_mut().zip(&rj).zip(&r0) {
            *c = (a - b) / steps[j];
        }
    }
    Ok(())
}

fn problem<'a, R: Residuals + ?Sized>(
    f: &'a R,
    m: usize,
    bounds: &'a [Bound],
    opts: &Options,
    count: &'a AtomicUsize,
    observe: &'a (dyn Fn(usize) + Sync),
    max_iter: usize,
) -> Problem<'a, R> {
    let pars = bounds
        .iter()
        .map(|b| {
            let mut p = MPPar::new();
            p.limited_low = true;
            p.limited_up = true;
            p.limit_low = b.lo;
            p.limit_up = b.hi;
            p.side = MPSide::User;
            p
        })
        .collect();
    let mut config = MPConfig::new();
    config.ftol = opts.tolerance;
    config.xtol = opts.tolerance;
    config.max_iter = max_iter;
    // each Jacobian is one call to `jacobian` in rmpfit's count; cap by our own count instead
    config.max_fev = MPMaxFev::Limited(opts.max_evaluations.max(1));
    Problem {
        f,
        m,
        pars,
        config,
        bounds,
        relative_step: opts.relative_step,
        count,
        observe,
        error: Mutex::new(None),
        last: Mutex::new(None),
    }
}

fn run_start<R: Residuals + ?Sized>(
    f: &R,
    m: usize,
    x0: &[f64],
    bounds: &[Bound],
    opts: &Options,
    count: &AtomicUsize,
    observe: &(dyn Fn(usize) + Sync),
) -> Result<Start, String> {
    let n = x0.len();
    // iterations: each costs n + 1 evaluations for the Jacobian and one or more for the step
    let max_iter = (opts.max_evaluations / (n + 2)).max(1);
    let mut p = problem(f, m, bounds, opts, count, observe, max_iter);
    let mut x = x0.to_vec();
    match p.mpfit(&mut x) {
        Ok(status) => Ok(Start {
            sum_squares: status.best_norm,
            converged: !matches!(status.success, MPSuccess::MaxIter | MPSuccess::NotDone),
            x,
        }),
        Err(e) => Err(p
            .error
            .lock()
            .unwrap()
            .take()
            .unwrap_or_else(|| format!("the optimiser stopped: {e}"))),
    }
}

/// Standard errors, intervals and correlations at the chosen answer, from a fresh Jacobian there.
fn finish<R: Residuals + ?Sized>(
    f: &R,
    m: usize,
    bounds: &[Bound],
    opts: &Options,
    s: Start,
    best_start: usize,
    evaluations: usize,
) -> Result<Solution, FitError> {
    let n = s.x.len();
    let count = AtomicUsize::new(0);
    let none = |_: usize| {};
    let p = problem(f, m, bounds, opts, &count, &none, 1);
    let mut r = vec![0.0; m];
    let mut cols: Vec<Option<Vec<f64>>> = vec![Some(vec![0.0; m]); n];
    jacobian_columns(&p, &s.x, &mut r, &mut cols).map_err(FitError::Failed)?;
    let evaluations = evaluations + count.load(Ordering::Relaxed);
    let cols: Vec<Vec<f64>> = cols.into_iter().map(|c| c.unwrap_or_default()).collect();
    let sum_squares: f64 = r.iter().map(|v| v * v).sum();
    let at_bound: Vec<bool> =
        s.x.iter()
            .zip(bounds)
            .map(|(x, b)| {
                let tol = 1e-9 * (b.hi - b.lo);
                (x - b.lo).abs() <= tol || (b.hi - x).abs() <= tol
            })
            .collect();
    let col_norm: Vec<f64> = cols
        .iter()
        .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect();
    if col_norm.iter().all(|&c| c == 0.0) {
        return Err(FitError::Flat);
    }
    // JᵀJ over the free parameters (not at a bound, column not zero), scaled to unit diagonal
    let free: Vec<usize> = (0..n)
        .filter(|&j| !at_bound[j] && col_norm[j] > 0.0)
        .collect();
    let dof = m.saturating_sub(n);
    let s2 = if dof > 0 {
        sum_squares / dof as f64
    } else {
        f64::NAN
    };
    let (covariance, std_error) = covariance(&cols, &col_norm, &free, s2);
    let correlation = correlation(&covariance, &std_error);
    let t = student_t_975(dof.max(1));
    let ci95 = std_error
        .iter()
        .zip(&s.x)
        .map(|(se, x)| se.map(|se| [x - t * se, x + t * se]))
        .collect();
    let unidentified = unidentified(&s.x, bounds, &at_bound, &std_error);
    Ok(Solution {
        x: s.x,
        std_error,
        ci95,
        covariance,
        correlation,
        residual_rms: (sum_squares / m as f64).sqrt(),
        sum_squares,
        evaluations,
        dof,
        at_bound,
        unidentified,
        best_start,
        converged: s.converged,
    })
}

/// The covariance s² (JᵀJ)⁻¹ over the `free` parameters (zero elsewhere), JᵀJ scaled to unit
/// diagonal by the column norms before it is inverted, and the standard errors, its diagonal's
/// roots (none where JᵀJ is singular or s² is not finite).
fn covariance(
    cols: &[Vec<f64>],
    col_norm: &[f64],
    free: &[usize],
    s2: f64,
) -> (Vec<Vec<f64>>, Vec<Option<f64>>) {
    let n = cols.len();
    let k = free.len();
    let mut a = vec![vec![0.0; k]; k];
    for (ia, &i) in free.iter().enumerate() {
        for (ib, &j) in free.iter().enumerate() {
            let dot: f64 = cols[i].iter().zip(&cols[j]).map(|(x, y)| x * y).sum();
            a[ia][ib] = dot / (col_norm[i] * col_norm[j]);
        }
    }
    let inv = invert_spd(&a);
    let mut covariance = vec![vec![0.0; n]; n];
    let mut std_error = vec![None; n];
    if let (Some(inv), true) = (inv, s2.is_finite()) {
        for (ia, &i) in free.iter().enumerate() {
            for (ib, &j) in free.iter().enumerate() {
                covariance[i][j] = s2 * inv[ia][ib] / (col_norm[i] * col_norm[j]);
            }
            let v = covariance[i][i];
            if v.is_finite() && v > 0.0 {
                std_error[i] = Some(v.sqrt());
            }
        }
    }
    (covariance, std_error)
}

/// The correlation matrix, cov_ij/(σ_i σ_j) clamped to [−1, 1], 1 on the diagonal and 0 where a
/// standard error is unknown.
fn correlation(covariance: &[Vec<f64>], std_error: &[Option<f64>]) -> Vec<Vec<f64>> {
    let n = std_error.len();
    let mut correlation = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..n {
            correlation[i][j] = match (std_error[i], std_error[j]) {
                _ if i == j => 1.0,
                (Some(a), Some(b)) => (covariance[i][j] / (a * b)).clamp(-1.0, 1.0),
                _ => 0.0,
            };
        }
    }
    correlation
}

/// The parameters the data do not identify: off their bounds, with no standard error or one over
/// half their range or over their own magnitude.
fn unidentified(
    x: &[f64],
    bounds: &[Bound],
    at_bound: &[bool],
    std_error: &[Option<f64>],
) -> Vec<bool> {
    (0..x.len())
        .map(|j| {
            if at_bound[j] {
                return false;
            }
            match std_error[j] {
                None => true,
                Some(se) => {
                    let range = bounds[j].hi - bounds[j].lo;
                    se > 0.5 * range || (x[j] != 0.0 && se > x[j].abs())
                }
            }
        })
        .collect()
}

#[allow(clippy::needless_range_loop)] // index-form Cholesky reads as the textbook does
/// Inverse of a symmetric positive-definite matrix by Cholesky, None when it is singular to
/// working precision (pivot below 1e-12 of the unit diagonal).
fn invert_spd(a: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let k = a.len();
    let mut l = vec![vec![0.0; k]; k];
    for i in 0..k {
        for j in 0..=i {
            let s: f64 = (0..j).map(|p| l[i][p] * l[j][p]).sum();
            if i == j {
                let d = a[i][i] - s;
                if d.is_nan() || d <= 1e-12 {
                    return None;
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (a[i][j] - s) / l[j][j];
            }
        }
    }
    // columns of L⁻¹, then A⁻¹ = L⁻ᵀ L⁻¹
    let mut li = vec![vec![0.0; k]; k];
    for c in 0..k {
        for i in c..k {
            let s: f64 = (c..i).map(|p| l[i][p] * li[p][c]).sum();
            li[i][c] = if i == c { 1.0 / l[i][i] } else { -s / l[i][i] };
        }
    }
    let mut inv = vec![vec![0.0; k]; k];
    for i in 0..k {
        for j in 0..k {
            inv[i][j] = (i.max(j)..k).map(|p| li[p][i] * li[p][j]).sum();
        }
    }
    Some(inv)
}

/// Two-sided 95 % quantile of Student's t with `dof` degrees of freedom: the tabulated values to
/// 30, the Cornish–Fisher expansion about z = 1.959964 beyond (error < 1e-4 there).
pub fn student_t_975(dof: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    if (1..=30).contains(&dof) {
        return TABLE[dof - 1];
    }
    let z: f64 = 1.959_963_985;
    let v = dof.max(1) as f64;
    z + (z.powi(3) + z) / (4.0 * v)
        + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * v * v)
        + (3.0 * z.powi(7) + 19.0 * z.powi(5) + 17.0 * z.powi(3) - 15.0 * z) / (384.0 * v.powi(3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantile_matches_tables() {
        // tabulated t(0.975): ν = 40 → 2.021, 60 → 2.000, 120 → 1.980
        assert!((student_t_975(40) - 2.021).abs() < 1e-3);
        assert!((student_t_975(60) - 2.000).abs() < 1e-3);
        assert!((student_t_975(120) - 1.980).abs() < 1e-3);
        assert!((student_t_975(1_000_000) - 1.95996).abs() < 1e-4);
    }

    #[test]
    fn linear_regression_errors_match_the_closed_form() {
        // y = 1 + 2x + e, e alternating ±0.1: OLS slope se = s/√Sxx
        let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, x)| 1.0 + 2.0 * x + if i % 2 == 0 { 0.1 } else { -0.1 })
            .collect();
        let res = |p: &[f64], r: &mut [f64]| {
            for ((r, x), y) in r.iter_mut().zip(&x).zip(&y) {
                *r = p[0] + p[1] * x - y;
            }
            Ok(())
        };
        let b = [Bound::new(-10.0, 10.0), Bound::new(-10.0, 10.0)];
        let sol = least_squares(&res, 10, &[0.0, 0.0], &b, &Options::default()).unwrap();
        let n = 10.0;
        let xm = 4.5;
        let ym = y.iter().sum::<f64>() / n;
        let sxx: f64 = x.iter().map(|x| (x - xm).powi(2)).sum();
        let sxy: f64 = x.iter().zip(&y).map(|(x, y)| (x - xm) * (y - ym)).sum();
        let slope = sxy / sxx;
        let icpt = ym - slope * xm;
        let sse: f64 = x
            .iter()
            .zip(&y)
            .map(|(x, y)| (y - icpt - slope * x).powi(2))
            .sum();
        let s = (sse / (n - 2.0)).sqrt();
        assert!((sol.x[1] - slope).abs() < 1e-6);
        assert!((sol.x[0] - icpt).abs() < 1e-6);
        let se_slope = s / sxx.sqrt();
        let se_icpt = s * (1.0 / n + xm * xm / sxx).sqrt();
        assert!((sol.std_error[1].unwrap() / se_slope - 1.0).abs() < 1e-4);
        assert!((sol.std_error[0].unwrap() / se_icpt - 1.0).abs() < 1e-4);
        // corr(intercept, slope) = −x̄ / √(x̄² + Sxx/n)
        let rho = -xm / (xm * xm + sxx / n).sqrt();
        assert!((sol.correlation[0][1] - rho).abs() < 1e-4);
        let ci = sol.ci95[1].unwrap();
        assert!((ci[1] - ci[0] - 2.0 * 2.306 * se_slope).abs() < 1e-5);
    }

    #[test]
    fn no_point_is_evaluated_twice_within_a_start() {
        // Rosenbrock's function as residuals (10 (x₁ − x₀²), 1 − x₀), minimum 0 at (1, 1): every
        // Jacobian is taken at the point the optimiser evaluated last; only the final report at
        // the best point (`finish`, the standard errors) evaluates it once more
        let seen = Mutex::new(Vec::<[u64; 2]>::new());
        let res = |p: &[f64], r: &mut [f64]| {
            seen.lock().unwrap().push([p[0].to_bits(), p[1].to_bits()]);
            r[0] = 10.0 * (p[1] - p[0] * p[0]);
            r[1] = 1.0 - p[0];
            Ok(())
        };
        let b = [Bound::new(-5.0, 5.0), Bound::new(-5.0, 5.0)];
        let opts = Options {
            starts: 1,
            ..Options::default()
        };
        let sol = least_squares(&res, 2, &[-1.2, 1.0], &b, &opts).unwrap();
        assert!((sol.x[0] - 1.0).abs() < 1e-6 && (sol.x[1] - 1.0).abs() < 1e-6);
        let seen = seen.into_inner().unwrap();
        assert_eq!(seen.len(), sol.evaluations);
        let mut sorted = seen.clone();
        sorted.sort_unstable();
        sorted.dedup();
        // the first evaluation is the start's check, repeated by the optimiser's own first call
        assert!(
            seen.len() - sorted.len() <= 2,
            "{} evaluations at {} distinct points",
            seen.len(),
            sorted.len()
        );
    }

    #[test]
    fn a_parameter_the_residual_ignores_is_unidentified() {
        let res = |p: &[f64], r: &mut [f64]| {
            for (i, r) in r.iter_mut().enumerate() {
                *r = p[0] - 3.0 + 0.01 * (i as f64 - 2.0);
            }
            Ok(())
        };
        let b = [Bound::new(0.0, 10.0), Bound::new(0.0, 10.0)];
        let sol = least_squares(&res, 5, &[1.0, 5.0], &b, &Options::default()).unwrap();
        assert!((sol.x[0] - 3.0).abs() < 1e-6);
        assert!(!sol.unidentified[0] && sol.unidentified[1]);
    }

    #[test]
    fn flat_and_ill_posed_problems_are_refused() {
        let flat = |_: &[f64], r: &mut [f64]| {
            r.fill(1.0);
            Ok(())
        };
        let b = [Bound::new(0.0, 1.0)];
        assert_eq!(
            least_squares(&flat, 3, &[0.5], &b, &Options::default()),
            Err(FitError::Flat)
        );
        assert!(matches!(
            least_squares(&flat, 0, &[0.5], &b, &Options::default()),
            Err(FitError::TooFewPoints { .. })
        ));
        assert!(matches!(
            least_squares(
                &flat,
                3,
                &[0.5],
                &[Bound::new(1.0, 0.0)],
                &Options::default()
            ),
            Err(FitError::BadBounds { index: 0, .. })
        ));
        let fails = |_: &[f64], _: &mut [f64]| Err("no".to_string());
        assert_eq!(
            least_squares(&fails, 3, &[0.5], &b, &Options::default()),
            Err(FitError::Start("no".into()))
        );
    }

    #[test]
    fn several_starts_escape_a_local_minimum() {
        // r = (x² − 4)·(x − 3)·0.1 + small: minima at x = −2, 2 and 3; from x0 = −3 a single start
        // stops at −2, the data (r(x) = (x − 2.5)·sin-free) favour 2.5
        let res = |p: &[f64], r: &mut [f64]| {
            let x = p[0];
            r[0] = (x + 2.0).powi(2) * (x - 2.5);
            r[1] = 0.5 * (x - 2.5);
            Ok(())
        };
        let b = [Bound::new(-4.0, 4.0)];
        let mut o = Options {
            starts: 8,
            seed: 3,
            ..Options::default()
        };
        let sol = least_squares(&res, 2, &[-2.2], &b, &o).unwrap();
        assert!((sol.x[0] - 2.5).abs() < 1e-6, "{:?}", sol.x);
        o.starts = 1;
        let one = least_squares(&res, 2, &[-2.2], &b, &o).unwrap();
        assert!(one.sum_squares >= sol.sum_squares);
    }
}
