//! Prediction bands (`simulate --samples N`, Python's `Scenario.bands`): parameter sets drawn from
//! the covariance a fitted fragment carries (multivariate normal, x = x̂ + L·z with L Lᵀ = Σ by
//! Cholesky and z standard normal from `smasim_core::random::Normal`, seeded), each simulated (rayon), and the 5 % and 95 % quantiles
//! of every trace column at every row and of every summary figure.

use rayon::prelude::*;
use smasim_config::calibrate::FitCovariance;
use smasim_config::key;
use smasim_config::Config;
use smasim_core::scenario::Scenario;
use smasim_core::Error;

/// One sample's trace, row after row in one buffer, and its column count.
type SampleTrace = (Vec<f64>, usize);

/// The quantiles the bands report.
pub const QUANTILES: [f64; 2] = [0.05, 0.95];

/// The memory the drawn traces may take: every sample's trace is held until the quantiles of each
/// row are taken (8 bytes a value).
pub const MAX_BAND_BYTES: usize = 1_000_000_000;

/// Most parameter sets one band draws (`--samples`).
pub const MAX_SAMPLES: usize = 100_000;

/// What the bands are drawn from: the configuration the fitted keys are set on, the nominal
/// scenario (its name), and the fitted keys' covariance.
pub struct BandRequest<'a> {
    pub config: &'a Config,
    pub scenario: &'a Scenario,
    pub covariance: Option<&'a FitCovariance>,
    /// Parameter sets to draw (at least 2).
    pub samples: usize,
    pub seed: u64,
    /// Values in the nominal trace (rows × columns): bounds the memory up front.
    pub cells: usize,
}

pub struct Bands {
    /// Drawn parameter sets that simulated.
    pub used: usize,
    /// Drawn sets the configuration refused or whose run failed.
    pub rejected: usize,
    pub keys: Vec<String>,
    /// rows × columns of the trace: (p05, p95).
    pub trace: Vec<Vec<(f64, f64)>>,
    /// Summary figure → (p05, p95).
    pub summary: Vec<(String, f64, f64)>,
}

/// Lower-triangular L with L Lᵀ = Σ; a direction of zero variance (a key without a standard
/// error) gets a zero column instead of failing.
#[allow(clippy::needless_range_loop)] // the textbook's index form
fn cholesky(a: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = a.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = a[i][i] - s;
                l[i][i] = if d > 1e-300 { d.sqrt() } else { 0.0 };
            } else if l[j][j] > 0.0 {
                l[i][j] = (a[i][j] - s) / l[j][j];
            }
        }
    }
    l
}

/// The q-quantile of sorted values (linear between order statistics).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Refuses up front a sample count whose traces (`cells` values each: rows × columns of the
/// nominal trace) would not fit in [`MAX_BAND_BYTES`].
pub fn check_memory(n: usize, cells: usize) -> Result<(), Error> {
    let per_sample = cells.max(1) * std::mem::size_of::<f64>();
    let need = n.saturating_mul(per_sample);
    if need > MAX_BAND_BYTES {
        let fits = MAX_BAND_BYTES / per_sample;
        return Err(Error::Input(format!(
            "--samples {n}: the bands hold every sample's trace ({cells} values, {} kB each), {} MB \
             in all, above the {} MB allowed; give at most {fits} samples, or fewer trace rows (a \
             longer {output_interval})",
            per_sample / 1000,
            need / 1_000_000,
            MAX_BAND_BYTES / 1_000_000
        , output_interval = key::simulation::output_interval)));
    }
    Ok(())
}

