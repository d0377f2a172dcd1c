//! A validated, typed simulation scenario in SI units: what the configuration layer produces and
//! what the simulator, `check`, `curves`, sweeps and design consume. No file-format knowledge here.

use crate::error::{check, Invalid};
use crate::model::actuator::ActuatorSpec;
use crate::model::drive::{Drive, Supply};
use crate::model::load::{Inertia, Load};
use crate::model::material::Material;
use crate::model::phase::KineticsKind;
use crate::model::thermal::Cooling;
use crate::units::{format_quantity, Dimension};

/// Thermal constants entered directly in the paper's form dT/dt = C i² − a (T − T∞) [LGH97 eq. 2–4].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LumpedThermal {
    /// C = R/(ρ c_p V), K/(A²·s), per fibre.
    pub c: f64,
    /// a = hA/(ρ c_p V), 1/s.
    pub a: f64,
}

/// Surroundings of the actuator.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    /// Ambient temperature T∞, K.
    pub ambient: f64,
    /// Heat-transfer model.
    pub cooling: Cooling,
    /// If set, the paper's C and a replace the physical Joule heating and cooling.
    pub lumped: Option<LumpedThermal>,
}

/// The antagonist of a `[load] kind = "antagonist"` scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Antagonist {
    pub actuator: ActuatorSpec,
    /// Its own drive (Drive::Off: cold).
    pub drive: Drive,
    /// What its drive's waveform prescribes (a current by default).
    pub supply: Supply,
}

pub use crate::constants::{DEFAULT_MAX_STEPS, DEFAULT_MAX_TEMPERATURE};

/// Most axial nodes of a clamped wire's half-length (`[simulation] axial_nodes`).
pub const MAX_AXIAL_NODES: usize = 64;
/// Fewest axial nodes of a clamped wire's half-length.
pub const MIN_AXIAL_NODES: usize = 4;
/// Axial nodes on a clamped wire's half-length unless set: the steady profile then matches the fin
/// solution within 0.1 % in its mean and hottest rise on the graded grid (PHYSICS §1.9).
pub const DEFAULT_AXIAL_NODES: usize = 24;

/// How a straight wire's ends are held (PHYSICS §1.9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ends {
    /// No heat leaves through the ends: one temperature along the wire (the lumped model).
    Insulated,
    /// Both ends held at `temperature` (K; None: the ambient) by crimped terminals; the axial
    /// profile is solved on `nodes` nodes of the half-length.
    Clamped {
        temperature: Option<f64>,
        nodes: usize,
    },
}

/// Integrator settings.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSettings {
    /// Simulated time, s.
    pub duration: f64,
    /// Output interval of the trace, s.
    pub output_interval: f64,
    /// Relative tolerance of the adaptive integrator.
    pub rtol: f64,
    /// Absolute tolerance on temperature, K (ξ uses atol_T / 100 K).
    pub atol_temperature: f64,
    /// Largest internal step, s.
    pub max_step: f64,
    /// Fibre temperature at which a run stops as a failure, K.
    pub max_temperature: f64,
    /// Work budget: most integrator steps (accepted and rejected) in one run.
    pub max_steps: u64,
    /// Kinetic law.
    pub kinetics: KineticsKind,
    /// How the phases share the load (PHYSICS §3).
    pub sublayers: crate::model::constitutive::Sublayers,
    /// The wire's ends: insulated (lumped) or clamped (an axial profile).
    pub ends: Ends,
    /// Rounding width w of the transformation-strain law's max(ε_t, ξ D(σ)), –: 0 (the default)
    /// is the exact maximum with its sliding mode [PHYSICS §3.6]; > 0 rounds it (a reference).
    pub detwinning_width: f64,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            duration: 1.0,
            output_interval: 1e-3,
            rtol: 1e-6,
            atol_temperature: 1e-4,
            max_step: f64::INFINITY,
            max_temperature: DEFAULT_MAX_TEMPERATURE,
            max_steps: DEFAULT_MAX_STEPS,
            kinetics: KineticsKind::Ikuta {
                kappa: crate::model::phase::IKUTA_KAPPA,
            },
            sublayers: crate::model::constitutive::Sublayers::Parallel,
            ends: Ends::Insulated,
            detwinning_width: 0.0,
        }
    }
}

