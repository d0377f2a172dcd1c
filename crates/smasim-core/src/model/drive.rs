//! Current drives: terminal current i(t) in amperes, with the instants where it is discontinuous
//! (or its slope is) so that the integrator can land on them exactly.

use crate::error::{check, Invalid};
use crate::units::{fmt_num, Dimension};

/// A terminal-current waveform, SI (A, s).
#[derive(Debug, Clone, PartialEq)]
pub enum Drive {
    /// No current at all.
    Off,
    /// i(t) = I for t ≥ 0.
    Constant { current: f64 },
    /// i(t) = I for start ≤ t < start + width, else 0.
    Pulse {
        current: f64,
        width: f64,
        start: f64,
    },
    /// Pulse train: i = I during the first duty·period of each period from `start`, `count` periods (None = unending).
    Pwm {
        current: f64,
        period: f64,
        duty: f64,
        count: Option<u32>,
        start: f64,
    },
    /// Piecewise-linear through (t, i) points sorted by time; held at the end values outside them.
    Table { points: Vec<(f64, f64)> },
}

impl Drive {
    /// Terminal current at time t, A.
    pub fn current(&self, t: f64) -> f64 {
        match self {
            Drive::Off => 0.0,
            Drive::Constant { current } => {
                if t >= 0.0 {
                    *current
                } else {
                    0.0
                }
            }
            Drive::Pulse {
                current,
                width,
                start,
            } => {
                if t >= *start && t < start + width {
                    *current
                } else {
                    0.0
                }
            }
            Drive::Pwm {
                current,
                period,
                duty,
                count,
                start,
            } => {
                if t < *start {
                    return 0.0;
                }
                let k = ((t - start) / period).floor();
                if let Some(n) = count {
                    if k >= *n as f64 {
                        return 0.0;
                    }
                }
                let phase = t - start - k * period;
                if phase < duty * period {
                    *current
                } else {
                    0.0
                }
            }
            Drive::Table { points } => interpolate(points, t),
        }
    }

    /// Terminal current at t ∈ [a, b] inside the segment (a, b) between consecutive breakpoints, A.
    /// The piece (on or off, the table interval) is chosen at the segment's midpoint, which lies a half
    /// segment from either edge, so rounding in t or in the breakpoints can never pick the neighbouring
    /// piece; a table's straight line is then evaluated at t itself.
    pub fn current_in(&self, t: f64, a: f64, b: f64) -> f64 {
        let mid = segment_mid(a, b);
        match self {
            Drive::Table { points } => interpolate_on_piece(points, t, mid),
            _ => self.current(mid),
        }
    }

    /// Slope of the waveform at t inside the segment (a, b), on the piece that holds its midpoint:
    /// a table's straight line, zero for every other waveform (piecewise constant), per second.
    pub fn slope_in(&self, a: f64, b: f64) -> f64 {
        let Drive::Table { points } = self else {
            return 0.0;
        };
        match piece(points, segment_mid(a, b)) {
            Some(((t0, i0), (t1, i1))) if t1 > t0 => (i1 - i0) / (t1 - t0),
            _ => 0.0,
        }
    }

