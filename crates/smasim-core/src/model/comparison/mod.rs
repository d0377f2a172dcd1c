//! Comparison actuators (LGH97 §4.3–4.4): a McKibben muscle and a plunger solenoid, beside the SMA
//! actuator, behind one small trait that makes their force–travel curves, masses, speeds and energies
//! per stroke comparable. SI throughout; forces are pulls (positive shortens the actuator).
//!
//! Travel x runs from the start of the working stroke (x = 0) to its end (x = stroke). For a McKibben
//! muscle x is the contraction from its rest length; for a solenoid the gap is g = stroke − x (it
//! starts open and its pull rises as it closes).

pub mod mckibben;
pub mod solenoid;

pub use mckibben::McKibben;
pub use solenoid::Solenoid;

use thiserror::Error;

/// Vacuum permeability μ0, H/m (CODATA 2018: 4π × 10⁻⁷ to 10 digits).
pub const MU0: f64 = 1.256_637_062_12e-6;
/// Standard atmospheric pressure p_atm, Pa.
pub const ATMOSPHERE: f64 = 101_325.0;
/// Intervals of the default composite Simpson rule in [`Comparable::work`].
pub const WORK_INTERVALS: usize = 200;

/// A comparison actuator that cannot be built.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ComparisonError {
    #[error("{what} must be positive and finite, got {value}")]
    NotPositive { what: &'static str, value: f64 },
    #[error(
        "rest braid angle {degrees}° must be between 0° and 54.74° (at 54.74° the muscle pulls nothing)"
    )]
    RestAngle { degrees: f64 },
    #[error("the solenoid does not fit its envelope: {0}")]
    Envelope(String),
}

/// Checks that a constructor argument is positive and finite.
pub(crate) fn positive(what: &'static str, value: f64) -> Result<f64, ComparisonError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ComparisonError::NotPositive { what, value })
    }
}

/// What every actuator in a comparison reports, SI units.
pub trait Comparable: Send + Sync {
    /// "sma" | "solenoid" | "mckibben".
    fn kind(&self) -> &'static str;
    /// Human-readable name (preset and envelope).
    fn name(&self) -> String;
    /// Pull at travel x from the start of the working stroke (x = 0: starting position, x = stroke: end), N.
    fn force_at_travel(&self, travel: f64) -> f64;
    /// Usable stroke, m.
    fn stroke(&self) -> f64;
    /// Moving-plus-static mass of the actuator itself (no supply, valve or driver), kg.
    fn mass(&self) -> f64;
    /// Time to actuate (10–90 % of its drive, as each model states), s; None if unknown.
    fn rise_time(&self) -> Option<f64>;
    /// Power drawn from the supply while actuating, W; None if unknown.
    fn input_power(&self) -> Option<f64>;

    /// Work over the stroke W = ∫₀^S F dx, composite Simpson on [`WORK_INTERVALS`] intervals, J.
    fn work(&self) -> f64 {
        simpson(
            |x| self.force_at_travel(x),
            0.0,
            self.stroke(),
            WORK_INTERVALS,
        )
    }

    /// Energy drawn from the supply for one stroke E = P_in t_rise (models may override), J.
    fn input_energy(&self) -> Option<f64> {
        Some(self.input_power()? * self.rise_time()?)
    }

    /// n evenly spaced (travel, force) samples from x = 0 to x = stroke inclusive (m, N).
    fn curve(&self, n: usize) -> Vec<(f64, f64)> {
        let s = self.stroke();
        match n {
            0 => Vec::new(),
            1 => vec![(0.0, self.force_at_travel(0.0))],
            _ => (0..n)
                .map(|k| {
                    let x = s * k as f64 / (n - 1) as f64;
                    (x, self.force_at_travel(x))
                })
                .collect(),
        }
    }
}

/// Composite Simpson rule ∫_a^b f dx on n intervals (n rounded up to even, at least 2).
pub fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let n = (n.max(2) + 1) & !1;
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for k in 1..n {
        let w = if k % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * f(a + h * k as f64);
    }
    sum * h / 3.0
}