/// Everything needed to simulate one actuator against its load.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// A short name for outputs (the config file stem or the example name).
    pub name: String,
    pub material: Material,
    pub actuator: ActuatorSpec,
    pub environment: Environment,
    pub load: Load,
    /// A mass and damper on the output (None: quasi-static, the paper's model).
    pub inertia: Option<Inertia>,
    /// Present exactly when `load` is `Load::Antagonist`.
    pub antagonist: Option<Antagonist>,
    pub drive: Drive,
    /// What the drive's waveform prescribes (a current by default).
    pub supply: Supply,
    pub simulation: SimulationSettings,
}

impl Environment {
    /// Checks the surroundings (fields named as in the `[environment]` table): a positive, finite
    /// ambient; a finite flow speed ≥ 0; positive h (h2 ≥ 0) when given; positive lumped C and a.
    pub fn validate(&self) -> Result<(), Invalid> {
        const P: &str = "environment";
        use Dimension as D;
        check::positive(P, "ambient", self.ambient, D::Temperature)?;
        check::finite(P, "ambient", self.ambient, D::Temperature)?;
        self.cooling.validate()?;
        if let Some(l) = self.lumped {
            check::positive(P, "thermal_C", l.c, D::ThermalC)?;
            check::finite(P, "thermal_C", l.c, D::ThermalC)?;
            check::positive(P, "thermal_a", l.a, D::Rate)?;
            check::finite(P, "thermal_a", l.a, D::Rate)?;
        }
        Ok(())
    }
}

impl SimulationSettings {
    /// Checks the integrator settings (fields named as in the `[simulation]` table): positive
    /// duration, output interval (not above the duration), tolerances (rtol in (0, 0.1)), largest
    /// step and κ; a positive maximum temperature and step budget.
    pub fn validate(&self) -> Result<(), Invalid> {
        const P: &str = "simulation";
        use Dimension as D;
        check::positive(P, "duration", self.duration, D::Time)?;
        check::finite(P, "duration", self.duration, D::Time)?;
        check::positive(P, "output_interval", self.output_interval, D::Time)?;
        if self.output_interval > self.duration {
            return Err(Invalid::message(
                P,
                "output_interval",
                None,
                self.output_interval,
                format!(
                    "{} must not exceed the duration ({})",
                    format_quantity(self.output_interval, D::Time),
                    format_quantity(self.duration, D::Time)
                ),
            ));
        }
        if !(self.rtol > 0.0 && self.rtol < 0.1) {
            return Err(Invalid::expected(
                P,
                "rtol",
                self.rtol,
                D::Dimensionless,
                "a tolerance in (0, 0.1)",
            ));
        }
        check::positive(
            P,
            "atol_temperature",
            self.atol_temperature,
            D::TemperatureDifference,
        )?;
        check::finite(
            P,
            "atol_temperature",
            self.atol_temperature,
            D::TemperatureDifference,
        )?;
        check::positive(P, "max_step", self.max_step, D::Time)?;
        check::positive(P, "max_temperature", self.max_temperature, D::Temperature)?;
        check::finite(P, "max_temperature", self.max_temperature, D::Temperature)?;
        if self.max_steps == 0 {
            return Err(Invalid::expected(
                P,
                "max_steps",
                0.0,
                D::Dimensionless,
                "an integer >= 1",
            ));
        }
        check::non_negative(
            P,
            "detwinning_width",
            self.detwinning_width,
            D::Dimensionless,
        )?;
        check::finite(
            P,
            "detwinning_width",
            self.detwinning_width,
            D::Dimensionless,
        )?;
        if let KineticsKind::Ikuta { kappa } = self.kinetics {
            check::positive(P, "kappa", kappa, D::Dimensionless)?;
            check::finite(P, "kappa", kappa, D::Dimensionless)?;
        }
        if let Ends::Clamped { nodes, .. } = self.ends {
            if !(MIN_AXIAL_NODES..=MAX_AXIAL_NODES).contains(&nodes) {
                return Err(Invalid::expected(
                    P,
                    "axial_nodes",
                    nodes as f64,
                    D::Dimensionless,
                    format!("an integer in {MIN_AXIAL_NODES}..={MAX_AXIAL_NODES}"),
                ));
            }
        }
        Ok(())
    }
}

