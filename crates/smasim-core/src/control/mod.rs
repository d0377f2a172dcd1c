//! Closed-loop control over the stepping simulation: a sampled controller ticking at a
//! fixed rate, each tick an integrator breakpoint (`Simulation::advance_to`), so the command changes
//! exactly at t_k = k/rate. Each tick: read the model's sample, form the measured quantity (stroke,
//! force, temperature, resistance, or a stroke estimated from the resistance through a
//! [`Calibration`]), add seeded Gaussian noise and quantise it, compare it with the set-point
//! [`Profile`], let the [`Law`] choose a command, cut it to zero on any side at or above
//! `max_temperature`, and apply it as a current, a voltage or a PWM duty.
//!
//! Sign conventions: the error is e = r − y (e = y − r with `invert`, for a plant whose measured
//! quantity falls as it is heated); a positive command heats the actuator (unit 0), a negative one
//! the antagonist (unit 1) of an antagonistic pair.
//!
//! **Temperature cut-off bound.** A side at or above `max_temperature` at a tick gets no heat until
//! the next tick. While heated, dT/dt ≤ C_max i_f,max² (cooling ≥ 0 above ambient; the latent heat of
//! M→A absorbs heat), with C_max = ρ_e,max (1 + ε_cap)²/(ρ c_p s²) (PHYSICS §1.4, ε_cap = 10 %) or the
//! lumped C, so no side can exceed `max_temperature` + C_max i_f,max²/rate
//! ([`tick_temperature_rise`]); a spec whose rise exceeds [`MAX_TICK_RISE`] is refused.

pub mod law;
pub mod profile;
pub mod sensing;
pub mod tune;

#[cfg(test)]
mod tests;

pub use law::{Controller, Law, Pid};
pub use profile::Profile;
pub use sensing::{calibrate, Calibrate, Calibration};
pub use tune::{tune, tune_and_run, Tuned};

use crate::error::{Invalid, Result};
use crate::model::drive::{Drive, Source, Supply};
use crate::model::thermal::ZERO_CELSIUS;
use crate::scenario::Scenario;
use crate::sim::{Outcome, Sample, Simulation};

/// Most controller ticks in one run (each is an integrator breakpoint).
pub const MAX_TICKS: f64 = 2e6;
/// Most PWM edges (two a carrier period) in one run with duty output.
pub const MAX_EDGES: f64 = 4e6;
/// Highest controller rate, Hz.
pub const MAX_RATE: f64 = 1e6;
/// Largest temperature rise over one tick allowed by the cut-off bound, K.
pub const MAX_TICK_RISE: f64 = 10.0;
/// Strain cap in the cut-off bound's resistance, (1 + ε_cap)² with ε_cap = 10 % (above any NiTi
/// working strain).
pub const STRAIN_CAP: f64 = 0.10;
/// Default cut-off, 150 °C: above the A_f of the Flexinol LT/HT and lgh97 presets, far below the
/// 500 °C shape-setting temperature. K.
pub const DEFAULT_MAX_TEMPERATURE: f64 = 423.15;

/// The quantity the controller measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// Contraction from the length at t = 0, m.
    Stroke,
    /// Pull on the load, N.
    Force,
    /// Fibre temperature of the actuator, K.
    Temperature,
    /// Terminal resistance, Ω (or, with a calibration, the stroke estimated from it, m).
    Resistance,
}

impl Measure {
    /// The config name (`measure`).
    pub fn name(&self) -> &'static str {
        match self {
            Measure::Stroke => "stroke",
            Measure::Force => "force",
            Measure::Temperature => "temperature",
            Measure::Resistance => "resistance",
        }
    }
}

/// What the command is at the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Output {
    /// A terminal current in [0, max_current], A.
    Current,
    /// A source voltage in [0, max_voltage] behind `source_resistance` (current limited to
    /// max_current), V.
    Voltage,
    /// A PWM duty in [0, 1] of a max_current pulse train (or of `pwm_voltage` pulses behind
    /// `source_resistance`) at `carrier` Hz, each tick's train starting at the tick.
    Duty { carrier: f64 },
}

impl Output {
    /// The config name (`output`).
    pub fn name(&self) -> &'static str {
        match self {
            Output::Current => "current",
            Output::Voltage => "voltage",
            Output::Duty { .. } => "duty",
        }
    }
}

