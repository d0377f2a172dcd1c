//! Calibration problems behind `smasim fit`: measured data against the simulator, through the one
//! optimiser [`smasim_core::fit`] (bounded Levenberg–Marquardt, several starts).
//!
//! - [`isobaric`]: isobaric thermal cycles (a wire under a dead weight, its temperature prescribed
//!   along the measured path), one strain offset per file, the material parameters in a table of
//!   [`Param`] handles ([`ISOBARIC_PARAMS`] plus any the caller adds).
//! - [`trace`]: any numeric configuration keys against measured trace columns, through full
//!   simulations driven by the measured current, voltage or temperature (`fit thermal` is this
//!   with the cooling and resistivity keys, [`thermal_keys`]).
//!
//! The model is always the full simulator, so a new material law or key slots in without change here.

use crate::config::key;
use crate::config::{key_doc, Config, KeyKind};
pub use crate::config::{parse_fit_table, FitCovariance};
use crate::data::{DataError, Dataset, Quantity};
use crate::model::constitutive::{StressStrainLaw, Sublayers};
use crate::model::drive::{Drive, Source, Supply};
use crate::model::load::Load;
use crate::param::Param;
use crate::scenario::Scenario;
use crate::sim::{simulate, Sample};
use crate::units::{fmt_num, Dimension};
use smasim_core::fit::{least_squares_observed, Bound, FitError, Options, Solution};
use std::time::Instant;

/// The material parameters an isobaric fit varies by default under the transformation-strain law
/// (`[simulation] sublayers = "transformation"`, the Flexinol presets' default, PHYSICS §3.6), where
/// an isobaric cycle is ε = c(ξ) σ + ξ H(σ) + offset: the transformation temperatures (so the band
/// widths), the stress slopes (the finish/start boundaries' own slopes, `[material] stress_slope_austenite_finish` and
/// `[material] stress_slope_martensite_start`, join by name: a band that widens with stress, PHYSICS §2.1), and H(σ) = H_sat (1 − exp(−σ/σ_H)) through H_sat and σ_H (σ_H needs
/// stresses below about 3 σ_H, where H has not saturated, else it is reported unidentified).
///
/// The reference stress σ_ref is not fitted: the temperatures enter only as T − (σ − σ_ref)/C, so
/// moving σ_ref by δ and A_s, A_f by δ/C_A, M_s, M_f by δ/C_M leaves every isobaric curve unchanged
/// at every stress; it stays at the configuration's value and the fitted temperatures hold at it.
/// Moduli join with `moduli`; any other [`Param`] by name.
pub const ISOBARIC_PARAMS: &[Param] = &[
    Param::AusteniteStart,
    Param::AusteniteFinish,
    Param::MartensiteStart,
    Param::MartensiteFinish,
    Param::StressSlopeAustenite,
    Param::StressSlopeMartensite,
    Param::TransformationStrainMax,
    Param::OrientationStress,
];

/// The isobaric parameters under the sublayer laws (`series`, `parallel`: LGH97's model), where the
/// martensite's strain is the trilinear curve's with its transformation strain ε_L.
pub const ISOBARIC_PARAMS_SUBLAYERS: &[Param] = &[
    Param::AusteniteStart,
    Param::AusteniteFinish,
    Param::MartensiteStart,
    Param::MartensiteFinish,
    Param::StressSlopeAustenite,
    Param::StressSlopeMartensite,
    Param::TransformationStrain,
];

/// The default isobaric parameters of a law: [`ISOBARIC_PARAMS`] for the transformation-strain
/// law, [`ISOBARIC_PARAMS_SUBLAYERS`] for the others.
pub fn isobaric_params(law: Sublayers) -> &'static [Param] {
    if law.carries_transformation_strain() {
        ISOBARIC_PARAMS
    } else {
        ISOBARIC_PARAMS_SUBLAYERS
    }
}