impl Scenario {
    /// Checks the whole scenario, part by part (material, actuator, environment, load and its
    /// dynamics, the antagonist, drive, supply, settings), and across parts: an antagonist exactly
    /// with `Load::Antagonist`, and a maximum temperature above the ambient. Whatever built the
    /// scenario (a file, code, an optimiser), this is the physical check.
    pub fn validate(&self) -> Result<(), Invalid> {
        self.material.validate()?;
        self.actuator.validate()?;
        self.environment.validate()?;
        self.load.validate()?;
        if let Some(i) = &self.inertia {
            i.validate()?;
        }
        match (&self.load, &self.antagonist) {
            (Load::Antagonist, Some(a)) => {
                a.actuator.validate().map_err(|e| e.in_part("antagonist"))?;
                a.drive
                    .validate()
                    .map_err(|e| e.in_part("antagonist_drive"))?;
                a.supply
                    .validate()
                    .map_err(|e| e.in_part("antagonist_supply"))?;
            }
            (Load::Antagonist, None) => {
                return Err(Invalid::message(
                    "load",
                    "kind",
                    None,
                    f64::NAN,
                    "\"antagonist\" needs an antagonist actuator",
                ))
            }
            (_, Some(_)) => {
                return Err(Invalid::message(
                    "antagonist",
                    "kind",
                    None,
                    f64::NAN,
                    "an antagonist is only allowed with a load of kind \"antagonist\"",
                ))
            }
            (_, None) => {}
        }
        self.drive.validate()?;
        self.supply.validate()?;
        self.simulation.validate()?;
        self.clamped_ends()?;
        if self.simulation.max_temperature <= self.environment.ambient {
            return Err(Invalid::message(
                "simulation",
                "max_temperature",
                None,
                self.simulation.max_temperature,
                format!(
                    "expected a temperature above the ambient ({}), found {}",
                    format_quantity(self.environment.ambient, Dimension::Temperature),
                    format_quantity(self.simulation.max_temperature, Dimension::Temperature)
                ),
            ));
        }
        Ok(())
    }
}

impl Scenario {
    /// Clamped ends model one straight wire (or a bundle of identical ones) under a constant
    /// tension, heated by a current: a woven actuator's fibres, an antagonist, a load whose tension
    /// moves with the length (spring, blocked), a moving mass, the paper's lumped constants or a
    /// prescribed temperature keep the lumped model, and asking for clamped ends there is an error.
    fn clamped_ends(&self) -> Result<(), Invalid> {
        let Ends::Clamped { temperature, .. } = self.simulation.ends else {
            return Ok(());
        };
        if let Some(t) = temperature {
            use Dimension as D;
            check::positive("actuator", "end_temperature", t, D::Temperature)?;
            check::finite("actuator", "end_temperature", t, D::Temperature)?;
        }
        let refuse = |why: &str| {
            Err(Invalid::message(
                "actuator",
                "ends",
                None,
                f64::NAN,
                format!("\"clamped\" {why}; use ends = \"insulated\" (the lumped wire) there"),
            ))
        };
        if !matches!(
            self.actuator.geometry,
            crate::model::geometry::Geometry::Wire(_)
        ) {
            return refuse("applies to straight wires (an actuator of kind \"wire\"); woven fibres run between disks, not into terminals, and keep the lumped model");
        }
        match self.load {
            Load::None | Load::Force { .. } => {}
            _ => {
                return refuse(
                    "is solved under a constant tension: a load of kind \"none\" or \"force\"",
                )
            }
        }
        if self.inertia.is_some() {
            return refuse("is solved quasi-statically: no moving mass on the load");
        }
        if self.environment.lumped.is_some() {
            return refuse(
                "needs the physical heat balance, not the environment's lumped thermal_C and thermal_a",
            );
        }
        if matches!(self.supply.source, crate::model::drive::Source::Temperature) {
            return refuse("needs a current, voltage or power drive, not a prescribed temperature");
        }
        Ok(())
    }
}