/// Gaussian sensor noise with a seed ([`crate::random::Normal`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Standard deviation, measured units.
    pub std_dev: f64,
    pub seed: u64,
}

/// A closed-loop experiment on a scenario (SI; temperatures in K).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSpec {
    /// The law (`kind` = "pid", "onoff", "vsc", with its gains).
    pub kind: Law,
    pub measure: Measure,
    /// Set-point in the measured units (a stroke, m, with a calibration).
    pub setpoint: Profile,
    /// Controller tick rate, Hz.
    pub rate: f64,
    pub output: Output,
    /// Largest terminal current, A (the PWM amplitude for duty output; ∞: none, voltage output only).
    pub max_current: f64,
    /// Largest terminal voltage, V (∞: none, except for voltage output).
    pub max_voltage: f64,
    /// Temperature cut-off, K: no heat on a side at or above it.
    pub max_temperature: f64,
    /// Drive the scenario's antagonist too: a negative command heats it.
    pub antagonistic: bool,
    /// The measured quantity falls as the actuator is heated (e = y − r).
    pub invert: bool,
    pub noise: Option<Noise>,
    /// Quantisation step of the measurement (0: none), measured units.
    pub quantisation: f64,
    /// With `measure = resistance`: estimate the stroke from the resistance.
    pub calibration: Option<Calibration>,
    /// With duty output: the pulses are this supply voltage (V) behind `source_resistance`, not a
    /// `max_current` current (None: a current).
    pub pwm_voltage: Option<f64>,
    /// Source resistance R_s of a voltage supply (voltage output, or duty with `pwm_voltage`), Ω:
    /// I = V/(R_s + R(t)).
    pub source_resistance: f64,
}

impl ControlSpec {
    /// The measured quantity for people: (offset, scale, unit) with shown = (si − offset)·scale
    /// (stroke in mm, force in N, temperature in °C, resistance in Ω; a calibrated resistance is a
    /// stroke).
    pub fn display(&self) -> (f64, f64, &'static str) {
        match (self.measure, self.calibration.is_some()) {
            (Measure::Stroke, _) | (Measure::Resistance, true) => (0.0, 1e3, "mm"),
            (Measure::Force, _) => (0.0, 1.0, "N"),
            (Measure::Temperature, _) => (ZERO_CELSIUS, 1.0, "°C"),
            (Measure::Resistance, false) => (0.0, 1.0, "Ω"),
        }
    }

