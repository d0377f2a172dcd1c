//! Set-point profiles r(t), in the units of the measured quantity (m, N, K, Ω, or m for a
//! self-sensed stroke), s for times.

use crate::error::Invalid;

/// A set-point profile r(t).
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    /// r = initial for t < at, value for t ≥ at.
    Step { initial: f64, value: f64, at: f64 },
    /// r = from before start, from + (to − from)(t − start)/duration during it, to after.
    Ramp {
        from: f64,
        to: f64,
        start: f64,
        duration: f64,
    },
    /// r = offset + amplitude sin(2π frequency t + phase) (frequency in Hz, phase in rad).
    Sine {
        offset: f64,
        amplitude: f64,
        frequency: f64,
        phase: f64,
    },
    /// r = high during the first duty·period of each period, low for the rest (period in s, duty in [0, 1]).
    Square {
        low: f64,
        high: f64,
        period: f64,
        duty: f64,
    },
    /// Piecewise-linear through (t, r) points with strictly increasing t, held at the end values
    /// (the CLI reads a CSV file into one).
    Table { points: Vec<(f64, f64)> },
}

impl Profile {
    /// The set-point at time t.
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Profile::Step { initial, value, at } => {
                if t < *at {
                    *initial
                } else {
                    *value
                }
            }
            Profile::Ramp {
                from,
                to,
                start,
                duration,
            } => {
                if t <= *start {
                    *from
                } else if t >= start + duration {
                    *to
                } else {
                    from + (to - from) * (t - start) / duration
                }
            }
            Profile::Sine {
                offset,
                amplitude,
                frequency,
                phase,
            } => offset + amplitude * (2.0 * std::f64::consts::PI * frequency * t + phase).sin(),
            Profile::Square {
                low,
                high,
                period,
                duty,
            } => {
                let phase = t / period - (t / period).floor();
                if phase < *duty {
                    *high
                } else {
                    *low
                }
            }
            Profile::Table { points } => {
                let (first, last) = (points[0], points[points.len() - 1]);
                if t <= first.0 {
                    return first.1;
                }
                if t >= last.0 {
                    return last.1;
                }
                let k = points.partition_point(|p| p.0 <= t);
                let ((t0, r0), (t1, r1)) = (points[k - 1], points[k]);
                r0 + (r1 - r0) * (t - t0) / (t1 - t0)
            }
        }
    }

    /// The instant after which the set-point no longer changes (the step's time, the ramp's end,
    /// the table's last knot), from which settling is measured; None for a periodic profile.
    pub fn settles_from(&self) -> Option<f64> {
        match self {
            Profile::Step { at, .. } => Some(at.max(0.0)),
            Profile::Ramp {
                start, duration, ..
            } => Some((start + duration).max(0.0)),
            Profile::Table { points } => Some(points[points.len() - 1].0.max(0.0)),
            Profile::Sine { amplitude, .. } if *amplitude == 0.0 => Some(0.0),
            Profile::Sine { .. } | Profile::Square { .. } => None,
        }
    }

    /// Refuses non-finite values, a non-positive duration, period or frequency, a duty outside
    /// [0, 1] and a table that is empty or not strictly increasing in time, naming the field of
    /// the `control` part (`ramp_time`) that a configuration layer locates.
    pub fn validate(&self) -> std::result::Result<(), Invalid> {
        match self {
            Profile::Step { initial, value, at } => {
                finite("initial", *initial)?;
                finite("setpoint", *value)?;
                finite("at", *at)
            }
            Profile::Ramp {
                from,
                to,
                start,
                duration,
            } => {
                finite("initial", *from)?;
                finite("setpoint", *to)?;
                finite("at", *start)?;
                finite("ramp_time", *duration)?;
                if *duration <= 0.0 {
                    return bad("ramp_time", format!("must be > 0 s, found {duration}"));
                }
                Ok(())
            }
            Profile::Sine {
                offset,
                amplitude,
                frequency,
                phase,
            } => {
                finite("setpoint", *offset)?;
                finite("amplitude", *amplitude)?;
                finite("frequency", *frequency)?;
                finite("phase", *phase)?;
                if *frequency <= 0.0 {
                    return bad("frequency", format!("must be > 0 Hz, found {frequency}"));
                }
                Ok(())
            }
            Profile::Square {
                low,
                high,
                period,
                duty,
            } => {
                finite("initial", *low)?;
                finite("setpoint", *high)?;
                finite("period", *period)?;
                if *period <= 0.0 {
                    return bad("period", format!("must be > 0 s, found {period}"));
                }
                if !(0.0..=1.0).contains(duty) {
                    return bad("duty", format!("must be in [0, 1], found {duty}"));
                }
                Ok(())
            }
            Profile::Table { points } => validate_table(points),
        }
    }
}

/// An invalid `control` field, with a message and no value.
fn bad(field: &'static str, what: String) -> std::result::Result<(), Invalid> {
    Err(Invalid::message("control", field, None, f64::NAN, what))
}

/// Refuses a non-finite value of a `control` field.
fn finite(field: &'static str, v: f64) -> std::result::Result<(), Invalid> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Invalid::message(
            "control",
            field,
            None,
            v,
            format!("must be finite, found {v}"),
        ))
    }
}

/// Refuses a table that is empty, has a non-finite point or times that do not increase strictly.
fn validate_table(points: &[(f64, f64)]) -> std::result::Result<(), Invalid> {
    if points.is_empty() {
        return bad("points", "the table has no points".into());
    }
    for (j, p) in points.iter().enumerate() {
        if !(p.0.is_finite() && p.1.is_finite()) {
            return bad(
                "points",
                format!("point {j} ({}, {}) is not finite", p.0, p.1),
            );
        }
        if j > 0 && p.0 <= points[j - 1].0 {
            return bad(
                "points",
                format!(
                    "times must increase strictly: point {j} at {} s follows {} s",
                    p.0,
                    points[j - 1].0
                ),
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_take_their_defined_values() {
        let ramp = Profile::Ramp {
            from: 1.0,
            to: 3.0,
            start: 1.0,
            duration: 2.0,
        };
        assert_eq!(
            [ramp.value(0.0), ramp.value(2.0), ramp.value(5.0)],
            [1.0, 2.0, 3.0]
        );
        let sq = Profile::Square {
            low: 0.0,
            high: 1.0,
            period: 2.0,
            duty: 0.25,
        };
        assert_eq!(
            [sq.value(0.1), sq.value(0.6), sq.value(4.2)],
            [1.0, 0.0, 1.0]
        );
        let sine = Profile::Sine {
            offset: 1.0,
            amplitude: 2.0,
            frequency: 0.25,
            phase: 0.0,
        };
        assert!((sine.value(1.0) - 3.0).abs() < 1e-12);
        let table = Profile::Table {
            points: vec![(0.0, 0.0), (1.0, 10.0)],
        };
        assert_eq!(
            [table.value(-1.0), table.value(0.25), table.value(9.0)],
            [0.0, 2.5, 10.0]
        );
        assert_eq!(table.settles_from(), Some(1.0));
        assert_eq!(sq.settles_from(), None);
    }
}
