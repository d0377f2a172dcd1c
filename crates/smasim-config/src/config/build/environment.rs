//! `[environment]`: the ambient and the cooling law (a medium's correlation, a constant or
//! quadratic h, or LGH97's lumped C and a).

use super::{ConfigError, B};
use crate::config::key;
use crate::model::actuator::ActuatorSpec;
use crate::model::drive::Drive;
use crate::model::thermal::{Cooling, Fluid, ZERO_CELSIUS};
use crate::scenario::{Environment, LumpedThermal};
use crate::units::{fmt_num, format_quantity, Dimension};

impl B<'_> {
    pub(super) fn environment(&mut self) -> Result<Environment, ConfigError> {
        let ak = &key::environment::ambient;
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
        let cooling = self.cooling()?;
        let lumped = self.lumped()?;
        let env = Environment {
            ambient,
            cooling,
            lumped,
        };
        env.validate()
            .map_err(|e| self.located(&e, |f| format!("environment.{f}")))?;
        Ok(env)
    }

    /// The convection law: the medium's correlation (natural, or blended with a cross-flow), or a
    /// constant or quadratic h that replaces it.
    fn cooling(&mut self) -> Result<Cooling, ConfigError> {
        // the schema admits only the fluids' names
        let fluid = Fluid::from_name(self.text(&key::environment::medium)?).unwrap_or(Fluid::Air);
        let hk = &key::environment::heat_transfer;
        let h2k = &key::environment::heat_transfer_quadratic;
        let h = self.q(hk)?;
        let h2 = self.q(h2k)?;
        // a still fluid (0, the default) is the natural correlation alone, exactly
        let flow = self.q_def(&key::environment::flow_speed)?;
        let Some(cooling) = Cooling::select(fluid, flow, h, h2) else {
            return Err(self.err(
                h2k,
                format!(
                    "needs {} too (it is h0 of h = h0 + h2 T_C²)",
                    key::environment::heat_transfer
                ),
            ));
        };
        if h.is_some() && self.is_set(&key::environment::medium) {
            self.warn(
                &key::environment::medium,
                format!(
                    "is not used: {} replaces the medium's correlation",
                    key::environment::heat_transfer
                ),
            );
        }
        if h.is_some() && self.is_set(&key::environment::flow_speed) {
            self.warn(
                &key::environment::flow_speed,
                format!(
                    "is not used: {} replaces the medium's correlations",
                    key::environment::heat_transfer
                ),
            );
        }
        Ok(cooling)
    }

    /// LGH97's lumped C and a, both or neither.
    fn lumped(&mut self) -> Result<Option<LumpedThermal>, ConfigError> {
        let ck = &key::environment::thermal_C;
        let ak2 = &key::environment::thermal_a;
        Ok(match (self.q(ck)?, self.q(ak2)?) {
            (Some(c), Some(a)) => Some(LumpedThermal { c, a }),
            (None, None) => None,
            (Some(_), None) => {
                return Err(self.err(
                    ck,
                    format!(
                        "needs {} too: give both or neither",
                        key::environment::thermal_a
                    ),
                ))
            }
            (None, Some(_)) => {
                return Err(self.err(
                    ak2,
                    format!(
                        "needs {} too: give both or neither",
                        key::environment::thermal_C
                    ),
                ))
            }
        })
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
                &key::environment::thermal_C,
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
