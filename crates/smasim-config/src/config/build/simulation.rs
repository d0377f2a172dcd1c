//! `[simulation]`: the duration, the output, the integrator's settings and the laws (kinetics,
//! sublayers), with the work they ask for bounded.

use super::super::presets::preset;
use super::super::schema::MAX_FORCED_STEPS;
use super::{ConfigError, Side, B};
use crate::config::key;
use crate::model::constitutive::Sublayers;
use crate::model::phase::{KineticsKind, IKUTA_KAPPA};
use crate::scenario::{Ends, SimulationSettings};
use crate::units::{fmt_num, format_quantity, Dimension};

impl B<'_> {
    pub(super) fn simulation(&mut self) -> Result<SimulationSettings, ConfigError> {
        let duration = self.q_def(&key::simulation::duration)?;
        let ok = &key::simulation::output_interval;
        let output_interval = match self.q(ok)? {
            Some(v) => v,
            // the declared default, or the duration if that is shorter
            None => self.default_of(ok)?.min(duration),
        };
        let rtol = self.q_def(&key::simulation::rtol)?;
        let atol_temperature = self.q_def(&key::simulation::atol_temperature)?;
        let mk = &key::simulation::max_step;
        let max_step = self.q(mk)?.unwrap_or(f64::INFINITY);
        let max_temperature = self.q_def(&key::simulation::max_temperature)?;
        let max_steps = self.int_def(&key::simulation::max_steps)? as u64;
        let kinetics = self.kinetics()?;
        let sublayers = self.sublayers()?;
        let ends = self.ends()?;
        let detwinning_width = self.q_def(&key::simulation::detwinning_width)?;
        let settings = SimulationSettings {
            ends,
            detwinning_width,
            duration,
            output_interval,
            rtol,
            atol_temperature,
            max_step,
            max_temperature,
            max_steps,
            kinetics,
            sublayers,
        };
        settings
            .validate()
            .map_err(|e| self.located(&e, |f| format!("simulation.{f}")))?;
        // the work the settings ask for (not physics: what this program accepts)
        let rows = duration / output_interval;
        let max_rows = crate::sim::MAX_SAMPLES as f64;
        if rows > max_rows * (1.0 + 1e-9) {
            return Err(self.err(
                ok,
                format!(
                    "the trace would have {} rows ({duration_key} / {interval_key}); at most {} are accepted (the trace is held in memory for the summary and plots): raise the interval to at least {}",
                    fmt_num(rows.round()),
                    fmt_num(max_rows),
                    format_quantity(duration / max_rows, Dimension::Time),
                    duration_key = key::simulation::duration,
                    interval_key = key::simulation::output_interval,
                ),
            ));
        }
        if duration / max_step > MAX_FORCED_STEPS {
            return Err(self.err(
                mk,
                format!(
                    "{} forces {} steps over {duration_key} ({}); at most {} are accepted: raise it to at least {}",
                    format_quantity(max_step, Dimension::Time),
                    fmt_num((duration / max_step).round()),
                    format_quantity(duration, Dimension::Time),
                    fmt_num(MAX_FORCED_STEPS),
                    format_quantity(duration / MAX_FORCED_STEPS, Dimension::Time),
                    duration_key = key::simulation::duration,
                ),
            ));
        }
        Ok(settings)
    }

    /// The phase kinetics (`kinetics`, and Ikuta's κ: set, else the preset's, else 6.2).
    fn kinetics(&mut self) -> Result<KineticsKind, ConfigError> {
        // the registry's law of that name (`text` admits only its names), with its defaults
        let chosen = KineticsKind::from_name(self.text(&key::simulation::kinetics)?);
        Ok(match chosen {
            Some(KineticsKind::Ikuta { .. }) | None => {
                // unset: the preset's (`[preset] kappa`), else Ikuta's 6.2
                let name = self.text(&key::material::preset)?;
                let default = preset(name).and_then(|p| p.kappa).unwrap_or(IKUTA_KAPPA);
                KineticsKind::Ikuta {
                    kappa: self.q(&key::simulation::kappa)?.unwrap_or(default),
                }
            }
            Some(other) => {
                if self.is_set(&key::simulation::kappa) {
                    return Err(self.err(
                        &key::simulation::kappa,
                        format!(
                            "does not apply to {kinetics} = \"{}\"; it is for \"ikuta\"",
                            other.name(),
                            kinetics = key::simulation::kinetics
                        ),
                    ));
                }
                other
            }
        })
    }

    /// The stress–strain law (`sublayers`, by default the preset's).
    fn sublayers(&self) -> Result<Sublayers, ConfigError> {
        // unset: the preset's law (`[preset] sublayers` in its data file)
        let sublayers_name = if self.is_set(&key::simulation::sublayers) {
            self.text(&key::simulation::sublayers)?
        } else {
            let name = self.text(&key::material::preset)?;
            preset(name).map_or("parallel", |p| p.sublayers)
        };
        // the schema admits only the registry's names
        Ok(Sublayers::from_name(sublayers_name).unwrap_or_default())
    }

    /// `[actuator] ends`, `[actuator] end_temperature` and `[simulation] axial_nodes` (PHYSICS §1.9): the
    /// last two only with clamped ends, and only the driven wire's ends may be clamped.
    fn ends(&mut self) -> Result<Ends, ConfigError> {
        for k in [key::actuator::ends, key::actuator::end_temperature] {
            let k = Side::Antagonist.key(k);
            if self.is_set(&k) {
                return Err(self.err(
                    &k,
                    "clamped ends are modelled on the driven wire alone (under a dead weight or no load); an antagonist keeps the lumped model",
                ));
            }
        }
        let clamped = self.text(&key::actuator::ends)? == "clamped";
        if !clamped {
            for k in [key::actuator::end_temperature, key::simulation::axial_nodes] {
                if self.is_set(&k) {
                    return Err(self.err(
                        &k,
                        format!("applies with {} = \"clamped\" only (the ends are insulated, the default)", key::actuator::ends),
                    ));
                }
            }
            return Ok(Ends::Insulated);
        }
        let temperature = self.q(&key::actuator::end_temperature)?;
        let nodes = self.int_def(&key::simulation::axial_nodes)? as usize;
        Ok(Ends::Clamped { temperature, nodes })
    }
}
