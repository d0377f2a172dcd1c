//! Speed of a design from real transient simulations: the actuator held at its rest length (the
//! extended end of the stroke, where the design pulls `force_N` hot) under a constant current per
//! fibre switched on at t = 0. The rise time is `simulate`'s for a blocked output: until the pull has
//! risen by 90 % of its largest rise. The cooling time is the fall time of a second run whose current
//! is switched off at that rise time: until the pull is back within 10 % of its cold value.
//! (A dead weight would not do: with equal moduli, as in the LGH97 preset, a lightly loaded fibre
//! does not move at all, and a strong design's cold pull can exceed the requirement.)

use super::{speed::heating_constants, Design, Speed};
use crate::error::{Error, Result};
use crate::model::actuator::ActuatorSpec;
use crate::model::drive::Drive;
use crate::model::load::Load;
use crate::model::material::Material;
use crate::scenario::{Environment, Scenario, SimulationSettings};
use crate::sim::simulate;

/// The simulated speed of one design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedResult {
    /// s; None when the pull never reaches the required force at this current.
    pub rise_time: Option<f64>,
    /// s; None when it does not cool back within the simulated horizon.
    pub cooling_time: Option<f64>,
}

/// A design lifting `load` at a drive given per fibre (one electrical path per helical fibre).
pub fn scenario(
    m: &Material,
    d: &Design,
    speed: &Speed,
    load: Load,
    drive_per_fiber: Drive,
    duration: f64,
) -> Result<Scenario> {
    let geometry = d
        .to_geometry()
        .map_err(|e| Error::Input(format!("design cannot be built: {e}")))?;
    let paths = 2 * d.notches;
    let scale = paths as f64;
    let drive = match drive_per_fiber {
        Drive::Constant { current } => Drive::Constant {
            current: current * scale,
        },
        Drive::Pulse {
            current,
            width,
            start,
        } => Drive::Pulse {
            current: current * scale,
            width,
            start,
        },
        other => other,
    };
    Ok(Scenario {
        name: format!(
            "{}d-{}n-{:.0}deg-{:.0}um",
            d.disks,
            d.notches,
            d.offset_angle_deg,
            d.fiber_diameter_m * 1e6
        ),
        material: m.clone(),
        actuator: ActuatorSpec {
            geometry,
            paths,
            springs: None,
        },
        environment: Environment {
            ambient: speed.ambient,
            cooling: speed.cooling.clone(),
            lumped: None,
        },
        load,
        antagonist: None,
        drive,
        simulation: SimulationSettings {
            duration,
            output_interval: duration / 4000.0,
            ..SimulationSettings::default()
        },
    })
}

/// Simulated rise and cooling times of a design held at its rest length (SI).
pub fn speed(m: &Material, d: &Design, speed: &Speed) -> Result<SpeedResult> {
    let (c, a) = heating_constants(m, d.fiber_diameter_m, speed);
    let i = speed.current_per_fiber;
    // time scale: adiabatic heating to A_f + 30 K, at least 1 ms, at most 10 time constants
    let dt_needed = (m.austenite_finish + 30.0 - speed.ambient).max(1.0);
    let horizon = (4.0 * dt_needed / (c * i * i)).clamp(1e-3, 10.0 / a);
    let heat = simulate(&scenario(
        m,
        d,
        speed,
        Load::Blocked,
        Drive::Constant { current: i },
        horizon,
    )?)?;
    let Some(t_r) = heat.summary.rise_time_s else {
        return Ok(SpeedResult {
            rise_time: None,
            cooling_time: None,
        });
    };
    let cool_span = (8.0 / a).min(120.0);
    let pulse = Drive::Pulse {
        current: i,
        width: t_r,
        start: 0.0,
    };
    let run = simulate(&scenario(
        m,
        d,
        speed,
        Load::Blocked,
        pulse,
        t_r + cool_span,
    )?)?;
    Ok(SpeedResult {
        rise_time: Some(t_r),
        cooling_time: run.summary.fall_time_s,
    })
}