    /// The SI unit of the measured quantity's differences (the tracking errors).
    pub fn error_unit(&self) -> &'static str {
        match (self.measure, self.calibration.is_some()) {
            (Measure::Stroke, _) | (Measure::Resistance, true) => "m",
            (Measure::Force, _) => "N",
            (Measure::Temperature, _) => "K",
            (Measure::Resistance, false) => "ohm",
        }
    }

    /// The unit of the command at the plant.
    pub fn command_unit(&self) -> &'static str {
        match self.output {
            Output::Current => "A",
            Output::Voltage => "V",
            Output::Duty { .. } => "duty",
        }
    }

    /// A spec with no antagonist, noise, quantisation or calibration, no current or voltage limit
    /// and the default cut-off; set the limit the output needs.
    pub fn new(kind: Law, measure: Measure, setpoint: Profile, rate: f64, output: Output) -> Self {
        ControlSpec {
            kind,
            measure,
            setpoint,
            rate,
            output,
            max_current: f64::INFINITY,
            max_voltage: f64::INFINITY,
            max_temperature: DEFAULT_MAX_TEMPERATURE,
            antagonistic: false,
            invert: false,
            noise: None,
            quantisation: 0.0,
            calibration: None,
            pwm_voltage: None,
            source_resistance: 0.0,
        }
    }

    /// Whether the plant sees a voltage source (voltage output, or a voltage PWM).
    pub fn voltage_source(&self) -> bool {
        matches!(self.output, Output::Voltage) || self.pwm_voltage.is_some()
    }

    /// The supply of a controlled side: a current source, or a voltage behind `source_resistance`,
    /// with the spec's limits.
    fn supply(&self) -> Supply {
        Supply {
            source: if self.voltage_source() {
                Source::Voltage {
                    source_resistance: self.source_resistance,
                }
            } else {
                Source::Current
            },
            max_current: self.max_current,
            max_voltage: self.max_voltage,
        }
    }

    /// The source voltage at full command, V (max_voltage for voltage output, the PWM's supply).
    fn full_voltage(&self) -> f64 {
        self.pwm_voltage.unwrap_or(self.max_voltage)
    }

    /// Checks the spec on its own, naming the field of the `control` part at fault.
    pub fn validate(&self) -> std::result::Result<(), Invalid> {
        let bad = |field: &'static str, v: f64, m: String| {
            Err(Invalid::message("control", field, None, v, m))
        };
        if !(self.rate.is_finite() && self.rate > 0.0) {
            return bad(
                "rate",
                self.rate,
                format!("must be > 0 Hz, found {}", self.rate),
            );
        }
        if self.rate > MAX_RATE {
            return bad(
                "rate",
                self.rate,
                format!(
                    "{} Hz is above the {MAX_RATE:.0e} Hz a controller may tick at",
                    self.rate
                ),
            );
        }
        self.kind.validate()?;
        self.setpoint.validate()?;
        let positive =
            |field: &'static str, v: f64, finite: bool| -> std::result::Result<(), Invalid> {
                if v > 0.0 && !v.is_nan() && (!finite || v.is_finite()) {
                    Ok(())
                } else {
                    bad(
                        field,
                        v,
                        format!(
                            "must be {}> 0 for output = \"{}\", found {v}",
                            if finite { "finite and " } else { "" },
                            self.output.name()
                        ),
                    )
                }
            };
        match self.output {
            Output::Current => positive("max_current", self.max_current, true)?,
            Output::Voltage => {
                positive("max_voltage", self.max_voltage, true)?;
                positive("max_current", self.max_current, false)?;
            }
            Output::Duty { carrier } => {
                match self.pwm_voltage {
                    Some(v) => {
                        if !(v.is_finite() && v > 0.0) {
                            return bad(
                                "supply_voltage",
                                v,
                                format!("must be finite and > 0, found {v}"),
                            );
                        }
                        positive("max_current", self.max_current, false)?;
                    }
                    None => positive("max_current", self.max_current, true)?,
                }
                positive("carrier", carrier, true)?;
            }
        }
        if let (Some(v), false) = (self.pwm_voltage, matches!(self.output, Output::Duty { .. })) {
            return bad(
                "supply_voltage",
                v,
                format!(
                    "is the PWM's supply: it needs output = \"duty\", found \"{}\"",
                    self.output.name()
                ),
            );
        }
        if !(self.source_resistance.is_finite() && self.source_resistance >= 0.0) {
            return bad(
                "source_resistance",
                self.source_resistance,
                format!("must be finite and ≥ 0, found {}", self.source_resistance),
            );
        }
        if !matches!(self.output, Output::Voltage) {
            positive("max_voltage", self.max_voltage, false)?;
        }
        if !(self.max_temperature.is_finite() && self.max_temperature > 0.0) {
            return bad(
                "max_temperature",
                self.max_temperature,
                format!(
                    "must be a finite absolute temperature > 0 K, found {} K",
                    self.max_temperature
                ),
            );
        }
        if let Some(n) = self.noise {
            if !(n.std_dev.is_finite() && n.std_dev >= 0.0) {
                return bad(
                    "noise",
                    n.std_dev,
                    format!("must be finite and ≥ 0, found {}", n.std_dev),
                );
            }
        }
        if !(self.quantisation.is_finite() && self.quantisation >= 0.0) {
            return bad(
                "quantisation",
                self.quantisation,
                format!("must be finite and ≥ 0, found {}", self.quantisation),
            );
        }
        if let Some(c) = &self.calibration {
            if self.measure != Measure::Resistance {
                return bad(
                    "calibration",
                    f64::NAN,
                    format!(
                        "maps a resistance to a stroke: it needs measure = \"resistance\", found \"{}\"",
                        self.measure.name()
                    ),
                );
            }
            c.validate()?;
        }
        Ok(())
    }

    /// Checks the spec against the scenario it will run on: an antagonist to drive, the work
    /// (ticks and PWM edges) and the cut-off bound.
    pub fn validate_for(&self, sc: &Scenario) -> std::result::Result<(), Invalid> {
        self.validate()?;
        let bad = |field: &'static str, v: f64, m: String| {
            Err(Invalid::message("control", field, None, v, m))
        };
        if self.antagonistic && sc.antagonist.is_none() {
            return bad(
                "antagonistic",
                1.0,
                "needs a scenario with an antagonist (a load of kind \"antagonist\")".into(),
            );
        }
        let duration = sc.simulation.duration;
        let ticks = duration * self.rate;
        if ticks > MAX_TICKS {
            return bad(
                "rate",
                self.rate,
                format!(
                    "{} Hz over the simulation's duration of {duration} s is {ticks:.3e} ticks, above {MAX_TICKS:.0e}: lower the rate",
                    self.rate
                ),
            );
        }
        if let Output::Duty { carrier } = self.output {
            let edges = 2.0 * carrier * duration;
            if edges > MAX_EDGES {
                return bad(
                    "carrier",
                    carrier,
                    format!(
                        "{carrier} Hz over {duration} s is {edges:.3e} PWM edges, above {MAX_EDGES:.0e}: lower the carrier"
                    ),
                );
            }
        }
        let rise = tick_temperature_rise(sc, self);
        if rise > MAX_TICK_RISE {
            return bad(
                "rate",
                self.rate,
                format!(
                    "{} Hz lets a fibre heat by up to {rise:.3} K in one tick (C i_f² / rate at the largest current), above {MAX_TICK_RISE} K: raise the rate or lower the controller's max_current / max_voltage",
                    self.rate
                ),
            );
        }
        if self.max_temperature + rise >= sc.simulation.max_temperature {
            return bad(
                "max_temperature",
                self.max_temperature,
                format!(
                    "{:.1} °C plus one tick's rise ({rise:.3} K) reaches the simulation's max_temperature of {:.1} °C, where the run stops: lower the controller's cut-off",
                    self.max_temperature - ZERO_CELSIUS,
                    sc.simulation.max_temperature - ZERO_CELSIUS
                ),
            );
        }
        Ok(())
    }

    /// The measured value before noise and quantisation.
    fn raw(&self, s: &Sample) -> f64 {
        match self.measure {
            Measure::Stroke => s.stroke,
            Measure::Force => s.force,
            Measure::Temperature => s.temperature,
            Measure::Resistance => match &self.calibration {
                Some(c) => c.stroke(s.resistance),
                None => s.resistance,
            },
        }
    }

    /// The true value of what the set-point asks for (the true stroke when self-sensing).
    fn truth(&self, s: &Sample) -> f64 {
        match (self.measure, &self.calibration) {
            (Measure::Resistance, Some(_)) => s.stroke,
            _ => self.raw(s),
        }
    }

    /// The largest command, output units.
    fn limit(&self) -> f64 {
        match self.output {
            Output::Current => self.max_current,
            Output::Voltage => self.max_voltage,
            Output::Duty { .. } => 1.0,
        }
    }
}