    /// Instants in (0, t_end) where i(t) or its slope jumps, sorted, without duplicates.
    pub fn breakpoints(&self, t_end: f64) -> Vec<f64> {
        let mut v = Vec::new();
        match self {
            Drive::Off | Drive::Constant { .. } => {}
            Drive::Pulse { width, start, .. } => {
                v.push(*start);
                v.push(start + width);
            }
            Drive::Pwm {
                period,
                duty,
                count,
                start,
                ..
            } => {
                let mut k = 0u64;
                loop {
                    let t0 = start + k as f64 * period;
                    if t0 >= t_end || count.is_some_and(|n| k >= n as u64) {
                        break;
                    }
                    v.push(t0);
                    v.push(t0 + duty * period);
                    k += 1;
                }
            }
            Drive::Table { points } => v.extend(points.iter().map(|p| p.0)),
        }
        v.retain(|&t| t > 0.0 && t < t_end);
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() <= 1e-15 * b.abs().max(1e-300));
        v
    }

    /// First instant at which the current rises from zero (or 0 if it starts on), s; None if never on.
    pub fn first_rise(&self, t_end: f64) -> Option<f64> {
        match self {
            Drive::Off => None,
            Drive::Constant { current } => (*current != 0.0).then_some(0.0),
            Drive::Pulse {
                current,
                start,
                width,
            } => (*current != 0.0 && *width > 0.0).then_some(start.max(0.0)),
            Drive::Pwm { current, start, .. } => (*current != 0.0).then_some(start.max(0.0)),
            Drive::Table { points } => {
                if interpolate(points, 0.0) != 0.0 {
                    return Some(0.0);
                }
                // last zero knot before the first non-zero one
                let mut prev = 0.0;
                for &(t, i) in points {
                    if i != 0.0 {
                        return (prev < t_end).then_some(prev.max(0.0));
                    }
                    prev = t;
                }
                None
            }
        }
    }

    /// For a waveform that is never off (a prescribed temperature): the instant it starts to rise
    /// above its value at t = 0, the last knot of a table before it first exceeds that value, s;
    /// None if it does not rise before t_end (or is not a table).
    pub fn rise_onset(&self, t_end: f64) -> Option<f64> {
        let Drive::Table { points } = self else {
            return None;
        };
        let v0 = interpolate(points, 0.0);
        let mut prev = 0.0;
        for &(t, v) in points.iter().filter(|p| p.0 > 0.0) {
            if v > v0 {
                return (prev < t_end).then_some(prev);
            }
            prev = t;
        }
        None
    }

    /// For a waveform that is never off: the instant its last descent starts, the last knot of a
    /// table after which it never rises again before t_end (the end of a flat top), s; None if it
    /// ends no lower than that (or is not a table).
    pub fn fall_onset(&self, t_end: f64) -> Option<f64> {
        let Drive::Table { points } = self else {
            return None;
        };
        let v_end = interpolate(points, t_end);
        let (mut at, mut top) = (t_end, v_end);
        for &(t, v) in points.iter().rev().filter(|p| p.0 < t_end) {
            let (t, v) = if t < 0.0 {
                (0.0, interpolate(points, 0.0))
            } else {
                (t, v)
            };
            if v > top {
                (at, top) = (t, v);
            } else if v < top {
                break;
            }
            if t <= 0.0 {
                break;
            }
        }
        (top > v_end).then_some(at)
    }

    /// Last instant at which the current falls to zero before t_end, s; None if it is on at the end.
    pub fn last_fall(&self, t_end: f64) -> Option<f64> {
        if self.current(t_end) != 0.0 {
            return None;
        }
        match self {
            Drive::Off => None,
            Drive::Constant { .. } => None,
            Drive::Pulse { start, width, .. } => Some(start + width),
            Drive::Pwm { .. } | Drive::Table { .. } => {
                // the last breakpoint after which the current stays zero
                let bps = self.breakpoints(t_end);
                let mut last = None;
                for &t in bps.iter().rev() {
                    let before = self.current(t - 1e-12 * t.max(1.0));
                    if before != 0.0 || self.current(0.5 * (t + t_end)) != 0.0 {
                        last = Some(t);
                        break;
                    }
                }
                last
            }
        }
    }
}

impl Drive {
    /// The same waveform with every current multiplied by `factor` (times unchanged): i'(t) = k i(t).
    /// A drive given per fibre becomes the terminal drive of `factor` parallel paths. Off stays off.
    pub fn scaled(&self, factor: f64) -> Drive {
        self.map_values(|i| i * factor)
    }

    /// The same waveform with every value v replaced by f(v) (times unchanged); a table maps its
    /// knots, so this is exact for f linear and for a piecewise-constant waveform. Off stays off.
    pub fn map_values(&self, f: impl Fn(f64) -> f64) -> Drive {
        match self {
            Drive::Off => Drive::Off,
            Drive::Constant { current } => Drive::Constant {
                current: f(*current),
            },
            Drive::Pulse {
                current,
                width,
                start,
            } => Drive::Pulse {
                current: f(*current),
                width: *width,
                start: *start,
            },
            Drive::Pwm {
                current,
                period,
                duty,
                count,
                start,
            } => Drive::Pwm {
                current: f(*current),
                period: *period,
                duty: *duty,
                count: *count,
                start: *start,
            },
            Drive::Table { points } => Drive::Table {
                points: points.iter().map(|&(t, i)| (t, f(i))).collect(),
            },
        }
    }
}

impl Supply {
    /// The current drive this supply would deliver into a constant terminal resistance r (Ω): the
    /// waveform mapped through [`Supply::current`] (for `check`'s ratings and estimates, taken at the
    /// cold resistance; a prescribed temperature delivers none).
    pub fn current_drive(&self, drive: &Drive, r: f64) -> Drive {
        if self.is_plain_current() {
            return drive.clone();
        }
        drive.map_values(|w| self.current(w, r))
    }
}

