//! Self-sensing: the stroke estimated from the actuator's terminal resistance through a calibration
//! taken from an open-loop run. Either sign of dR/dstroke works: the line's slope may be negative,
//! and the table is sorted by resistance whichever way the stroke then goes.

use crate::error::{Error, Result};
use crate::sim::Sample;

/// A map from terminal resistance (Ω) to stroke (m).
#[derive(Debug, Clone, PartialEq)]
pub enum Calibration {
    /// stroke = intercept + slope · R (slope m/Ω, intercept m): a least-squares line.
    Line { slope: f64, intercept: f64 },
    /// Piecewise-linear through (R, stroke) points with strictly increasing R, held at the ends.
    Table { points: Vec<(f64, f64)> },
}

impl Calibration {
    /// The estimated stroke at resistance r, m.
    pub fn stroke(&self, r: f64) -> f64 {
        match self {
            Calibration::Line { slope, intercept } => intercept + slope * r,
            Calibration::Table { points } => {
                let (first, last) = (points[0], points[points.len() - 1]);
                if points.len() == 1 || r <= first.0 {
                    return first.1;
                }
                if r >= last.0 {
                    return last.1;
                }
                let k = points.partition_point(|p| p.0 <= r);
                let ((r0, x0), (r1, x1)) = (points[k - 1], points[k]);
                x0 + (x1 - x0) * (r - r0) / (r1 - r0)
            }
        }
    }

    /// The least-squares line of stroke on resistance through the samples of an open-loop run,
    /// stroke = x̄ + (S_rx/S_rr)(R − R̄); refused when the resistance does not vary.
    pub fn fit_line(samples: &[Sample]) -> Result<Calibration> {
        let n = samples.len() as f64;
        if samples.len() < 2 {
            return Err(Error::Input(
                "a calibration line needs at least two samples".into(),
            ));
        }
        let rm = samples.iter().map(|s| s.resistance).sum::<f64>() / n;
        let xm = samples.iter().map(|s| s.stroke).sum::<f64>() / n;
        let (mut srr, mut srx) = (0.0, 0.0);
        for s in samples {
            srr += (s.resistance - rm).powi(2);
            srx += (s.resistance - rm) * (s.stroke - xm);
        }
        if !(srr > 1e-30 * rm * rm * n) {
            return Err(Error::Input(
                "the calibration run's resistance does not vary: it cannot tell the stroke".into(),
            ));
        }
        let slope = srx / srr;
        Ok(Calibration::Line {
            slope,
            intercept: xm - slope * rm,
        })
    }

    /// A table from the heating branch of an open-loop run (the samples up to the largest stroke):
    /// the resistance range split into `bins` equal intervals, each point the mean (R, stroke) of the
    /// samples in one interval (empty intervals skipped). Works for a resistance that rises or falls
    /// with the stroke, provided it is monotonic along the branch.
    pub fn table_from_run(samples: &[Sample], bins: usize) -> Result<Calibration> {
        if bins < 2 {
            return Err(Error::Input(
                "a calibration table needs at least 2 bins".into(),
            ));
        }
        let peak = samples
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.stroke.total_cmp(&b.1.stroke))
            .map(|(j, _)| j)
            .ok_or_else(|| Error::Input("the calibration run has no samples".into()))?;
        let branch = &samples[..=peak];
        let lo = branch
            .iter()
            .map(|s| s.resistance)
            .fold(f64::INFINITY, f64::min);
        let hi = branch
            .iter()
            .map(|s| s.resistance)
            .fold(f64::NEG_INFINITY, f64::max);
        if !(hi > lo) {
            return Err(Error::Input(
                "the calibration run's resistance does not vary: it cannot tell the stroke".into(),
            ));
        }
        let mut sums = vec![(0.0, 0.0, 0usize); bins];
        for s in branch {
            let j = (((s.resistance - lo) / (hi - lo)) * bins as f64).floor() as usize;
            let b = &mut sums[j.min(bins - 1)];
            b.0 += s.resistance;
            b.1 += s.stroke;
            b.2 += 1;
        }
        let points: Vec<(f64, f64)> = sums
            .into_iter()
            .filter(|b| b.2 > 0)
            .map(|b| (b.0 / b.2 as f64, b.1 / b.2 as f64))
            .collect();
        Calibration::table(points)
    }

    /// A table given as (R, stroke) points: finite, R strictly increasing.
    pub fn table(points: Vec<(f64, f64)>) -> Result<Calibration> {
        if points.is_empty() {
            return Err(Error::Input(
                "control.calibration: the table has no points".into(),
            ));
        }
        for (j, p) in points.iter().enumerate() {
            if !(p.0.is_finite() && p.1.is_finite()) {
                return Err(Error::Input(format!(
                    "control.calibration: point {j} ({}, {}) is not finite",
                    p.0, p.1
                )));
            }
            if j > 0 && p.0 <= points[j - 1].0 {
                return Err(Error::Input(format!(
                    "control.calibration: resistances must increase strictly: point {j} at {} Ω follows {} Ω",
                    p.0,
                    points[j - 1].0
                )));
            }
        }
        Ok(Calibration::Table { points })
    }

    /// Refuses a non-finite line or a malformed table.
    pub fn validate(&self) -> Result<()> {
        match self {
            Calibration::Line { slope, intercept } => {
                if slope.is_finite() && intercept.is_finite() && *slope != 0.0 {
                    Ok(())
                } else {
                    Err(Error::Input(format!(
                        "control.calibration: the line needs a finite, non-zero slope and a finite intercept, found slope {slope} m/Ω, intercept {intercept} m"
                    )))
                }
            }
            Calibration::Table { points } => Calibration::table(points.clone()).map(|_| ()),
        }
    }
}