/// The bound on one tick's temperature rise of a heated fibre, K: C_max i_f,max² / rate, with
/// C_max = ρ_e,max (1 + ε_cap)²/(ρ c_p s²) (or the lumped C), i_f,max = I_max / P and, for a
/// voltage source, I_max = min(max_current, V / (R_s + R_min)) with V the full voltage (max_voltage,
/// or the PWM's supply_voltage) and R_min the terminal resistance at the smaller resistivity and no
/// strain. The largest over the driven sides.
pub fn tick_temperature_rise(sc: &Scenario, spec: &ControlSpec) -> f64 {
    let m = &sc.material;
    let mut units = vec![&sc.actuator];
    if spec.antagonistic {
        if let Some(a) = &sc.antagonist {
            units.push(&a.actuator);
        }
    }
    let temps = [sc.environment.ambient, spec.max_temperature + MAX_TICK_RISE];
    let rho = |xi: f64| temps.map(|t| m.resistivity(xi, t));
    let rho_max = rho(0.0).into_iter().chain(rho(1.0)).fold(0.0, f64::max);
    let rho_min = rho(0.0)
        .into_iter()
        .chain(rho(1.0))
        .fold(f64::INFINITY, f64::min);
    units
        .iter()
        .map(|u| {
            let s = u.geometry.fiber_area();
            let c = match sc.environment.lumped {
                Some(l) => l.c,
                None => {
                    rho_max * (1.0 + STRAIN_CAP).powi(2) / (m.density * m.specific_heat * s * s)
                }
            };
            let i_max = match spec.voltage_source() {
                true => {
                    let r_fibre = match sc.environment.lumped {
                        Some(l) => l.c * u.fiber_segment_mass(m) * m.specific_heat,
                        None => rho_min * u.geometry.memorized_fiber_length() / s,
                    };
                    spec.max_current.min(
                        spec.full_voltage()
                            / (spec.source_resistance + u.terminal_resistance(r_fibre)),
                    )
                }
                false => spec.max_current,
            };
            let i_f = i_max / u.paths as f64;
            c * i_f * i_f / spec.rate
        })
        .fold(0.0, f64::max)
}