/// The parameters that need cycles at two or more stresses: the slopes, and σ_H (at one stress
/// only H(σ) itself is seen, which H_sat already gives).
const MULTI_STRESS: &[Param] = &[
    Param::StressSlopeAustenite,
    Param::StressSlopeMartensite,
    Param::StressSlopeAusteniteFinish,
    Param::StressSlopeMartensiteStart,
    Param::OrientationStress,
];

/// The moduli an isobaric fit adds on request (identifiable only with several stresses).
pub const ISOBARIC_MODULI: &[Param] = &[Param::AusteniteModulus, Param::MartensiteModulus];

/// Why a calibration failed: bad data (file, line, column) or the fit itself.
#[derive(Debug, thiserror::Error)]
pub enum CalibrationError {
    #[error(transparent)]
    Data(#[from] DataError),
    #[error("{0}")]
    Input(String),
    #[error("the fit failed: {0}")]
    Fit(#[from] FitError),
}

impl From<CalibrationError> for crate::Error {
    fn from(e: CalibrationError) -> Self {
        match e {
            CalibrationError::Data(d) => d.into(),
            CalibrationError::Input(m) => crate::Error::Input(m),
            CalibrationError::Fit(
                f @ (FitError::Flat
                | FitError::TooFewPoints { .. }
                | FitError::Start(_)
                | FitError::BadBounds { .. }
                | FitError::NoParameters),
            ) => crate::Error::Input(format!("the fit failed: {f}")),
            CalibrationError::Fit(f) => crate::Error::Run(format!("the fit failed: {f}")),
        }
    }
}

/// One fitted quantity: a configuration key (or a per-file offset, which is not one).
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    /// Configuration key (`[material] austenite_start`) or `offset[FILE]`.
    pub key: String,
    pub dimension: Dimension,
    /// SI unit ("" for a pure number).
    pub unit: String,
    pub value: f64,
    pub start: f64,
    pub bound: Bound,
    pub std_error: Option<f64>,
    pub ci95: Option<[f64; 2]>,
    pub unidentified: bool,
    pub at_bound: bool,
    /// Whether the key goes into a configuration fragment (offsets do not).
    pub is_config_key: bool,
}

/// One measured series against the fitted model, for the report and the plots.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesFit {
    /// File and column (`rig-150.csv: strain`).
    pub label: String,
    pub quantity: Quantity,
    /// The abscissa of the plot (temperature for isobaric cycles, time for traces), SI.
    pub x: Vec<f64>,
    pub x_quantity: Quantity,
    pub measured: Vec<f64>,
    /// The fitted model at the same points (offset applied).
    pub model: Vec<f64>,
    /// RMS of model − measured, SI units of the quantity.
    pub residual_rms: f64,
}

/// A finished calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    pub parameters: Vec<Fitted>,
    pub solution: Solution,
    pub series: Vec<SeriesFit>,
    /// Wall time of the fit, s.
    pub elapsed_s: f64,
    /// The residuals are in the data's units (one kind of column) or scaled by each column's
    /// spread (several); the report says which.
    pub scaled: bool,
}

impl Calibration {
    /// The fitted configuration keys with their SI values.
    pub fn config_values(&self) -> Vec<(String, f64)> {
        self.parameters
            .iter()
            .filter(|p| p.is_config_key)
            .map(|p| (p.key.clone(), p.value))
            .collect()
    }

    /// The covariance restricted to the configuration keys (rows in [`Self::config_values`]'s order).
    pub fn config_covariance(&self) -> Vec<Vec<f64>> {
        let idx: Vec<usize> = (0..self.parameters.len())
            .filter(|&i| self.parameters[i].is_config_key)
            .collect();
        idx.iter()
            .map(|&i| {
                idx.iter()
                    .map(|&j| self.solution.covariance[i][j])
                    .collect()
            })
            .collect()
    }
}

/// A requested parameter: a key and optional search bounds (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    pub key: String,
    pub bound: Option<Bound>,
}

