//! Speed of an actuator from real transient simulations: the actuator held at its rest length (the
//! extended end of the stroke, where a design pulls `force_N` hot) under a constant current per
//! fibre switched on at t = 0. The rise time is `simulate`'s for a blocked output: until the pull has
//! risen by 90 % of its largest rise. The cooling time is the fall time of a second run whose current
//! is switched off at that rise time: until the pull is back within 10 % of its cold value.
//! (A dead weight would not do: with equal moduli, as in the LGH97 preset, a lightly loaded fibre
//! does not move at all, and a strong design's cold pull can exceed the requirement.)

use super::{speed::heating_constants, Design, Requirement, SearchOutcome, Speed};
use crate::curves::{self, CurvePoint, Family};
use crate::error::{Error, Result};
use crate::model::actuator::ActuatorSpec;
use crate::model::drive::Drive;
use crate::model::load::Load;
use crate::model::material::Material;
use crate::model::thermal::Cooling;
use crate::scenario::{Environment, Scenario, SimulationSettings};
use crate::sim::simulate;

/// The simulated speed of one actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedResult {
    /// s; None when the pull never rises at this current within the horizon.
    pub rise_time: Option<f64>,
    /// s; None when it does not cool back within the simulated horizon.
    pub cooling_time: Option<f64>,
}

/// The actuator of a design with one electrical path per helical fibre (2 N_n paths).
pub fn design_spec(d: &Design) -> Result<ActuatorSpec> {
    let geometry = d
        .to_geometry()
        .map_err(|e| Error::Input(format!("design cannot be built: {e}")))?;
    Ok(ActuatorSpec {
        geometry,
        paths: 2 * d.notches,
        springs: None,
    })
}

/// A scenario of `spec` against `load` with a drive given per fibre: the terminal drive is
/// `drive_per_fiber.scaled(paths)`, whatever its kind (constant, pulse, PWM, table; Off stays off).
pub fn scenario(
    m: &Material,
    spec: &ActuatorSpec,
    speed: &Speed,
    load: Load,
    drive_per_fiber: Drive,
    duration: f64,
) -> Scenario {
    // Every kind of drive: each path carries the per-fibre current, the terminals their sum.
    let drive = drive_per_fiber.scaled(spec.paths as f64);
    Scenario {
        name: "speed".into(),
        material: m.clone(),
        actuator: spec.clone(),
        environment: Environment {
            ambient: speed.ambient,
            cooling: speed.cooling.clone(),
            lumped: None,
        },
        load,
        inertia: None,
        antagonist: None,
        drive,
        supply: Default::default(),
        simulation: SimulationSettings {
            duration,
            output_interval: duration / 4000.0,
            sublayers: speed.model.sublayers,
            kinetics: speed.model.kinetics,
            ..SimulationSettings::default()
        },
    }
}

/// Resistance of one fibre of `spec` cold at its rest length, as a run of `speed.model` starts, Ω:
/// ξ on the major cooling branch at T∞ − (σ − σ_ref)/C_M and σ the rest stress at ξ (the
/// simulator's fixed point, four passes), with the oriented share of martensite formed under σ on
/// the transformation-strain law [PHYSICS §1, §2.6, §3.6].
pub fn cold_fiber_resistance(m: &Material, spec: &ActuatorSpec, speed: &Speed) -> f64 {
    use crate::model::constitutive::{Constitutive, StressStrainLaw};
    let law = Constitutive::with_sublayers(m, speed.model.sublayers);
    let kin = crate::model::phase::Kinetics::new(speed.model.kinetics, m);
    let rest = spec.geometry.rest_length();
    let strain = spec.geometry.kinematics(rest).strain;
    let mut xi = 1.0;
    let mut sigma = 0.0;
    for _ in 0..4 {
        sigma = spec.mechanics(&law, rest, xi).stress;
        xi = kin.cooling_branch(m.effective_temperatures(speed.ambient, sigma).1);
    }
    let share = if speed.model.sublayers.carries_transformation_strain() {
        law.orientation_share(sigma, xi, law.formed_strain(sigma, xi))
    } else {
        0.0
    };
    spec.fiber_resistance_oriented(m, xi, speed.ambient, strain, share)
}

/// Heating horizon: 4 × the adiabatic time to A_f + 30 K, between 1 ms and 10 time constants, s.
fn horizon(m: &Material, fiber_diameter: f64, speed: &Speed) -> (f64, f64) {
    let (c, a) = heating_constants(m, fiber_diameter, speed);
    let i = speed.current_per_fiber;
    let dt_needed = (m.austenite_finish + 30.0 - speed.ambient).max(1.0);
    let longest = (10.0 / a).max(1e-3);
    ((4.0 * dt_needed / (c * i * i)).min(longest).max(1e-3), a)
}

/// Duration of the constant-current run that times the rise ([`rise_time`]), s: long enough for
/// the pull to reach its full hot value, so the rise is to 90 % of that.
pub fn rise_horizon(m: &Material, fiber_diameter: f64, speed: &Speed) -> f64 {
    horizon(m, fiber_diameter, speed).0
}

/// Simulated rise time of an actuator held at its rest length, s (None if the pull never rises).
pub fn rise_time(m: &Material, spec: &ActuatorSpec, speed: &Speed) -> Result<Option<f64>> {
    let (span, _) = horizon(m, spec.geometry.fiber_diameter(), speed);
    let sc = scenario(
        m,
        spec,
        speed,
        Load::Blocked,
        Drive::Constant {
            current: speed.current_per_fiber,
        },
        span,
    );
    Ok(simulate(&sc)?.summary.rise_time_s)
}