/// One controller tick: the instant, the set-point, the measured value (after noise and
/// quantisation), the true value of the controlled quantity and the command (output units; < 0
/// heats the antagonist).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record {
    pub time: f64,
    pub setpoint: f64,
    pub measured: f64,
    pub truth: f64,
    pub command: f64,
}

/// Tracking figures of a closed-loop run, on the true controlled quantity (the true stroke when
/// self-sensing), at the ticks.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ControlSummary {
    /// √(mean over ticks of (r − y)²), measured units.
    pub tracking_rms_error: f64,
    /// max over ticks of |r − y|.
    pub tracking_max_error: f64,
    /// max(0, max_{t ≥ t_s} d (y − r_end)) / |r_end − r_from| with d = sign(r_end − r_from): the
    /// overshoot past the final set-point as a fraction of the last move (0 for none). The move
    /// starts at r_from, where the set-point's final monotone run over the ticks begins (a step's
    /// initial value, a ramp's start, the last knot where a table turns), or at the response at
    /// t_s when the set-point never moves over the ticks (a step at 0: y₀); t_s = the profile's
    /// `settles_from` (None for a periodic profile, which has no final set-point).
    pub overshoot: Option<f64>,
    /// From t_s to the first tick after which |y − r_end| ≤ 2 % of the last move for good, s (None:
    /// not settled by the end, or a periodic profile).
    pub settling_time_s: Option<f64>,
    /// Mean of r − y over the ticks of the last 10 % of the run.
    pub steady_state_error: f64,
    /// √(mean of (measured − y)²): the sensing error (noise, quantisation, calibration).
    pub sensing_rms_error: f64,
    /// Peak fibre temperature of either side: the actuator's on every step, the antagonist's at the
    /// ticks and trace rows, °C.
    pub peak_temperature_C: f64,
    /// Electrical energy in (both sides), J.
    pub energy_J: f64,
}

/// A closed-loop run: the simulation's outcome, a record per tick and the tracking figures.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    pub outcome: Outcome,
    pub records: Vec<Record>,
    pub summary: ControlSummary,
}

impl ClosedLoop {
    /// (setpoint, measured, command) beside each trace row: the record of the last tick before the
    /// row's time (the command is held between ticks; a row exactly at a tick is written as the
    /// integrator reaches it, with the current up to it, so it shows the previous tick; the row at
    /// t = 0 shows tick 0).
    /// The trace's extra columns, written after the open-loop ones.
    pub const COLUMNS: [&'static str; 3] = ["setpoint", "measured", "command"];

    /// Each trace row with (setpoint, measured, command) appended, the first two in the trace's
    /// units (a temperature in °C, as the trace's own temperatures; others SI).
    pub fn rows<'a>(
        &'a self,
        spec: &ControlSpec,
        antagonist: bool,
    ) -> impl Iterator<Item = Vec<f64>> + 'a {
        let offset = spec.display().0;
        self.outcome
            .samples
            .iter()
            .zip(self.columns())
            .map(move |(s, c)| {
                let mut row = crate::trace::row(s, antagonist);
                row.extend([c[0] - offset, c[1] - offset, c[2]]);
                row
            })
    }

    pub fn columns(&self) -> Vec<[f64; 3]> {
        self.outcome
            .samples
            .iter()
            .map(|s| {
                let k = self
                    .records
                    .partition_point(|r| r.time < s.time * (1.0 - 1e-12));
                let r = &self.records[k.saturating_sub(1)];
                [r.setpoint, r.measured, r.command]
            })
            .collect()
    }
}

/// The plant a closed loop drives: the commanded drive itself, or, with duty output, the PWM
/// train's power average (for current and voltage output the two are the same).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Plant {
    /// The drive as commanded: with duty output each tick's pulse train, every edge an integrator
    /// breakpoint.
    #[default]
    Full,
    /// Each tick's train replaced by the constant drive of the same mean Joule power
    /// ([`averaged_amplitude`]): no edges, no ripple. `--tune` searches on it.
    PowerAveraged,
}

