//! Scalar results of a run: peaks, rise and fall times, energy and the energy-balance residual.

use super::{dopri::Stats, Sample, System, N};
use crate::model::drive::Drive;
use crate::model::load::Load;
use crate::model::thermal::ZERO_CELSIUS;

#[allow(non_snake_case)]
/// What `summary.json` reports (SI; temperatures in °C where the name says so).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    pub peak_temperature_C: f64,
    pub max_stroke_m: f64,
    /// From the drive's first rise until the stroke (the force, for a blocked output) first reaches 90 % of its maximum, s.
    pub rise_time_s: Option<f64>,
    /// From the drive's last fall until the stroke (force) is back under 10 % of its maximum, s.
    pub fall_time_s: Option<f64>,
    pub peak_force_N: f64,
    pub min_martensite_fraction: f64,
    /// Electrical energy in, J.
    pub energy_J: f64,
    /// Heat lost to the surroundings, J.
    pub heat_lost_J: f64,
    /// |E_in − (sensible + latent + lost)| / E_in (0 when no energy went in).
    pub energy_balance_error: f64,
    pub steps: u64,
    pub rejected_steps: u64,
    pub rhs_evaluations: u64,
    pub wall_time_s: f64,
}

/// First time at or after `after` at which `value` reaches `level` (`rising`: from below, else from
/// above), linearly interpolated between the samples around the crossing.
fn first_crossing(
    samples: &[Sample],
    value: impl Fn(&Sample) -> f64,
    level: f64,
    after: f64,
    rising: bool,
) -> Option<f64> {
    let sign = if rising { 1.0 } else { -1.0 };
    let mut prev: Option<(f64, f64)> = None;
    for s in samples.iter().filter(|s| s.time >= after) {
        let v = value(s);
        let reached = if rising { v >= level } else { v < level };
        if reached {
            return Some(match prev {
                Some((tp, vp)) if sign * (v - vp) > 0.0 => {
                    tp + (level - vp) / (v - vp) * (s.time - tp)
                }
                _ => s.time,
            });
        }
        prev = Some((s.time, v));
    }
    None
}

/// Builds the summary of a finished run.
#[allow(clippy::too_many_arguments)]
pub(crate) fn summarize(
    samples: &[Sample],
    drive: &Drive,
    duration: f64,
    stats: Stats,
    wall: f64,
    sys: &System,
    y0: &[f64; N],
    y_end: &[f64; N],
) -> Summary {
    let peak_t = samples
        .iter()
        .map(|s| s.temperature)
        .fold(f64::MIN, f64::max);
    let blocked = matches!(sys.load, Load::Blocked);
    let metric = |s: &Sample| {
        if blocked {
            s.force - samples[0].force
        } else {
            s.stroke
        }
    };
    let max_metric = samples.iter().map(metric).fold(0.0, f64::max);
    let max_stroke = samples.iter().map(|s| s.stroke).fold(0.0, f64::max);
    let peak_force = samples.iter().map(|s| s.force).fold(f64::MIN, f64::max);
    let rise = drive.first_rise(duration).and_then(|t0| {
        (max_metric > 0.0)
            .then(|| first_crossing(samples, metric, 0.9 * max_metric, t0, true).map(|t| t - t0))
            .flatten()
    });
    let fall = drive.last_fall(duration).and_then(|t0| {
        (max_metric > 0.0)
            .then(|| first_crossing(samples, metric, 0.1 * max_metric, t0, false).map(|t| t - t0))
            .flatten()
    });
    // energy balance: E_in = Σ m c_p ΔT − Σ m ΔH Δξ + Q_lost
    let m = &sys.material;
    let mut stored = 0.0;
    for (k, u) in sys.units.iter().enumerate() {
        let mass = u.fibers * u.segment_mass;
        stored += mass * m.specific_heat * (y_end[2 * k] - y0[2 * k])
            - mass * m.latent_heat * (y_end[2 * k + 1] - y0[2 * k + 1]);
    }
    let e_in = y_end[4];
    let balance = if e_in > 0.0 {
        (e_in - stored - y_end[5]).abs() / e_in
    } else {
        0.0
    };
    Summary {
        peak_temperature_C: peak_t - ZERO_CELSIUS,
        max_stroke_m: max_stroke,
        rise_time_s: rise,
        fall_time_s: fall,
        peak_force_N: peak_force,
        min_martensite_fraction: samples
            .iter()
            .map(|s| s.martensite_fraction)
            .fold(1.0, f64::min),
        energy_J: e_in,
        heat_lost_J: y_end[5],
        energy_balance_error: balance,
        steps: stats.steps,
        rejected_steps: stats.rejected,
        rhs_evaluations: stats.evaluations,
        wall_time_s: wall,
    }
}

/// What a finished run shows that is physically doubtful: fibres above 200 °C (NiTi melts at ≈ 1310 °C),
/// or above the 172 MPa long-life stress.
pub fn run_warnings(samples: &[Sample]) -> Vec<String> {
    let mut w = Vec::new();
    let peak_t = samples
        .iter()
        .map(|s| s.temperature)
        .fold(f64::MIN, f64::max)
        - ZERO_CELSIUS;
    if peak_t > 200.0 {
        w.push(format!(
            "the fibres reach {peak_t:.0} °C, above 200 °C (NiTi melts at ≈ 1310 °C; the model knows no such limit)"
        ));
    }
    let peak_s = samples.iter().map(|s| s.stress).fold(0.0, f64::max);
    if peak_s > crate::check::LONG_LIFE_STRESS {
        w.push(format!(
            "the fibres carry up to {:.0} MPa, above the {:.0} MPa long-life figure",
            peak_s / 1e6,
            crate::check::LONG_LIFE_STRESS / 1e6
        ));
    }
    w
}
