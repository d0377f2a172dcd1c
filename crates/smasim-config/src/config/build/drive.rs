//! `[drive]` and `[antagonist_drive]`: the waveform (constant, pulse, PWM, a table, a CSV file or a
//! prescribed temperature) and the supply behind it.

use super::super::schema::MAX_DRIVE_EDGES;
use super::points::{
    parse_csv_in, points_in, Column, Points, CURRENT, POWER, TEMPERATURE, VOLTAGE,
};
use super::{ConfigError, Side, B};
use crate::config::key;
use crate::model::drive::{Drive, Source, Supply};
use crate::units::{fmt_num, format_quantity, Dimension};

impl B<'_> {
    pub(super) fn drive(&mut self, side: Side) -> Result<Drive, ConfigError> {
        let kind_key = side.key(key::drive::kind);
        let table = kind_key.table();
        let kind = self.text(&kind_key)?;
        self.check_applies(table, &kind_key, kind)?;
        let own = |k| side.key(k);
        let ctx = format!("for {kind_key} = \"{kind}\"");
        let drive = match kind {
            "constant" => Drive::Constant {
                current: self.amplitude(side, &ctx)?,
            },
            "pulse" => {
                let current = self.amplitude(side, &ctx)?;
                let width = self.q_req(&own(key::drive::width), &ctx)?;
                let start = self.q_def(&own(key::drive::start))?;
                Drive::Pulse {
                    current,
                    width,
                    start,
                }
            }
            "pwm" => {
                let current = self.amplitude(side, &ctx)?;
                let period = self.q_req(&own(key::drive::period), &ctx)?;
                let duty = self.q_req(&own(key::drive::duty), &ctx)?;
                let count = self.int(&own(key::drive::count))?.map(|c| c as u32);
                let start = self.q_def(&own(key::drive::start))?;
                Drive::Pwm {
                    current,
                    period,
                    duty,
                    count,
                    start,
                }
            }
            "table" => Drive::Table {
                points: self.table_points(side, &ctx, self.source_column(side)?)?,
            },
            "csv" => Drive::Table {
                points: self.csv_points(side, &ctx, self.source_column(side)?)?,
            },
            "temperature" => {
                // a prescribed fibre temperature (an oven or bath): points or a CSV file, not both
                let (pk, fk) = (own(key::drive::points), own(key::drive::file));
                let points = match (self.is_set(&pk), self.is_set(&fk)) {
                    (true, true) => {
                        return Err(self.err(
                            &fk,
                            format!(
                            "{pk} is set too: give the temperatures as {pk} or as {fk}, not both"
                        ),
                        ))
                    }
                    (false, true) => self.csv_points(side, &ctx, TEMPERATURE)?,
                    _ => self.table_points(side, &ctx, TEMPERATURE)?,
                };
                Drive::Table { points }
            }
            _ => Drive::Off,
        };
        drive
            .validate()
            .map_err(|e| self.located(&e, |f| format!("{table}.{f}")))?;
        Ok(drive)
    }

    /// What a table or csv drive's second column holds: its `source` (current, voltage or power).
    pub(super) fn source_column(&self, side: Side) -> Result<Column, ConfigError> {
        Ok(match self.text(&side.key(key::drive::source))? {
            "voltage" => VOLTAGE,
            "power" => POWER,
            _ => CURRENT,
        })
    }

    /// A table drive's `points`, the second column of `col`'s dimension.
    pub(super) fn table_points(
        &self,
        side: Side,
        ctx: &str,
        col: Column,
    ) -> Result<Points, ConfigError> {
        let pk = side.key(key::drive::points);
        let Some(e) = self.cfg.entry(&pk) else {
            let example = col
                .example
                .trim_start_matches("(e.g. ")
                .trim_end_matches(')');
            return Err(self.err(&pk, format!("is required {ctx} (e.g. {pk} = {example})")));
        };
        points_in(&e.value, col).map_err(|(m, line)| self.cfg.error_at_line(&pk, line, m))
    }

    /// A CSV drive's rows from its `file` (relative to the configuration's directory), the second
    /// column of `col`'s dimension.
    pub(super) fn csv_points(
        &self,
        side: Side,
        ctx: &str,
        col: Column,
    ) -> Result<Points, ConfigError> {
        let fk = side.key(key::drive::file);
        self.data_file(&fk, ctx, "drive.csv", "drive", |t| parse_csv_in(t, col))
    }

    /// The waveform's amplitude for constant, pulse and pwm: exactly one of `current`, `voltage` or
    /// `power` (A, V or W; the supply says which).
    pub(super) fn amplitude(&mut self, side: Side, ctx: &str) -> Result<f64, ConfigError> {
        let [current, voltage, power] =
            [key::drive::current, key::drive::voltage, key::drive::power].map(|k| side.key(k));
        let set: Vec<_> = [current, voltage, power]
            .into_iter()
            .filter(|k| self.is_set(k))
            .collect();
        match set.as_slice() {
            [k] if *k == power => {
                let p = self.q_req(k, ctx)?;
                if p < 0.0 {
                    // I = √(P/R): no current delivers a negative Joule power
                    return Err(self.err(
                        k,
                        format!("expected a power ≥ 0 W (the heat I²R into the wire), found {p} W"),
                    ));
                }
                Ok(p)
            }
            [k] => self.q_req(k, ctx),
            [] => Err(self.err(
                &current,
                format!("is required {ctx} (or {voltage}, or {power})"),
            )),
            [a, b, ..] => Err(self.err(
                b,
                format!("{a} is set too: give one of {current}, {voltage} or {power}"),
            )),
        }
    }

    /// What the drive's waveform prescribes and the driver's limits, from its `voltage`, `power`,
    /// `source` (tables), `source_resistance`, `max_current` and `max_voltage`.
    pub(super) fn supply(&mut self, side: Side, drive: &Drive) -> Result<Supply, ConfigError> {
        let own = |k| side.key(k);
        let table = own(key::drive::kind).table();
        if self.text(&own(key::drive::kind))? == "temperature" {
            // the waveform is the fibre temperature: no current, no driver limits
            return Ok(Supply {
                source: Source::Temperature,
                ..Supply::default()
            });
        }
        let source_name = if matches!(drive, Drive::Table { .. }) {
            self.text(&own(key::drive::source))?
        } else if self.is_set(&own(key::drive::voltage)) {
            "voltage"
        } else if self.is_set(&own(key::drive::power)) {
            "power"
        } else {
            "current"
        };
        let rk = own(key::drive::source_resistance);
        if self.is_set(&rk) && source_name != "voltage" {
            return Err(self.err(
                &rk,
                format!(
                    "applies only to a voltage drive ({}, or {} = \"voltage\")",
                    own(key::drive::voltage),
                    own(key::drive::source)
                ),
            ));
        }
        let source = match source_name {
            "voltage" => Source::Voltage {
                source_resistance: self.q_def(&rk)?,
            },
            "power" => Source::Power,
            _ => Source::Current,
        };
        let supply = Supply {
            source,
            max_current: self
                .q(&own(key::drive::max_current))?
                .unwrap_or(f64::INFINITY),
            max_voltage: self
                .q(&own(key::drive::max_voltage))?
                .unwrap_or(f64::INFINITY),
        };
        supply
            .validate()
            .map_err(|e| self.located(&e, |f| format!("{table}.{f}")))?;
        Ok(supply)
    }

    /// Refuses a pulse train with more than [`MAX_DRIVE_EDGES`] edges within the duration: each
    /// edge restarts the integrator, so `period = "1 ns"` would be 2·10⁹ restarts.
    pub(super) fn drive_edges(
        &self,
        side: Side,
        drive: &Drive,
        duration: f64,
    ) -> Result<(), ConfigError> {
        let Drive::Pwm {
            period,
            count,
            start,
            ..
        } = drive
        else {
            return Ok(());
        };
        let periods = ((duration - start) / period).ceil().max(0.0);
        let periods = count.map_or(periods, |n| periods.min(n as f64));
        let edges = 2.0 * periods;
        if edges > MAX_DRIVE_EDGES {
            let pk = side.key(key::drive::period);
            return Err(self.err(
                &pk,
                format!(
                    "a period of {} gives {} current edges within {duration_key} ({}); at most {} are accepted (each restarts the integrator): lengthen the period, shorten the duration or set {count}",
                    format_quantity(*period, Dimension::Time),
                    fmt_num(edges),
                    format_quantity(duration, Dimension::Time),
                    fmt_num(MAX_DRIVE_EDGES),
                    duration_key = key::simulation::duration,
                    count = side.key(key::drive::count),
                ),
            ));
        }
        Ok(())
    }
}