impl Plant {
    /// How the output and the summary name it.
    pub fn name(&self) -> &'static str {
        match self {
            Plant::Full => "full",
            Plant::PowerAveraged => "power-averaged PWM",
        }
    }
}

/// Power-averaged PWM amplitude: √d·A (A or V), so i²R = d I² R, or d V² R/(R_s + R)², the train's mean power at fixed R [PHYSICS §1.8].
/// Valid while the carrier period 1/f_c ≪ the thermal time constant; it drops the ripple
/// C i² d (1 − d)/f_c ≤ C i²/(4 f_c), K.
pub fn averaged_amplitude(duty: f64, amplitude: f64) -> f64 {
    duty.clamp(0.0, 1.0).sqrt() * amplitude
}

/// Applies command u to side k (k = 0 actuator, 1 antagonist) with magnitude |u| ≥ 0, on `plant`
/// (`supply` the run's supply of the side).
fn apply(
    sim: &mut Simulation,
    spec: &ControlSpec,
    plant: Plant,
    supply: &Supply,
    k: usize,
    u: f64,
    t: f64,
) -> Result<()> {
    let amplitude = spec.pwm_voltage.unwrap_or(spec.max_current);
    let drive = match spec.output {
        Output::Current | Output::Voltage => Drive::Constant { current: u },
        Output::Duty { carrier } => {
            if u <= 0.0 {
                Drive::Off
            } else if u >= 1.0 {
                if plant == Plant::PowerAveraged {
                    sim.set_supply(k, *supply)?;
                }
                Drive::Constant { current: amplitude }
            } else if plant == Plant::PowerAveraged {
                // the on-phase current min(A/(R_s + R), I_max, V_max/R) scaled by √d as a whole
                let s = averaged_amplitude(u, 1.0);
                sim.set_supply(
                    k,
                    Supply {
                        max_current: s * supply.max_current,
                        max_voltage: s * supply.max_voltage,
                        ..*supply
                    },
                )?;
                Drive::Constant {
                    current: averaged_amplitude(u, amplitude),
                }
            } else {
                // enough periods to reach the next tick; the next tick replaces the train
                let count = (carrier / spec.rate).ceil() as u32 + 1;
                Drive::Pwm {
                    current: amplitude,
                    period: 1.0 / carrier,
                    duty: u,
                    count: Some(count),
                    start: t,
                }
            }
        }
    };
    sim.set_drive(k, drive)
}

/// Runs the closed loop on a scenario from t = 0 to `[simulation] duration` (the scenario's own
/// drives of the controlled sides are replaced from the first tick).
pub fn run(sc: &Scenario, spec: &ControlSpec) -> Result<ClosedLoop> {
    run_on(sc, spec, Plant::Full)
}