/// Simulated rise and cooling times of an actuator held at its rest length (SI).
pub fn speed_of(m: &Material, spec: &ActuatorSpec, speed: &Speed) -> Result<SpeedResult> {
    let Some(t_r) = rise_time(m, spec, speed)? else {
        return Ok(SpeedResult {
            rise_time: None,
            cooling_time: None,
        });
    };
    let (_, a) = horizon(m, spec.geometry.fiber_diameter(), speed);
    let pulse = Drive::Pulse {
        current: speed.current_per_fiber,
        width: t_r,
        start: 0.0,
    };
    let run = simulate(&scenario(
        m,
        spec,
        speed,
        Load::Blocked,
        pulse,
        t_r + (8.0 / a).min(120.0),
    ))?;
    Ok(SpeedResult {
        rise_time: Some(t_r),
        cooling_time: run.summary.fall_time_s,
    })
}

/// Simulated rise and cooling times of a design (one path per helical fibre).
pub fn speed(m: &Material, d: &Design, speed: &Speed) -> Result<SpeedResult> {
    speed_of(m, &design_spec(d)?, speed)
}

/// The current per fibre whose simulated rise time is `target`, A: Brent's method (roots crate) on
/// t_rise(i) − target, which falls monotonically with i, bracketed between i_lo and i_hi.
pub fn current_for_rise(
    m: &Material,
    spec: &ActuatorSpec,
    base: &Speed,
    target: f64,
    i_lo: f64,
    i_hi: f64,
) -> Result<f64> {
    let mut failure: Option<Error> = None;
    let f = |i: f64| -> f64 {
        let sp = Speed {
            current_per_fiber: i,
            ..base.clone()
        };
        match rise_time(m, spec, &sp) {
            Ok(Some(t)) => t / target - 1.0,
            Ok(None) => 10.0,
            Err(e) => {
                failure.get_or_insert(e);
                f64::NAN
            }
        }
    };
    let mut conv = roots::SimpleConvergency {
        eps: 1e-6,
        max_iter: 80,
    };
    let root = roots::find_root_brent(i_lo, i_hi, f, &mut conv);
    if let Some(e) = failure {
        return Err(e);
    }
    root.map_err(|e| {
        Error::Run(format!(
            "no current in {i_lo:.3}–{i_hi:.3} A gives a {:.1} ms rise: {e:?}",
            target * 1e3
        ))
    })
}

/// Drive and surroundings for the speed simulations of reported designs: one current per fibre
/// for every design, or (`None`) for each design the current whose steady rise C i²/a is 200 K
/// ([`super::speed::default_current`]) for its own fibre.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedSettings {
    /// Current through every fibre, A; `None`: the 200 K current of each design's fibre.
    pub current_per_fiber: Option<f64>,
    /// Ambient temperature T∞, K.
    pub ambient: f64,
    /// Heat transfer to the surroundings.
    pub cooling: Cooling,
    /// The law and kinetics the speed runs simulate.
    pub model: super::Model,
}

impl SpeedSettings {
    /// The constant drive of one fibre diameter: the given current, or its 200 K current.
    pub fn for_fiber(&self, m: &Material, fiber_diameter: f64) -> Speed {
        let current_per_fiber = self.current_per_fiber.unwrap_or_else(|| {
            super::speed::default_current(m, fiber_diameter, self.ambient, &self.cooling)
        });
        Speed {
            current_per_fiber,
            ambient: self.ambient,
            cooling: self.cooling.clone(),
            model: self.model,
        }
    }
}

/// The search's designs with their simulated rise and cooling times ([`speed`], one run per
/// design, in parallel with the `parallel` feature; a design whose run fails gets neither), then
/// [`SearchOutcome::apply_rise_times`]: designs slower than `req.max_rise_time` dropped, and
/// re-ranked by rise time for `Objective::RiseTime`.
pub fn with_speeds(
    m: &Material,
    req: &Requirement,
    mut outcome: SearchOutcome,
    settings: &SpeedSettings,
) -> SearchOutcome {
    let simulate_one = |d: &Design| {
        speed(m, d, &settings.for_fiber(m, d.fiber_diameter_m))
            .map(|s| (s.rise_time, s.cooling_time))
            .unwrap_or((None, None))
    };
    #[cfg(feature = "parallel")]
    let speeds: Vec<(Option<f64>, Option<f64>)> = {
        use rayon::prelude::*;
        outcome.designs.par_iter().map(simulate_one).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let speeds: Vec<(Option<f64>, Option<f64>)> =
        outcome.designs.iter().map(simulate_one).collect();
    for (d, (rise, cool)) in outcome.designs.iter_mut().zip(&speeds) {
        d.rise_time_s = *rise;
        d.cooling_time_s = *cool;
    }
    outcome.apply_rise_times(req, |d| d.rise_time_s);
    outcome
}

/// Hot (ξ = 0) force against the extension from the memorized length of a design, over
/// 0 … 1.5 `stroke` in 61 points (`stroke` itself among them), as `curves` computes it.
pub fn hot_force_curve(
    m: &Material,
    d: &Design,
    speed: &Speed,
    stroke: f64,
) -> Result<Vec<CurvePoint>> {
    let spec = design_spec(d)?;
    let sc = scenario(m, &spec, speed, Load::Blocked, Drive::Off, 1.0);
    let xs = curves::extensions(1.5 * stroke, 61, Some(stroke));
    let mut c = curves::curves(&sc, &[Family::Fraction(0.0)], &xs);
    Ok(c.swap_remove(0).points)
}