/// The straight piece of the table that holds `mid`, evaluated at t (held flat outside the knots).
fn interpolate_on_piece(points: &[(f64, f64)], t: f64, mid: f64) -> f64 {
    match piece(points, mid) {
        None => interpolate(points, mid),
        Some(((t0, i0), (t1, i1))) => {
            if t1 <= t0 {
                i1
            } else {
                i0 + (i1 - i0) * (t - t0) / (t1 - t0)
            }
        }
    }
}

/// The knots around `mid` strictly inside the table's span, or None outside it.
fn piece(points: &[(f64, f64)], mid: f64) -> Option<((f64, f64), (f64, f64))> {
    if points.len() < 2 || mid <= points[0].0 || mid >= points[points.len() - 1].0 {
        return None;
    }
    let k = points.partition_point(|p| p.0 <= mid);
    Some((points[k - 1], points[k]))
}

/// The midpoint of a segment (a, b), or a point inside it when it has no end.
fn segment_mid(a: f64, b: f64) -> f64 {
    if b.is_finite() {
        0.5 * (a + b)
    } else {
        a + 1.0
    }
}

/// Piecewise-linear interpolation through sorted (x, y) points, held flat outside them.
fn interpolate(points: &[(f64, f64)], t: f64) -> f64 {
    match points {
        [] => 0.0,
        [p] => p.1,
        _ => {
            if t <= points[0].0 {
                return points[0].1;
            }
            let last = points[points.len() - 1];
            if t >= last.0 {
                return last.1;
            }
            let k = points.partition_point(|p| p.0 <= t);
            let (t0, i0) = points[k - 1];
            let (t1, i1) = points[k];
            if t1 <= t0 {
                return i1;
            }
            i0 + (i1 - i0) * (t - t0) / (t1 - t0)
        }
    }
}

/// What a drive's waveform prescribes at the actuator's terminals.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Source {
    /// The waveform is the terminal current, A.
    #[default]
    Current,
    /// The waveform is a source voltage V behind a source resistance R_s (Ω): I = V/(R_s + R(t)),
    /// so the current follows the wire's resistance.
    Voltage { source_resistance: f64 },
    /// The waveform is the electrical power into the actuator P (W): I = √(P/R(t)).
    Power,
    /// The waveform is the fibre temperature T(t) (K), held by an oven or a bath whatever the
    /// transformation does (its latent heat goes to the bath): no current flows. For isobaric
    /// cycling and oven tests.
    Temperature,
}

/// A supply: the source kind and the limits a driver has (the actuator's current and the voltage
/// across it), SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supply {
    pub source: Source,
    /// Largest terminal current |I|, A (∞: none).
    pub max_current: f64,
    /// Largest terminal voltage |I R|, V (∞: none).
    pub max_voltage: f64,
}

impl Default for Supply {
    fn default() -> Self {
        Supply {
            source: Source::Current,
            max_current: f64::INFINITY,
            max_voltage: f64::INFINITY,
        }
    }
}

impl Supply {
    /// Terminal current for the waveform value w and the actuator's terminal resistance r (Ω), A:
    /// I = w (current), w/(R_s + r) (voltage), sign(w) √(|w|/r) (power); then limited to
    /// |I| ≤ min(I_max, V_max/r).
    pub fn current(&self, w: f64, r: f64) -> f64 {
        let i = match self.source {
            Source::Current => w,
            Source::Voltage { source_resistance } => w / (source_resistance + r),
            Source::Power => w.signum() * (w.abs() / r).sqrt(),
            Source::Temperature => return 0.0,
        };
        if w == 0.0 {
            return 0.0;
        }
        // (written without clamp: a trial stage may carry a non-finite r, which the integrator rejects)
        let limit = self.max_current.min(self.max_voltage / r);
        if i.abs() > limit {
            limit.copysign(i)
        } else {
            i
        }
    }

    /// Whether the waveform is the terminal current itself (no resistance needed, no limits).
    pub fn is_plain_current(&self) -> bool {
        matches!(self.source, Source::Current)
            && self.max_current == f64::INFINITY
            && self.max_voltage == f64::INFINITY
    }
}