/// [`run`] on a chosen plant: with duty output, `Plant::PowerAveraged` drives each tick's
/// power-averaged constant instead of its pulse train (other outputs are the same on either).
pub fn run_on(sc: &Scenario, spec: &ControlSpec, plant: Plant) -> Result<ClosedLoop> {
    spec.validate_for(sc)?;
    let mut sim = Simulation::new(sc)?;
    let sides = if spec.antagonistic { 2 } else { 1 };
    let supply = spec.supply();
    for k in 0..sides {
        sim.set_supply(k, supply)?;
    }
    let dt = 1.0 / spec.rate;
    let duration = sc.simulation.duration;
    let ticks = ((duration * spec.rate) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    let hi = spec.limit();
    let lo = if spec.antagonistic { -hi } else { 0.0 };
    let sign = if spec.invert { -1.0 } else { 1.0 };
    let mut ctrl = Controller::new(spec.kind, dt);
    let mut rng = spec.noise.map(|n| crate::random::Normal::with_seed(n.seed));
    let mut records = Vec::with_capacity(ticks);
    let mut antagonist_peak = f64::NEG_INFINITY;
    for k in 0..ticks {
        let t = k as f64 / spec.rate;
        sim.advance_to(t)?;
        let s = sim.sample()?;
        let truth = spec.truth(&s);
        let mut y = spec.raw(&s);
        if let (Some(n), Some(rng)) = (spec.noise, rng.as_mut()) {
            y += rng.with_sd(n.std_dev);
        }
        if spec.quantisation > 0.0 {
            y = spec.quantisation * (y / spec.quantisation).round();
        }
        let r = spec.setpoint.value(s.time);
        let mut u = ctrl.command(sign * (r - y), sign * y, lo, hi);
        // the cut-off: no heat on a side at or above max_temperature (its hottest point, or measured)
        let measured_t = (spec.measure == Measure::Temperature).then_some(y);
        let t0 = s
            .temperature_max
            .max(measured_t.unwrap_or(f64::NEG_INFINITY));
        let t1 = s.antagonist.map_or(f64::NEG_INFINITY, |a| a.0);
        antagonist_peak = antagonist_peak.max(t1);
        if (u > 0.0 && t0 >= spec.max_temperature) || (u < 0.0 && t1 >= spec.max_temperature) {
            u = 0.0;
        }
        apply(&mut sim, spec, plant, &supply, 0, u.max(0.0), s.time)?;
        if spec.antagonistic {
            apply(&mut sim, spec, plant, &supply, 1, (-u).max(0.0), s.time)?;
        }
        records.push(Record {
            time: s.time,
            setpoint: r,
            measured: y,
            truth,
            command: u,
        });
    }
    sim.advance_to(duration)?;
    let outcome = sim.finish()?;
    for s in &outcome.samples {
        if let Some(a) = s.antagonist {
            antagonist_peak = antagonist_peak.max(a.0);
        }
    }
    let summary = summarize(
        &records,
        spec.setpoint.settles_from(),
        duration,
        outcome
            .summary
            .peak_temperature_C
            .max(antagonist_peak - ZERO_CELSIUS),
        outcome.summary.energy_J,
    );
    Ok(ClosedLoop {
        outcome,
        records,
        summary,
    })
}

/// The tracking figures of a run's records (see [`ControlSummary`]).
pub fn summarize(
    records: &[Record],
    settles_from: Option<f64>,
    duration: f64,
    peak_temperature_c: f64,
    energy: f64,
) -> ControlSummary {
    let n = records.len().max(1) as f64;
    let err = |r: &Record| r.setpoint - r.truth;
    let tracking_rms_error = (records.iter().map(|r| err(r).powi(2)).sum::<f64>() / n).sqrt();
    let tracking_max_error = records.iter().map(|r| err(r).abs()).fold(0.0, f64::max);
    let sensing_rms_error = (records
        .iter()
        .map(|r| (r.measured - r.truth).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let last = records[records.len() - 1];
    let r_end = last.setpoint;
    let ts = settles_from.unwrap_or(0.0);
    let after: Vec<&Record> = records.iter().filter(|r| r.time >= ts).collect();
    // the last move: the set-point's final monotone run (back from the end, holds included), or,
    // when the set-point never moves over the ticks, from the response at t_s
    let mut r_from = r_end;
    let mut dir = 0.0;
    for r in records.iter().rev() {
        let s = (r.setpoint - r_from).signum();
        if r.setpoint == r_from {
            continue;
        }
        if dir == 0.0 {
            dir = s;
        }
        if s != dir {
            break;
        }
        r_from = r.setpoint;
    }
    let y_s = after.first().map_or(last.truth, |r| r.truth);
    let from = if r_from != r_end { r_from } else { y_s };
    let span = (r_end - from).abs();
    let d = (r_end - from).signum();
    let overshoot = settles_from.map(|_| {
        if span > 0.0 {
            after
                .iter()
                .map(|r| d * (r.truth - r_end))
                .fold(0.0, f64::max)
                / span
        } else {
            0.0
        }
    });
    let settling_time_s = settles_from.and_then(|ts| {
        let band = 0.02 * span;
        match after.iter().rposition(|r| (r.truth - r_end).abs() > band) {
            None => Some(0.0),
            Some(j) if j + 1 < after.len() => Some(after[j + 1].time - ts),
            Some(_) => None,
        }
    });
    let tail: Vec<f64> = records
        .iter()
        .filter(|r| r.time >= 0.9 * duration)
        .map(err)
        .collect();
    let steady_state_error = if tail.is_empty() {
        err(&last)
    } else {
        tail.iter().sum::<f64>() / tail.len() as f64
    };
    ControlSummary {
        tracking_rms_error,
        tracking_max_error,
        overshoot,
        settling_time_s,
        steady_state_error,
        sensing_rms_error,
        peak_temperature_C: peak_temperature_c,
        energy_J: energy,
    }
}