impl Request {
    /// `KEY` or `KEY=LOW..HIGH` with the bounds in the key's units (`austenite_start` of `[material]` as `KEY=60C..80C`
    /// or plain SI numbers).
    pub fn parse(text: &str) -> Result<Request, CalibrationError> {
        let (key, range) = match text.split_once('=') {
            Some((k, r)) => (k.trim(), Some(r.trim())),
            None => (text.trim(), None),
        };
        let dim = key_dimension(key)?;
        let bound = match range {
            None => None,
            Some(r) => {
                let Some((lo, hi)) = r.split_once("..") else {
                    return Err(CalibrationError::Input(format!(
                        "--param `{text}`: expected KEY or KEY=LOW..HIGH (e.g. {key}=0.5..2)"
                    )));
                };
                let q = |s: &str| -> Result<f64, CalibrationError> {
                    crate::units::parse(s.trim(), dim)
                        .map(|p| p.value)
                        .map_err(|e| {
                            CalibrationError::Input(format!("--param `{text}`: `{s}`: {e}"))
                        })
                };
                let b = Bound::new(q(lo)?, q(hi)?);
                if b.lo >= b.hi || b.lo.is_nan() || b.hi.is_nan() {
                    return Err(CalibrationError::Input(format!(
                        "--param `{text}`: LOW must be below HIGH"
                    )));
                }
                Some(b)
            }
        };
        Ok(Request {
            key: canonical_key(key),
            bound,
        })
    }
}

fn canonical_key(key: &str) -> String {
    match key.strip_prefix("wire.") {
        Some(r) => format!("actuator.{r}"),
        None => key.to_string(),
    }
}

/// The dimension of a numeric configuration key; an error for any other key.
pub fn key_dimension(key: &str) -> Result<Dimension, CalibrationError> {
    let k = canonical_key(key);
    match key_doc(&k).map(|d| d.kind) {
        Some(KeyKind::Quantity(d)) => Ok(d),
        Some(_) => Err(CalibrationError::Input(format!(
            "--param `{key}`: not a numeric key with a unit, so it cannot be fitted"
        ))),
        None => Err(CalibrationError::Input(format!(
            "--param `{key}`: unknown configuration key (docs/CONFIG.md lists them)"
        ))),
    }
}

/// Refuses a fit of `n` parameters to no more than `n` data points; `file` names the data.
pub(super) fn require_more_points(file: &str, m: usize, n: usize) -> Result<(), CalibrationError> {
    if m <= n {
        return Err(DataError::file(
            file,
            None,
            format!("{m} data points for {n} parameters: a fit needs more points than parameters"),
        )
        .into());
    }
    Ok(())
}

/// The default search box around a start value: ±40 K for a temperature, a factor of 3 either
/// way for anything else (a fraction stays within 0..1).
pub fn default_bound(dim: Dimension, start: f64) -> Bound {
    match dim {
        Dimension::Temperature => Bound::new((start - 40.0).max(1.0), start + 40.0),
        _ if start > 0.0 => {
            let hi = if dim == Dimension::Dimensionless && start < 1.0 {
                (3.0 * start).min(1.0)
            } else {
                3.0 * start
            };
            Bound::new(start / 3.0, hi)
        }
        _ if start < 0.0 => Bound::new(3.0 * start, start / 3.0),
        _ => Bound::new(0.0, 1.0),
    }
}

/// Ordered pairs (low, high) that the material refuses reversed (A_s < A_f, M_f < M_s).
const ORDERED: &[(&str, &str)] = &[
    (
        key::material::austenite_start.as_str(),
        key::material::austenite_finish.as_str(),
    ),
    (
        key::material::martensite_finish.as_str(),
        key::material::martensite_start.as_str(),
    ),
];

/// The search runs in variables u where the high member of an ordered pair, when both are fitted,
/// is its band width above the low one (u_h = x_h − x_l > 0), so that no step can reverse the
/// pair; the report is in the keys' own x = A·u.
#[derive(Debug, Clone, Default)]
struct Pairs(Vec<(usize, usize)>);

