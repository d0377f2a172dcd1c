//! `[drive]` and `[antagonist_drive]`: the waveform (constant, pulse, PWM, a table, a CSV file or a
//! prescribed temperature) and the supply behind it.

use super::super::schema::MAX_DRIVE_EDGES;
use super::points::{
    parse_csv_in, points_in, Column, Points, CURRENT, POWER, TEMPERATURE, VOLTAGE,
};
use super::value::path_of;
use super::{ConfigError, B};
use crate::config::key;
use crate::model::drive::{Drive, Source, Supply};
use crate::units::{fmt_num, format_quantity, Dimension};
use std::path::Path;

impl B<'_> {
    pub(super) fn drive(&mut self, table: &str) -> Result<Drive, ConfigError> {
        let kind_key = format!("{table}.kind");
        let kind = self.text(&kind_key)?;
        self.check_applies(table, &kind_key, kind)?;
        let key = |n: &str| format!("{table}.{n}");
        let ctx = format!("for {kind_key} = \"{kind}\"");
        let drive = match kind {
            "constant" => Drive::Constant {
                current: self.amplitude(table, &ctx)?,
            },
            "pulse" => {
                let current = self.amplitude(table, &ctx)?;
                let width = self.q_req(&key("width"), &ctx)?;
                let start = self.q_def(&key("start"))?;
                Drive::Pulse {
                    current,
                    width,
                    start,
                }
            }
            "pwm" => {
                let current = self.amplitude(table, &ctx)?;
                let period = self.q_req(&key("period"), &ctx)?;
                let duty = self.q_req(&key("duty"), &ctx)?;
                let count = self.int(&key("count"))?.map(|c| c as u32);
                let start = self.q_def(&key("start"))?;
                Drive::Pwm {
                    current,
                    period,
                    duty,
                    count,
                    start,
                }
            }
            "table" => Drive::Table {
                points: self.table_points(table, &ctx, self.source_column(table)?)?,
            },
            "csv" => Drive::Table {
                points: self.csv_points(table, &ctx, self.source_column(table)?)?,
            },
            "temperature" => {
                // a prescribed fibre temperature (an oven or bath): points or a CSV file, not both
                let (pk, fk) = (key("points"), key("file"));
                let points = match (self.is_set(&pk), self.is_set(&fk)) {
                    (true, true) => {
                        return Err(self.err(
                            &fk,
                            format!(
                            "{pk} is set too: give the temperatures as {pk} or as {fk}, not both"
                        ),
                        ))
                    }
                    (false, true) => self.csv_points(table, &ctx, TEMPERATURE)?,
                    _ => self.table_points(table, &ctx, TEMPERATURE)?,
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

    /// What a table or csv drive's second column holds: `{table}.source` (current, voltage or power).
    pub(super) fn source_column(&self, table: &str) -> Result<Column, ConfigError> {
        Ok(match self.text(&format!("{table}.source"))? {
            "voltage" => VOLTAGE,
            "power" => POWER,
            _ => CURRENT,
        })
    }

    /// A table drive's `{table}.points`, the second column of `col`'s dimension.
    pub(super) fn table_points(
        &self,
        table: &str,
        ctx: &str,
        col: Column,
    ) -> Result<Points, ConfigError> {
        let pk = format!("{table}.points");
        let Some(e) = self.cfg.entry(&pk) else {
            let example = col
                .example
                .trim_start_matches("(e.g. ")
                .trim_end_matches(')');
            return Err(self.err(&pk, format!("is required {ctx} (e.g. {pk} = {example})")));
        };
        points_in(&e.value, col).map_err(|(m, line)| self.cfg.error_at_line(&pk, line, m))
    }

    /// A CSV drive's rows from `{table}.file` (relative to the configuration's directory), the second
    /// column of `col`'s dimension.
    pub(super) fn csv_points(
        &self,
        table: &str,
        ctx: &str,
        col: Column,
    ) -> Result<Points, ConfigError> {
        let fk = format!("{table}.file");
        let Some(e) = self.cfg.entry(&fk) else {
            return Err(self.err(
                &fk,
                format!("is required {ctx} (e.g. {fk} = \"drive.csv\")"),
            ));
        };
        let rel = path_of(&e.value).map_err(|m| self.err(&fk, m))?;
        let p = Path::new(rel);
        let full = match self.cfg.base_dir() {
            Some(base) if p.is_relative() && !base.as_os_str().is_empty() => base.join(p),
            _ => p.to_path_buf(),
        };
        let text = (self.read)(&full).map_err(|err| {
            self.err(
                &fk,
                format!("cannot read the drive file {}: {err}", full.display()),
            )
        })?;
        parse_csv_in(&text, col).map_err(|(row, m)| {
            let at = match row {
                Some(r) => format!("{} row {r}", full.display()),
                None => full.display().to_string(),
            };
            self.err(&fk, format!("{at}: {m}"))
        })
    }

    /// The waveform's amplitude for constant, pulse and pwm: exactly one of `current`, `voltage` or
    /// `power` (A, V or W; the supply says which).
    pub(super) fn amplitude(&mut self, table: &str, ctx: &str) -> Result<f64, ConfigError> {
        let set: Vec<String> = ["current", "voltage", "power"]
            .iter()
            .map(|n| format!("{table}.{n}"))
            .filter(|k| self.is_set(k))
            .collect();
        match set.as_slice() {
            [k] if k.ends_with(".power") => {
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
                &format!("{table}.current"),
                format!("is required {ctx} (or {table}.voltage, or {table}.power)"),
            )),
            [a, b, ..] => Err(self.err(
                b,
                format!(
                    "{a} is set too: give one of {table}.current, {table}.voltage or {table}.power"
                ),
            )),
        }
    }

    /// What the drive's waveform prescribes and the driver's limits, from `{table}.voltage`,
    /// `.power`, `.source` (tables), `.source_resistance`, `.max_current` and `.max_voltage`.
    pub(super) fn supply(&mut self, table: &str, drive: &Drive) -> Result<Supply, ConfigError> {
        let key = |n: &str| format!("{table}.{n}");
        if self.text(&format!("{table}.kind"))? == "temperature" {
            // the waveform is the fibre temperature: no current, no driver limits
            return Ok(Supply {
                source: Source::Temperature,
                ..Supply::default()
            });
        }
        let source_name = if matches!(drive, Drive::Table { .. }) {
            self.text(&key("source"))?
        } else if self.is_set(&key("voltage")) {
            "voltage"
        } else if self.is_set(&key("power")) {
            "power"
        } else {
            "current"
        };
        let rk = key("source_resistance");
        if self.is_set(&rk) && source_name != "voltage" {
            return Err(self.err(
                &rk,
                format!("applies only to a voltage drive ({table}.voltage, or {table}.source = \"voltage\")"),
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
            max_current: self.q(&key("max_current"))?.unwrap_or(f64::INFINITY),
            max_voltage: self.q(&key("max_voltage"))?.unwrap_or(f64::INFINITY),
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
        table: &str,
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
            let pk = format!("{table}.period");
            return Err(self.err(
                &pk,
                format!(
                    "a period of {} gives {} current edges within {duration} ({}); at most {} are accepted (each restarts the integrator): lengthen the period, shorten the duration or set {table}.count",
                    format_quantity(*period, Dimension::Time),
                    fmt_num(edges),
                    format_quantity(duration, Dimension::Time),
                    fmt_num(MAX_DRIVE_EDGES)
                , duration = key::simulation::duration),
            ));
        }
        Ok(())
    }
}
