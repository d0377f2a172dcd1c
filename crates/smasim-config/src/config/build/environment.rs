//! `[environment]`: the ambient and the cooling law (a medium's correlation, a constant or
//! quadratic h, or LGH97's lumped C and a).

use super::{ConfigError, B};
use crate::model::actuator::ActuatorSpec;
use crate::model::drive::Drive;
use crate::model::thermal::{Cooling, Fluid, ZERO_CELSIUS};
use crate::scenario::{Environment, LumpedThermal};
use crate::units::{fmt_num, format_quantity, Dimension};

impl B<'_> {
    pub(super) fn environment(&mut self) -> Result<Environment, ConfigError> {
        let ak = "environment.ambient";
        let ambient = self.q_def(ak)?;
        if ambient > ZERO_CELSIUS + 200.0 {
            self.warn(
                ak,
                format!(
                    "an ambient of {} is above 200 °C",
                    format_quantity(ambient, Dimension::Temperature)
                ),
            );
        }
        // the schema admits only the fluids' names
        let fluid = Fluid::from_name(self.text("environment.medium")?).unwrap_or(Fluid::Air);
        let hk = "environment.heat_transfer";
        let h2k = "environment.heat_transfer_quadratic";
        let h = self.q(hk)?;
        let h2 = self.q(h2k)?;
        // a still fluid (0, the default) is the natural correlation alone, exactly
        let flow = self.q_def("environment.flow_speed")?;
        let Some(cooling) = Cooling::select(fluid, flow, h, h2) else {
            return Err(self.err(
                h2k,
                "needs environment.heat_transfer too (it is h0 of h = h0 + h2 T_C²)",
            ));
        };
        if h.is_some() && self.is_set("environment.medium") {
            self.warn(
                "environment.medium",
                "is not used: environment.heat_transfer replaces the medium's correlation",
            );
        }
        if h.is_some() && self.is_set("environment.flow_speed") {
            self.warn(
                "environment.flow_speed",
                "is not used: environment.heat_transfer replaces the medium's correlations",
            );
        }
        let ck = "environment.thermal_C";
        let ak2 = "environment.thermal_a";
        let lumped = match (self.q(ck)?, self.q(ak2)?) {
            (Some(c), Some(a)) => Some(LumpedThermal { c, a }),
            (None, None) => None,
            (Some(_), None) => {
                return Err(self.err(ck, "needs environment.thermal_a too: give both or neither"))
            }
            (None, Some(_)) => {
                return Err(self.err(ak2, "needs environment.thermal_C too: give both or neither"))
            }
        };
        let env = Environment {
            ambient,
            cooling,
            lumped,
        };
        env.validate()
            .map_err(|e| self.located(&e, |f| format!("environment.{f}")))?;
        Ok(env)
    }

    /// Warns when user-entered C and a give a steady temperature rise C i²/a outside 1–500 K.
    pub(super) fn lumped_check(&mut self, env: &Environment, act: &ActuatorSpec, drive: &Drive) {
        let Some(l) = env.lumped else { return };
        let (current, duty) = match drive {
            Drive::Constant { current } | Drive::Pulse { current, .. } => (*current, 1.0),
            Drive::Pwm { current, duty, .. } => (*current, *duty),
            _ => return,
        };
        let i = current / act.paths as f64;
        let rise = l.c * i * i * duty / l.a;
        if i != 0.0 && !(1.0..=500.0).contains(&rise) {
            self.warn(
                "environment.thermal_C",
                format!(
                    "C i²/a = {} K for {} A per fibre{}, outside 1–500 K",
                    fmt_num(rise),
                    fmt_num(i),
                    if duty < 1.0 { " (duty-averaged)" } else { "" }
                ),
            );
        }
    }
}