impl Pairs {
    /// The pairs among `keys`; with explicit bounds on either member the pair is left alone
    /// (the caller's box then has to keep the order).
    fn find(keys: &[String], explicit: &[bool]) -> Pairs {
        let mut v = Vec::new();
        for (lo_k, hi_k) in ORDERED {
            if let (Some(l), Some(h)) = (
                keys.iter().position(|k| k == lo_k),
                keys.iter().position(|k| k == hi_k),
            ) {
                if !explicit[l] && !explicit[h] {
                    v.push((l, h));
                }
            }
        }
        Pairs(v)
    }

    fn external(&self, u: &[f64]) -> Vec<f64> {
        let mut x = u.to_vec();
        for &(l, h) in &self.0 {
            x[h] = u[l] + u[h];
        }
        x
    }

    /// Starts and boxes in u: a width from 0.5 K to three times the start width plus 40 K.
    fn internal(&self, x: &[f64], bounds: &[Bound]) -> (Vec<f64>, Vec<Bound>) {
        let mut u = x.to_vec();
        let mut b = bounds.to_vec();
        for &(l, h) in &self.0 {
            let w = x[h] - x[l];
            u[h] = w;
            b[h] = Bound::new(0.5_f64.min(0.5 * w), 3.0 * w + 40.0);
        }
        (u, b)
    }

    /// The solution in the keys' own variables: x = A·u, covariance A·C·Aᵀ, and the standard
    /// errors, intervals and correlations from it.
    #[allow(clippy::needless_range_loop)] // matrix products read best by index
    fn externalize(&self, mut sol: Solution) -> Solution {
        if self.0.is_empty() {
            return sol;
        }
        let n = sol.x.len();
        let mut a = vec![vec![0.0; n]; n];
        for (i, row) in a.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        for &(l, h) in &self.0 {
            a[h][l] = 1.0;
        }
        let c = &sol.covariance;
        let mut ac = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..n {
                ac[i][j] = (0..n).map(|k| a[i][k] * c[k][j]).sum();
            }
        }
        let mut cov = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..n {
                cov[i][j] = (0..n).map(|k| ac[i][k] * a[j][k]).sum();
            }
        }
        let defined: Vec<bool> = sol.std_error.iter().map(Option::is_some).collect();
        let x = self.external(&sol.x);
        let t = smasim_core::fit::student_t_975(sol.dof.max(1));
        let mut se = vec![None; n];
        for i in 0..n {
            let ok = (0..n).all(|k| a[i][k] == 0.0 || defined[k]);
            if ok && cov[i][i] > 0.0 {
                se[i] = Some(cov[i][i].sqrt());
            }
        }
        for &(l, h) in &self.0 {
            sol.unidentified[h] = sol.unidentified[h] || sol.unidentified[l];
        }
        let mut corr = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..n {
                corr[i][j] = match (se[i], se[j]) {
                    _ if i == j => 1.0,
                    (Some(a), Some(b)) => (cov[i][j] / (a * b)).clamp(-1.0, 1.0),
                    _ => 0.0,
                };
            }
        }
        sol.ci95 = se
            .iter()
            .zip(&x)
            .map(|(s, x)| s.map(|s| [x - t * s, x + t * s]))
            .collect();
        sol.std_error = se;
        sol.covariance = cov;
        sol.correlation = corr;
        sol.x = x;
        sol
    }
}

/// Most optimiser starts of one fit (`--starts`): each is a full search of its own.
pub const MAX_STARTS: u32 = 64;

/// How hard to search and whom to tell.
pub struct Settings<'a> {
    pub options: Options,
    /// Told the running count of model evaluations.
    pub observe: &'a (dyn Fn(usize) + Sync),
}

impl Default for Settings<'_> {
    fn default() -> Self {
        Settings {
            options: Options {
                starts: 3,
                relative_step: 1e-4,
                tolerance: 1e-8,
                max_evaluations: 600,
                ..Options::default()
            },
            observe: &|_| {},
        }
    }
}

mod cycles;
mod fragment;
mod traces;

pub use cycles::*;
pub use fragment::*;
pub use traces::*;
