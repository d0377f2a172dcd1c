//! `[load]`: what the actuator pulls against, and the moving mass and damper on its output.

use super::super::schema::MAX_DAMPER_RELAXATIONS;
use super::{ConfigError, B};
use crate::config::key;
use crate::model::load::{Inertia, Load};
use crate::scenario::Scenario;
use crate::units::{fmt_num, format_quantity, Dimension};

impl B<'_> {
    pub(super) fn load(&mut self, kind: &str) -> Result<Load, ConfigError> {
        self.check_applies("load", &key::load::kind, kind)?;
        Ok(match kind {
            "force" => Load::Force {
                force: self.q_req(
                    &key::load::force,
                    &format!("for {} = \"force\"", key::load::kind),
                )?,
            },
            "spring" => Load::Spring {
                stiffness: self.q_req(
                    &key::load::stiffness,
                    &format!("for {} = \"spring\"", key::load::kind),
                )?,
                preload: self.q_def(&key::load::preload)?,
            },
            "antagonist" => Load::Antagonist,
            "blocked" => Load::Blocked,
            _ => Load::None,
        })
    }

    pub(super) fn inertia(&mut self) -> Result<Option<Inertia>, ConfigError> {
        if !self.cfg.is_set(&key::load::mass) {
            if self.cfg.is_set(&key::load::damping) {
                return Err(self.err(
                    &key::load::damping,
                    format!("a damper needs a moving mass: set {} too", key::load::mass),
                ));
            }
            return Ok(None);
        }
        let mass = self.q_req(&key::load::mass, "")?;
        let damping = self.q_def(&key::load::damping)?;
        let inertia = Inertia { mass, damping };
        inertia
            .validate()
            .map_err(|e| self.located(&e, |f| format!("load.{f}")))?;
        Ok(Some(inertia))
    }

    /// A damper relaxes the output's velocity in τ = M/c (M dV/dt = −c V); the integrator resolves
    /// that time, so its work grows as duration/τ. More than [`MAX_DAMPER_RELAXATIONS`] is refused
    /// (`[load] damping = 1e9` would run for minutes until the step budget stopped it).
    pub(super) fn damper_work(&self, scenario: &Scenario) -> Result<(), ConfigError> {
        let Some(inertia) = scenario.inertia else {
            return Ok(());
        };
        if inertia.damping <= 0.0 {
            return Ok(());
        }
        let tau = inertia.mass / inertia.damping;
        let relaxations = scenario.simulation.duration / tau;
        if relaxations > MAX_DAMPER_RELAXATIONS {
            return Err(self.err(
                &key::load::damping,
                format!(
                    "with {mass} {} it relaxes the output's velocity in M/c = {}, {} times within \
                     {duration} ({}); at most {} are accepted (the integrator resolves each): \
                     an output this overdamped moves quasi-statically, so leave out {mass} and \
                     {damping}, or shorten the duration",
                    format_quantity(inertia.mass, Dimension::Mass),
                    format_quantity(tau, Dimension::Time),
                    fmt_num(relaxations),
                    format_quantity(scenario.simulation.duration, Dimension::Time),
                    fmt_num(MAX_DAMPER_RELAXATIONS),
                    mass = key::load::mass,
                    duration = key::simulation::duration,
                    damping = key::load::damping
                ),
            ));
        }
        Ok(())
    }
}