/// Draws, simulates and takes the quantiles.
pub fn run(req: &BandRequest) -> Result<Bands, Error> {
    let n = req.samples;
    if n < 2 {
        return Err(Error::Input(format!(
            "--samples {n}: a band needs at least 2 samples"
        )));
    }
    if n > MAX_SAMPLES {
        return Err(Error::Input(format!(
            "--samples {n}: at most {MAX_SAMPLES} are drawn"
        )));
    }
    check_memory(n, req.cells)?;
    let cov = req
        .covariance
        .filter(|c| !c.covariance.is_empty())
        .ok_or_else(|| {
            Error::Input(
                "--samples needs the covariance of fitted keys: give a fragment written by `smasim fit --write FILE` with --with FILE".into(),
            )
        })?;
    let mean: Vec<f64> = cov
        .keys
        .iter()
        .map(|k| {
            req.config.get_number(k).ok_or_else(|| {
                Error::Input(format!(
                    "{}: the fitted key `{k}` has no value in the configuration",
                    cov.file
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    let l = cholesky(&cov.covariance);
    let antagonist = req.scenario.antagonist.is_some();
    let runs: Vec<Option<(SampleTrace, serde_json::Value)>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let mut rng = smasim_core::random::Normal::with_seed(
                req.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ i as u64,
            );
            let z: Vec<f64> = (0..mean.len()).map(|_| rng.standard()).collect();
            let mut cfg = req.config.clone();
            for (j, (k, m)) in cov.keys.iter().zip(&mean).enumerate() {
                let x = m + (0..=j).map(|c| l[j][c] * z[c]).sum::<f64>();
                cfg.set_number(k, x).ok()?;
            }
            let mut sc = cfg.build().ok()?.scenario;
            sc.name = req.scenario.name.clone();
            let out = smasim_core::sim::simulate(&sc).ok()?;
            // one flat buffer a sample, row after row
            let cols = out
                .samples
                .first()
                .map_or(0, |s| smasim_core::trace::row(s, antagonist).len());
            let mut rows = Vec::with_capacity(out.samples.len() * cols);
            for s in &out.samples {
                rows.extend(smasim_core::trace::row(s, antagonist));
            }
            let summary = serde_json::to_value(&out.summary).ok()?;
            Some(((rows, cols), summary))
        })
        .collect();
    let ok: Vec<_> = runs.into_iter().flatten().collect();
    let rejected = n - ok.len();
    if ok.len() < 2 {
        return Err(Error::Run(format!(
            "--samples: only {} of {n} drawn parameter sets simulated; the covariance may be too wide for the configuration",
            ok.len()
        )));
    }
    Ok(Bands {
        used: ok.len(),
        rejected,
        keys: cov.keys.clone(),
        trace: trace_quantiles(&ok),
        summary: summary_quantiles(&ok),
    })
}

/// The quantiles of every trace column at every row the samples share.
fn trace_quantiles(ok: &[(SampleTrace, serde_json::Value)]) -> Vec<Vec<(f64, f64)>> {
    let cols = ok[0].0 .1;
    let rows = ok
        .iter()
        .map(|((t, c), _)| if *c == cols { t.len() / cols.max(1) } else { 0 })
        .min()
        .unwrap_or(0);
    (0..rows)
        .map(|r| {
            (0..cols)
                .map(|c| {
                    let mut v: Vec<f64> = ok.iter().map(|((t, _), _)| t[r * cols + c]).collect();
                    v.sort_by(f64::total_cmp);
                    (quantile(&v, QUANTILES[0]), quantile(&v, QUANTILES[1]))
                })
                .collect()
        })
        .collect()
}

/// The quantiles of the summary's physical figures (not the integrator's counts and self-checks).
fn summary_quantiles(ok: &[(SampleTrace, serde_json::Value)]) -> Vec<(String, f64, f64)> {
    let mut summary = Vec::new();
    if let serde_json::Value::Object(first) = &ok[0].1 {
        for (k, v) in first {
            let bookkeeping = k == "wall_time_s"
                || k.ends_with("steps")
                || k.ends_with("evaluations")
                || k.ends_with("_error");
            if !v.is_number() || bookkeeping {
                continue;
            }
            let mut vals: Vec<f64> = ok
                .iter()
                .filter_map(|(_, s)| s.get(k).and_then(serde_json::Value::as_f64))
                .filter(|x| x.is_finite())
                .collect();
            if vals.len() < 2 {
                continue;
            }
            vals.sort_by(f64::total_cmp);
            summary.push((
                k.clone(),
                quantile(&vals, QUANTILES[0]),
                quantile(&vals, QUANTILES[1]),
            ));
        }
    }
    summary
}

impl Bands {
    /// bands.csv's header: time, then each trace column's 5 % and 95 % quantiles.
    pub fn header(trace_header: &[&str]) -> Vec<String> {
        let mut h: Vec<String> = vec!["time_s".into()];
        for c in &trace_header[1..] {
            h.push(format!("{c}_p05"));
            h.push(format!("{c}_p95"));
        }
        h
    }

    /// bands.csv's rows, in [`Bands::header`]'s order.
    pub fn rows(&self) -> impl Iterator<Item = Vec<f64>> + '_ {
        self.trace.iter().map(|r| {
            let mut v = vec![r[0].0];
            for (lo, hi) in &r[1..] {
                v.push(*lo);
                v.push(*hi);
            }
            v
        })
    }

    /// `{"samples", "rejected", "keys", "quantiles", "figures": {name: [p05, p95]}}`, the "band"
    /// of summary.json.
    pub fn summary_json(&self) -> serde_json::Value {
        let figures: serde_json::Map<String, serde_json::Value> = self
            .summary
            .iter()
            .map(|(k, lo, hi)| (k.clone(), serde_json::json!([lo, hi])))
            .collect();
        serde_json::json!({
            "samples": self.used,
            "rejected": self.rejected,
            "keys": self.keys,
            "quantiles": QUANTILES,
            "figures": figures,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_reproduces_a_covariance() {
        // Σ = [[4, 2], [2, 3]]: L = [[2, 0], [1, √2]] by hand
        let l = cholesky(&[vec![4.0, 2.0], vec![2.0, 3.0]]);
        assert_eq!(l[0], vec![2.0, 0.0]);
        assert!((l[1][0] - 1.0).abs() < 1e-15);
        assert!((l[1][1] - 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn quantiles_interpolate_order_statistics() {
        let v: Vec<f64> = (0..=20).map(f64::from).collect();
        assert_eq!(quantile(&v, 0.05), 1.0);
        assert_eq!(quantile(&v, 0.95), 19.0);
        assert_eq!(quantile(&[0.0, 1.0], 0.25), 0.25);
    }
}