impl Drive {
    /// Checks the waveform (fields named as in the `[drive]` table): finite currents, a positive
    /// pulse width and PWM period, non-negative start times, 0 < duty ≤ 1, at least one period,
    /// table points with finite values and strictly increasing times.
    pub fn validate(&self) -> Result<(), Invalid> {
        const P: &str = "drive";
        use Dimension::{Current, Dimensionless, Time};
        match self {
            Drive::Off => {}
            Drive::Constant { current } => check::finite(P, "current", *current, Current)?,
            Drive::Pulse {
                current,
                width,
                start,
            } => {
                check::finite(P, "current", *current, Current)?;
                check::positive(P, "width", *width, Time)?;
                check::finite(P, "width", *width, Time)?;
                check::non_negative(P, "start", *start, Time)?;
                check::finite(P, "start", *start, Time)?;
            }
            Drive::Pwm {
                current,
                period,
                duty,
                count,
                start,
            } => {
                check::finite(P, "current", *current, Current)?;
                check::positive(P, "period", *period, Time)?;
                check::finite(P, "period", *period, Time)?;
                if !(*duty > 0.0 && *duty <= 1.0) {
                    return Err(Invalid::expected(
                        P,
                        "duty",
                        *duty,
                        Dimensionless,
                        "a duty cycle with 0 < duty <= 1 (e.g. \"25 %\" or 0.25)",
                    ));
                }
                if *count == Some(0) {
                    return Err(Invalid::expected(
                        P,
                        "count",
                        0.0,
                        Dimensionless,
                        "an integer >= 1",
                    ));
                }
                check::non_negative(P, "start", *start, Time)?;
                check::finite(P, "start", *start, Time)?;
            }
            Drive::Table { points } => validate_table(points)?,
        }
        Ok(())
    }
}

/// Refuses an empty table, a non-finite point or times that do not increase strictly (points
/// counted from 1).
fn validate_table(points: &[(f64, f64)]) -> Result<(), Invalid> {
    const P: &str = "drive";
    if points.is_empty() {
        return Err(Invalid::message(
            P,
            "points",
            None,
            f64::NAN,
            "needs at least one [time, current] pair",
        ));
    }
    for (n, w) in points.iter().enumerate() {
        if !(w.0.is_finite() && w.1.is_finite()) {
            return Err(Invalid::message(
                P,
                "points",
                None,
                if w.0.is_finite() { w.1 } else { w.0 },
                format!("point {}: expected finite numbers", n + 1),
            ));
        }
        if n > 0 && w.0 <= points[n - 1].0 {
            return Err(Invalid::message(
                P,
                "points",
                None,
                w.0,
                format!(
                    "point {}: time {} s is not after the previous point's {} s (times must be strictly increasing)",
                    n + 1,
                    fmt_num(w.0),
                    fmt_num(points[n - 1].0)
                ),
            ));
        }
    }
    Ok(())
}

impl Supply {
    /// Checks the supply (fields named `max_current`, `max_voltage`, `source_resistance`):
    /// positive limits (∞: none) and a finite, non-negative source resistance.
    pub fn validate(&self) -> Result<(), Invalid> {
        const P: &str = "supply";
        check::positive(P, "max_current", self.max_current, Dimension::Current)?;
        check::positive(P, "max_voltage", self.max_voltage, Dimension::Dimensionless)?;
        if let Source::Voltage { source_resistance } = self.source {
            check::non_negative(
                P,
                "source_resistance",
                source_resistance,
                Dimension::Dimensionless,
            )?;
            check::finite(
                P,
                "source_resistance",
                source_resistance,
                Dimension::Dimensionless,
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::Drive;

    #[test]
    fn a_prescribed_temperatures_onsets_are_its_heating_and_its_last_descent() {
        let table = |p: &[(f64, f64)]| Drive::Table { points: p.to_vec() };
        // an oven cycle: heats from t = 0, cools from the top at 600 s
        let oven = table(&[(0.0, 293.0), (600.0, 393.0), (1200.0, 293.0)]);
        assert_eq!(oven.rise_onset(1200.0), Some(0.0));
        assert_eq!(oven.fall_onset(1200.0), Some(600.0));
        // a soak first, a flat top: heating from the soak's end, cooling from the top's end
        let soak = table(&[
            (0.0, 293.0),
            (100.0, 293.0),
            (400.0, 393.0),
            (500.0, 393.0),
            (900.0, 300.0),
        ]);
        assert_eq!(soak.rise_onset(900.0), Some(100.0));
        assert_eq!(soak.fall_onset(900.0), Some(500.0));
        // two cycles: the last descent; a run that ends on the top has none
        let two = table(&[(0.0, 1.0), (1.0, 2.0), (2.0, 1.0), (3.0, 3.0), (4.0, 1.0)]);
        assert_eq!(two.fall_onset(4.0), Some(3.0));
        assert_eq!(oven.fall_onset(600.0), None);
        // never heated: no onset
        let cold = table(&[(0.0, 300.0), (10.0, 290.0)]);
        assert_eq!(cold.rise_onset(10.0), None);
        assert_eq!(Drive::Constant { current: 1.0 }.rise_onset(1.0), None);
    }
}
