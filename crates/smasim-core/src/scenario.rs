//! A validated, typed simulation scenario in SI units: what the configuration layer produces and
//! what the simulator, `check`, `curves`, sweeps and design consume. No file-format knowledge here.

use crate::model::actuator::ActuatorSpec;
use crate::model::drive::{Drive, Supply};
use crate::model::load::{Inertia, Load};
use crate::model::material::Material;
use crate::model::phase::KineticsKind;
use crate::model::thermal::Cooling;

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

/// The antagonist of a `load.kind = "antagonist"` scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Antagonist {
    pub actuator: ActuatorSpec,
    /// Its own drive (Drive::Off: cold).
    pub drive: Drive,
    /// What its drive's waveform prescribes (a current by default).
    pub supply: Supply,
}

pub use crate::constants::{DEFAULT_MAX_STEPS, DEFAULT_MAX_TEMPERATURE};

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
