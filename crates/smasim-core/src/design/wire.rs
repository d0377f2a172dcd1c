//! Design of straight wires and bundles of N parallel wires against a bias: a dead weight, a bias
//! spring (stiffness and preload chosen by the search) or an identical antagonist wire.
//!
//! # Sizing (quasi-static, exact on the constitutive law of PHYSICS §3)
//! With s = π d²/4 the wire area, n wires, σ_M(ε) = SS(ε, 1) the cold and σ_A(ε) = SS(ε, 0) the hot
//! branch, a working load F that must be lifted over the whole stroke S (the least net pull
//! anywhere on it, which for every bias is at the contracted end L_c = L_e − S):
//! - weight: the cold wire rests where n s σ_M(ε_e) = F; hot it holds F at σ_A⁻¹(F/(n s));
//! - spring (k, P): P = n s σ_M(ε_e) − F, k = P/(r S) for a preload deflection of r strokes, the
//!   cold rest stress chosen so the stress at the hot equilibrium is the stress limit (or the cold
//!   rest strain at the total-strain limit, where that is lower); the hot pull at L_c must reach
//!   F + P + k S;
//! - antagonist: two identical wires with L₁ + L₂ fixed, both at ε₀ cold, ε₀ chosen as the
//!   spring's rest; the net pull of the hot one over the cold one, n s [σ_A(ε₀ − u) − σ_M(ε₀ + u)],
//!   must stay ≥ F up to u = S/l_A.
//!
//! The limits are the vendors' (Dynalloy: 3–5 % working deformation at 172 MPa): the stress hot,
//! the working strain (cold minus hot, what a cycle strokes) and, only where asked, the total cold
//! strain from the memorized length. With u the strain change that gives the stroke fully hot, the
//! memorized length is l_A = (1 + margin) S / min(u, ε_w,max): the shortest that gives the stroke,
//! and where a full stroke would pass the working-strain limit, the shortest whose stroke S is
//! within it (the on-time then stops the wire at the stroke); the rest (extended) length is
//! L_e = l_A (1 + ε_e). The wiring (parallel paths P dividing n) is chosen so the terminal current
//! P i and voltage (n/P) i R_wire fit the supply.
//!
//! # Timing (simulated)
//! Every sized candidate is simulated (`sim::simulate`) as it will be written: heated from cold at
//! its drive until the stroke reaches S (the on-time is 1.1 times that), then cycled by a PWM
//! drive for [`CYCLES`] periods; every cycle must reach the stroke and return under 10 % of it, and
//! its peak stress, working strain (largest less least strain) and total strain stay within the
//! limits.
//! Rise and fall times are `simulate`'s (`summary.rise_time_s`, `summary.fall_time_s`), energy per
//! cycle is the electrical energy over the cycles.

use super::speed::default_current;
use crate::error::{Error, Result};
use crate::model::actuator::ActuatorSpec;
use crate::model::constitutive::{Constitutive, StressStrainLaw};
use crate::model::drive::{Drive, Source, Supply};
use crate::model::geometry::{Geometry, Memory, Wire};
use crate::model::load::Load;
use crate::model::material::Material;
use crate::model::phase::Kinetics;
use crate::model::thermal::Cooling;
use crate::scenario::{Antagonist, Environment, Scenario, SimulationSettings};
use crate::sim::simulate;
use std::f64::consts::PI;

/// PWM cycles every design is simulated (and written) for.
pub const CYCLES: u32 = 3;
/// On-time over the time the stroke first reaches S: heating margin.
pub const ON_TIME_FACTOR: f64 = 1.1;
/// Least on-time over the time the stroke first reaches S, where a longer one would stroke more
/// working strain than the limit.
pub const ON_TIME_MIN_FACTOR: f64 = 1.005;
/// Output intervals of a written design's run (and of the runs that check it).
pub const SAMPLES: f64 = 2000.0;
/// Output intervals of the search's first heating run (whose samples time the stroke).
const HEAT_SAMPLES: f64 = 1000.0;
/// Output intervals of the search's probing runs (the pulse, the on-times tried).
const PROBE_SAMPLES: f64 = 400.0;
/// Working strain the probing runs keep within, as a fraction of the limit (their coarser samples
/// can miss a little of the extremes the written run shows).
const PROBE_STRAIN_USE: f64 = 0.995;
/// Period over on-time + fall time when no frequency is given.
pub const PERIOD_FACTOR: f64 = 1.1;
/// A cycle has returned when its stroke is back under this fraction of the required stroke.
pub const RETURN_FRACTION: f64 = 0.1;
/// Strain the spring and antagonist designs rest at, as a fraction of the total-strain limit (so
/// the rounding of a written configuration cannot put them over it).
const STRAIN_USE: f64 = 0.995;
/// Hot stress the spring and antagonist designs are sized to, as a fraction of the stress limit.
const STRESS_USE: f64 = 0.995;
/// Times a candidate is tried, lengthened, to bring its simulated working strain within the limit.
const LENGTHEN_ATTEMPTS: usize = 3;
/// The working strain a lengthened candidate aims at, as a fraction of the probes' limit.
const LENGTHEN_AIM: f64 = 0.995;
/// The exponent p of the working strain's fall with the length, w ∝ l_A^-p, until two attempts
/// measure it (0.8–0.9 on the Flexinol presets, where the least on-time binds).
const LENGTHEN_EXPONENT: f64 = 0.8;
/// A lengthened candidate whose working strain falls under this fraction of its aim is tried once
/// more, shorter.
const LENGTHEN_OVERSHOOT: f64 = 0.98;
/// Largest cold rest strain the antagonist's rest is searched up to, –.
const MAX_REST_STRAIN: f64 = 0.2;

/// What returns the wire when it cools.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Bias {
    /// The working load itself, a dead weight.
    Weight,
    /// A bias spring (the search chooses its stiffness and preload) plus the working load.
    Spring,
    /// An identical antagonist wire, cold, on the other side.
    Antagonist,
}

impl std::str::FromStr for Bias {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "weight" => Ok(Bias::Weight),
            "spring" => Ok(Bias::Spring),
            "antagonist" => Ok(Bias::Antagonist),
            _ => Err(Error::Input(format!(
                "--bias: expected weight, spring or antagonist, got {s:?}"
            ))),
        }
    }
}

impl std::fmt::Display for Bias {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Bias::Weight => "weight",
            Bias::Spring => "spring",
            Bias::Antagonist => "antagonist",
        })
    }
}

/// How the supply drives the wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DriveSource {
    /// A constant current during the on-time.
    #[default]
    Current,
    /// A constant voltage during the on-time (the current follows the wire's resistance).
    Voltage,
}

/// What "best" means for wires.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum WireObjective {
    /// Least electrical energy per cycle.
    #[default]
    Energy,
    /// Least wire mass.
    Mass,
    /// Shortest cycle.
    CycleTime,
    /// Shortest wire.
    Length,
}

impl std::str::FromStr for WireObjective {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "energy" => Ok(WireObjective::Energy),
            "mass" => Ok(WireObjective::Mass),
            "cycle-time" => Ok(WireObjective::CycleTime),
            "length" => Ok(WireObjective::Length),
            _ => Err(Error::Input(format!(
                "--objective: for wires expected energy, mass, cycle-time or length, got {s:?}"
            ))),
        }
    }
}

impl std::fmt::Display for WireObjective {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            WireObjective::Energy => "energy",
            WireObjective::Mass => "mass",
            WireObjective::CycleTime => "cycle-time",
            WireObjective::Length => "length",
        })
    }
}

/// What the wire actuator must do (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct WireRequirement {
    /// Working load lifted over the whole stroke, N (the weight itself for `Bias::Weight`).
    pub force: f64,
    /// Stroke S, m.
    pub stroke: f64,
    pub bias: Bias,
    /// Longest wire (rest length), m.
    pub max_length: Option<f64>,
    /// Cycles per second: the period is 1/f and every cycle must complete in it.
    pub frequency: Option<f64>,
    pub max_rise_time: Option<f64>,
    pub max_fall_time: Option<f64>,
    /// Supply limits at the terminals, V and A (∞: none).
    pub max_voltage: f64,
    pub max_current: f64,
    /// Ambient T∞, K.
    pub ambient: f64,
    pub cooling: Cooling,
    /// Largest wire stress, hot (at the hot equilibrium) or anywhere in a simulated cycle, Pa
    /// (None: lifted; the spring and antagonist are then sized to the long-life stress).
    pub max_stress: Option<f64>,
    /// Largest working strain: the recoverable strain a cycle strokes, cold less hot (largest less
    /// least strain of the simulated cycles), –.
    pub max_strain: f64,
    /// Largest total strain from the memorized length, cold at rest and anywhere in a simulated
    /// cycle, – (None: not bounded).
    pub max_total_strain: Option<f64>,
    /// The stress–strain law and kinetics the designs are sized and simulated with, which their
    /// written configurations state (a preset's `[preset] sublayers` and `kappa`).
    pub model: super::Model,
}

impl WireRequirement {
    /// A requirement with the long-life limits (172 MPa hot, 4 % working strain), 20 °C still air
    /// and no other limit.
    pub fn new(force: f64, stroke: f64, bias: Bias) -> Self {
        WireRequirement {
            force,
            stroke,
            bias,
            max_length: None,
            frequency: None,
            max_rise_time: None,
            max_fall_time: None,
            max_voltage: f64::INFINITY,
            max_current: f64::INFINITY,
            ambient: crate::constants::ROOM_TEMPERATURE,
            cooling: Cooling::Natural(crate::model::thermal::Fluid::Air),
            max_stress: Some(crate::constants::LONG_LIFE_STRESS),
            max_strain: crate::constants::LONG_LIFE_STRAIN,
            max_total_strain: None,
            model: super::Model::default(),
        }
    }

    fn validate(&self) -> Result<()> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        let bad = |what: &str, v: f64| Err(Error::Input(format!("{what}: {v} is not allowed")));
        if !(self.force.is_finite() && self.force >= 0.0) {
            return bad("force must be ≥ 0 N", self.force);
        }
        if !pos(self.stroke) {
            return bad("stroke must be > 0 m", self.stroke);
        }
        if self.bias == Bias::Weight && self.force <= 0.0 {
            return Err(Error::Input(
                "--bias weight needs a --force (the weight) above 0 N".into(),
            ));
        }
        for (what, v) in [
            ("max-length", self.max_length),
            ("frequency", self.frequency),
            ("max-rise-time", self.max_rise_time),
            ("max-fall-time", self.max_fall_time),
            ("max-stress", self.max_stress),
        ] {
            if let Some(v) = v {
                if !pos(v) {
                    return bad(&format!("{what} must be > 0"), v);
                }
            }
        }
        if !(self.max_voltage > 0.0 && self.max_current > 0.0) {
            return Err(Error::Input("supply limits must be > 0".into()));
        }
        if !(self.max_strain > 0.0 && self.max_strain < 0.2) {
            return bad("max-strain must be in (0, 20 %)", self.max_strain);
        }
        if let Some(e) = self.max_total_strain {
            if !(e > 0.0 && e < 0.2) {
                return bad("max-total-strain must be in (0, 20 %)", e);
            }
        }
        if !pos(self.ambient) {
            return bad("ambient must be > 0 K", self.ambient);
        }
        Ok(())
    }
}

/// Which wires the search considers.
#[derive(Debug, Clone, PartialEq)]
pub struct WireSpace {
    /// Wire diameters, m (default the Flexinol catalogue).
    pub diameters: Vec<f64>,
    /// Wires in the bundle, inclusive (default 1..=8).
    pub counts: (u32, u32),
    /// Current per wire, A; None: each diameter's 200 K steady-rise current, capped by the supply.
    pub current_per_wire: Option<f64>,
    pub source: DriveSource,
    /// Extra length over the shortest that gives the stroke (default 10 %).
    pub margin: f64,
    /// Preload deflections of the bias spring in strokes, r = P/(k S), one candidate each.
    pub spring_travels: Vec<f64>,
    pub objective: WireObjective,
    pub top: usize,
}

impl Default for WireSpace {
    fn default() -> Self {
        WireSpace {
            diameters: super::CATALOGUE_DIAMETERS.to_vec(),
            counts: (1, 8),
            current_per_wire: None,
            source: DriveSource::Current,
            margin: 0.1,
            spring_travels: vec![1.0, 2.0, 4.0, 8.0],
            objective: WireObjective::Energy,
            top: 10,
        }
    }
}

/// One wire design with its simulated cycle (SI).
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WireDesign {
    pub bias: Bias,
    pub diameter_m: f64,
    pub count: u32,
    /// Parallel electrical paths (n/P wires in series in each).
    pub paths: u32,
    /// Rest length (the extended, cold end of the stroke), m.
    pub length_m: f64,
    pub memorized_length_m: f64,
    /// Strain at rest from the memorized length (the configuration's `prestrain`).
    pub prestrain: f64,
    pub stroke_m: f64,
    /// Working load F, N.
    pub force_N: f64,
    /// Least net hot pull over the stroke beyond the bias (≥ F), N.
    pub least_pull_N: f64,
    /// Bias spring stiffness k, N/m, and preload P at the rest length, N (0 without a spring).
    pub spring_stiffness_N_per_m: f64,
    pub spring_preload_N: f64,
    /// Drive: current per wire, the terminal current, voltage and resistance (cold), and the source.
    pub source: DriveSource,
    pub current_per_wire_A: f64,
    pub terminal_current_A: f64,
    pub terminal_voltage_V: f64,
    pub terminal_resistance_ohm: f64,
    pub period_s: f64,
    pub duty: f64,
    pub on_time_s: f64,
    /// Simulated over [`CYCLES`] cycles.
    pub rise_time_s: f64,
    pub fall_time_s: f64,
    pub cycle_time_s: f64,
    /// Least stroke of any simulated cycle, m.
    pub simulated_stroke_m: f64,
    pub peak_stress_Pa: f64,
    /// Cold rest stress (at the extended end, as a run starts), Pa.
    pub rest_stress_Pa: f64,
    pub max_strain: f64,
    pub recoverable_strain: f64,
    pub peak_temperature_C: f64,
    pub energy_per_cycle_J: f64,
    pub average_power_W: f64,
    pub peak_power_W: f64,
    pub mass_kg: f64,
    /// Stress above 172 MPa (only when the limit was lifted).
    pub short_lived: bool,
}

/// Why candidates were rejected.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct WireStats {
    pub candidates: u64,
    /// Bundles (diameter × count) the candidates belong to: a spring bias tries each bundle at
    /// every preload deflection, and the best of each bundle is reported.
    pub bundles: u64,
    /// A simulated cycle strokes more working strain than the limit.
    pub rejected_strain: u64,
    /// The cold wire rests, or a cycle passes, beyond the total-strain limit.
    pub rejected_total_strain: u64,
    /// The stress limit.
    pub rejected_stress: u64,
    /// The load does not stretch the cold wire (below the detwinning stress) or cannot be lifted.
    pub rejected_force: u64,
    /// Longer than the length limit.
    pub rejected_length: u64,
    /// The supply cannot drive it to the stroke.
    pub rejected_supply: u64,
    /// It does not return when cooled (ambient too close to M_s for this load).
    pub rejected_return: u64,
    /// Slower than the frequency or the rise/fall limits.
    pub rejected_speed: u64,
    pub feasible: u64,
    /// Bundles with at least one feasible candidate (the designs before `top` truncates them).
    pub feasible_bundles: u64,
    /// How near the rejected candidates came to each limit.
    pub closest: WireMisses,
}

/// For each limit, the candidate rejected by it that came nearest: the least value it needed (SI;
/// absent where no candidate was rejected by that limit, or none with a value).
#[allow(non_snake_case)]
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct WireMisses {
    /// Working strain, –.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub working_strain: Option<f64>,
    /// Total strain, –.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub total_strain: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stress_Pa: Option<f64>,
    /// Rest length, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// On-time plus the time to return, against the period 1/f, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cycle_time_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rise_time_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fall_time_s: Option<f64>,
}

/// The least of a kept value and a new one.
fn least(kept: &mut Option<f64>, v: f64) {
    if v.is_finite() && kept.is_none_or(|k| v < k) {
        *kept = Some(v);
    }
}

/// The result of a wire search.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WireOutcome {
    pub designs: Vec<WireDesign>,
    pub evaluated: u64,
    pub stats: WireStats,
    pub objective: WireObjective,
}

/// A statically sized candidate.
#[derive(Debug, Clone, Copy)]
struct Sized {
    diameter: f64,
    count: u32,
    la: f64,
    prestrain: f64,
    stiffness: f64,
    preload: f64,
    least_pull: f64,
    /// Cold rest stress, Pa.
    rest_stress: f64,
}

/// Why a candidate fails, with what it needed (SI) where that is known.
enum Reject {
    /// The working strain of its simulated cycles.
    Strain(f64),
    /// Its total strain, cold at rest or in a simulated cycle.
    TotalStrain(f64),
    /// Its stress, hot or in a simulated cycle.
    Stress(f64),
    Force,
    /// Its rest length.
    Length(f64),
    Supply,
    Return,
    /// On-time plus return against the period (None: a later cycle did not return within it).
    Cycle(Option<f64>),
    Rise(f64),
    Fall(f64),
}

/// Root of a monotone g on [a, b] with a sign change (Brent, `roots` crate).
fn root<G: FnMut(f64) -> f64>(g: G, a: f64, b: f64) -> Option<f64> {
    let mut conv = roots::SimpleConvergency {
        eps: 1e-13,
        max_iter: 200,
    };
    roots::find_root_brent(a, b, g, &mut conv).ok()
}

/// The static laws a candidate bundle is sized on: its area and the cold and hot branches of its
/// wire.
struct Sizing<'a> {
    m: &'a Material,
    law: &'a Constitutive,
    req: &'a WireRequirement,
    kin: Kinetics,
    /// Bundle area n s, m².
    ns: f64,
    /// The memorized length's factor over the module's sizing, and the margin.
    lengthen: f64,
    margin: f64,
}

/// A sized rest: the strain change u over the stroke fully hot, the cold rest strain, the spring's
/// stiffness (N/m) and preload (N), the peak stress at the hot equilibrium and the cold rest
/// stress, Pa.
struct Rest {
    u: f64,
    prestrain: f64,
    stiffness: f64,
    preload: f64,
    peak_stress: f64,
    rest_stress: f64,
}

impl Sizing<'_> {
    /// The hot branch σ_A(ε) = SS(ε, 0).
    fn hot(&self, e: f64) -> f64 {
        self.law.stress(e, 0.0).stress
    }

    /// The cold fraction at rest stress σ, as a run starts: ξ_c(σ) = F_M(T∞ − (σ − σ_ref)/C_M) on
    /// the major cooling branch of the kinetics simulated [PHYSICS §2].
    fn xi_cold(&self, sig: f64) -> f64 {
        cold_fraction(self.m, self.req, &self.kin, sig)
    }

    /// The cold rest strain at σ, martensite formed under σ: ε = c(ξ_c) σ + ξ_c max(H(σ), D(σ)) on
    /// the transformation-strain law, SS⁻¹(σ, ξ_c) on the sublayer laws [PHYSICS §3, §3.6].
    fn cold_strain(&self, sig: f64) -> f64 {
        self.law.strain_at(sig, self.xi_cold(sig))
    }

    /// The cold rest stress at strain ε, the inverse of `cold_strain` (increasing: ξ_c and ε grow
    /// with σ; σ ≤ E_A ε).
    fn cold(&self, e: f64) -> Option<f64> {
        let m = self.m;
        root(
            |sig| self.cold_strain(sig) - e,
            0.0,
            m.austenite_modulus.max(m.martensite_modulus) * e,
        )
    }

    /// The cold wire at rest at strain ε_r: its fraction ξ_c and the transformation strain it
    /// formed at rest, ε_t = ξ_c max(H, D), kept when it is stretched (the sublayer laws ignore
    /// ε_t).
    fn rest_state(&self, rest: f64) -> Option<(f64, f64)> {
        self.cold(rest).map(|sig| {
            let xi = self.xi_cold(sig);
            (xi, self.law.formed_strain(sig, xi))
        })
    }

    /// The stress of the cold wire at rest in state (ξ_c, ε_t), stretched to ε.
    fn stretched(&self, e: f64, (xi, eps_t): (f64, f64)) -> f64 {
        self.law.stress_with(e, xi, eps_t).stress
    }

    /// The memorized length for a strain change u over the stroke, fully hot: l_A = (1 + margin)
    /// S / min(u, ε_w,max), the shortest that gives the stroke, and no shorter than the one whose
    /// stroke is within the working-strain limit.
    fn memorized(&self, u: f64) -> f64 {
        self.lengthen * (1.0 + self.margin) * self.req.stroke / u.min(self.req.max_strain)
    }

    /// A dead weight: the cold wire rests where n s σ_M(ε_e) = F.
    fn weight_rest(&self) -> std::result::Result<Rest, Reject> {
        let sig = self.req.force / self.ns;
        if self.req.max_stress.is_some_and(|l| sig > l) {
            return Err(Reject::Stress(sig));
        }
        let e_e = self.cold_strain(sig);
        if self.req.max_total_strain.is_some_and(|l| e_e > l) {
            return Err(Reject::TotalStrain(e_e));
        }
        let u = e_e - self.law.strain_at(sig, 0.0);
        Ok(Rest {
            u,
            prestrain: e_e,
            stiffness: 0.0,
            preload: 0.0,
            peak_stress: sig,
            rest_stress: sig,
        })
    }

    /// A bias spring of preload deflection `travel` strokes, its cold rest stress the one whose
    /// hot equilibrium is at `sig_t`, or the one at the total-strain limit `e_tot`, the lower.
    fn spring_rest(
        &self,
        travel: f64,
        sig_t: Option<f64>,
        e_tot: Option<f64>,
    ) -> std::result::Result<Rest, Reject> {
        let (m, ns, f, s) = (self.m, self.ns, self.req.force, self.req.stroke);
        // at cold rest stress σ_e: P = n s σ_e − F, k = P/(r S), the strain change to the
        // contracted end u = ε_e − σ_A⁻¹(σ_e + k S/(n s)), and the peak stress at the hot
        // equilibrium on the linear branch, E_A (ε_e − x/l_A) = σ_e + k x/(n s)
        let at = |sig_e: f64| {
            let p = ns * sig_e - f;
            let k = p / (travel * s);
            let e_e = self.cold_strain(sig_e);
            let u = e_e - self.law.strain_at(sig_e + k * s / ns, 0.0);
            let la = self.memorized(u.max(1e-9));
            let x = (m.austenite_modulus * e_e - sig_e)
                / (m.austenite_modulus / la + k / ns).max(1e-300);
            (u, e_e, k, p, sig_e + k * x.max(0.0) / ns)
        };
        let sig_f = f / ns;
        if self.req.max_stress.is_some_and(|l| sig_f > l) {
            return Err(Reject::Stress(sig_f));
        }
        let by_stress = sig_t.map(|t| {
            if at(sig_f).4 >= t {
                sig_f
            } else {
                // in units of t, so Brent's tolerance is reachable
                root(|z| at(z * t).4 / t - 1.0, sig_f / t, 1.0).map_or(sig_f, |z| z * t)
            }
        });
        let by_strain = match e_tot {
            Some(l) => {
                let sig = self.cold(l).ok_or(Reject::TotalStrain(f64::NAN))?;
                if sig < sig_f {
                    return Err(Reject::TotalStrain(self.cold_strain(sig_f)));
                }
                Some(sig)
            }
            None => None,
        };
        // the lower of the two rests (one of them is always set)
        let sig_e = by_stress
            .into_iter()
            .chain(by_strain)
            .reduce(f64::min)
            .unwrap_or(sig_f);
        let (u, e_e, k, p, peak) = at(sig_e);
        if u <= 0.0 {
            return Err(Reject::Force);
        }
        Ok(Rest {
            u,
            prestrain: e_e,
            stiffness: k,
            preload: p,
            peak_stress: peak,
            rest_stress: sig_e,
        })
    }

    /// An identical antagonist wire, both cold at ε₀, ε₀ chosen as the spring's rest; the hot
    /// equilibrium u_h(ε₀) solves σ_A(ε₀ − u) = σ_M(ε₀ + u; ε_t formed at ε₀).
    fn antagonist_rest(
        &self,
        sig_t: Option<f64>,
        e_tot: Option<f64>,
    ) -> std::result::Result<Rest, Reject> {
        let (ns, f) = (self.ns, self.req.force);
        let u_h = |e0: f64| {
            let Some(st) = self.rest_state(e0) else {
                return 0.0;
            };
            root(|u| self.hot(e0 - u) - self.stretched(e0 + u, st), 0.0, e0).unwrap_or(0.0)
        };
        // the stress there, which grows with ε₀
        let hot_eq = |e0: f64| {
            self.rest_state(e0)
                .map_or(f64::INFINITY, |st| self.stretched(e0 + u_h(e0), st))
        };
        let by_stress = match sig_t {
            Some(t) => {
                let low = 1e-9;
                Some(if hot_eq(low) >= t {
                    if self.req.max_stress.is_some() {
                        return Err(Reject::Stress(hot_eq(low)));
                    }
                    low
                } else if hot_eq(MAX_REST_STRAIN) <= t {
                    MAX_REST_STRAIN
                } else {
                    root(|e0| hot_eq(e0) / t - 1.0, low, MAX_REST_STRAIN).ok_or(Reject::Force)?
                })
            }
            None => None,
        };
        let by_strain = match e_tot {
            Some(l) => {
                Some(root(|e0| e0 + u_h(e0) - l, 1e-9, l).ok_or(Reject::TotalStrain(f64::NAN))?)
            }
            None => None,
        };
        // the lower of the two rests (one of them is always set)
        let e0 = by_stress
            .into_iter()
            .chain(by_strain)
            .reduce(f64::min)
            .ok_or(Reject::Force)?;
        let et = self.rest_state(e0).ok_or(Reject::Force)?;
        let net = |u: f64| ns * (self.hot(e0 - u) - self.stretched(e0 + u, et)) - f;
        if net(0.0) <= 0.0 {
            return Err(Reject::Force);
        }
        let uh = u_h(e0);
        let u = root(net, 0.0, uh).ok_or(Reject::Force)?;
        let sig0 = self.cold(e0).ok_or(Reject::Force)?;
        Ok(Rest {
            u,
            prestrain: e0,
            stiffness: 0.0,
            preload: 0.0,
            peak_stress: self.stretched(e0 + uh, et),
            rest_stress: sig0,
        })
    }
}

/// Sizes a bundle of `count` wires of `diameter` (and a spring of preload deflection `travel`
/// strokes) statically, its memorized length `lengthen` times the one of the module's sizing.
#[allow(clippy::too_many_arguments)]
fn size(
    m: &Material,
    law: &Constitutive,
    req: &WireRequirement,
    space: &WireSpace,
    diameter: f64,
    count: u32,
    travel: f64,
    lengthen: f64,
) -> std::result::Result<Sized, Reject> {
    let sz = Sizing {
        m,
        law,
        req,
        kin: Kinetics::new(req.model.kinetics, m),
        ns: count as f64 * PI * diameter * diameter / 4.0,
        lengthen,
        margin: space.margin,
    };
    let ns = sz.ns;
    let s = req.stroke;
    let sig_max = req.max_stress;
    // the stress the spring and antagonist are sized to at their hot equilibrium: the limit, or
    // where it is lifted the long-life stress (unless a total-strain limit sets the rest alone)
    let sig_t = match (sig_max, req.max_total_strain) {
        (Some(l), _) => Some(l * STRESS_USE),
        (None, None) => Some(crate::constants::LONG_LIFE_STRESS * STRESS_USE),
        (None, Some(_)) => None,
    };
    let e_tot = req.max_total_strain.map(|e| e * STRAIN_USE);
    let Rest {
        u,
        prestrain,
        stiffness,
        preload,
        peak_stress,
        rest_stress,
    } = match req.bias {
        Bias::Weight => sz.weight_rest()?,
        Bias::Spring => sz.spring_rest(travel, sig_t, e_tot)?,
        Bias::Antagonist => sz.antagonist_rest(sig_t, e_tot)?,
    };
    if u <= 1e-5 {
        return Err(Reject::Force);
    }
    if sig_max.is_some_and(|l| peak_stress > l) {
        return Err(Reject::Stress(peak_stress));
    }
    let la = sz.memorized(u);
    let length = la * (1.0 + prestrain);
    if req.max_length.is_some_and(|l| length > l) {
        return Err(Reject::Length(length));
    }
    // the least net pull over the stroke is at its contracted end
    let e_c = prestrain - s / la;
    let least_pull = match req.bias {
        Bias::Weight | Bias::Spring => ns * sz.hot(e_c) - preload - stiffness * s,
        Bias::Antagonist => {
            let st = sz.rest_state(prestrain).ok_or(Reject::Force)?;
            ns * (sz.hot(e_c) - sz.stretched(2.0 * prestrain - e_c, st))
        }
    };
    Ok(Sized {
        diameter,
        count,
        la,
        prestrain,
        stiffness,
        preload,
        least_pull,
        rest_stress,
    })
}

/// The cold fraction at rest stress σ as a run starts, ξ_c = F_M(T∞ − (σ − σ_ref)/C_M) on the major
/// cooling branch [PHYSICS §2].
fn cold_fraction(m: &Material, req: &WireRequirement, kin: &Kinetics, sigma: f64) -> f64 {
    kin.cooling_branch(m.effective_temperatures(req.ambient, sigma).1)
}

/// The actuator of a sized candidate.
fn spec(c: &Sized, paths: u32) -> Result<ActuatorSpec> {
    let length = c.la * (1.0 + c.prestrain);
    let wire = Wire::new(c.diameter, c.count, length, Memory::Prestrain(c.prestrain))
        .map_err(|e| Error::Input(format!("wire cannot be built: {e}")))?;
    Ok(ActuatorSpec {
        geometry: Geometry::Wire(wire),
        paths,
        springs: None,
    })
}

/// The scenario of a wire design: its load and bias, `drive` at the terminals through the supply.
#[allow(clippy::too_many_arguments)]
fn scenario(
    m: &Material,
    req: &WireRequirement,
    c: &Sized,
    paths: u32,
    source: DriveSource,
    drive: Drive,
    duration: f64,
    samples: f64,
) -> Result<Scenario> {
    let actuator = spec(c, paths)?;
    let (load, antagonist) = match req.bias {
        Bias::Weight => (Load::Force { force: req.force }, None),
        Bias::Spring => (
            Load::Spring {
                stiffness: c.stiffness,
                preload: c.preload + req.force,
            },
            None,
        ),
        Bias::Antagonist => (
            Load::Antagonist,
            Some(Antagonist {
                actuator: actuator.clone(),
                drive: Drive::Off,
                supply: Supply::default(),
            }),
        ),
    };
    let supply = Supply {
        source: match source {
            DriveSource::Current => Source::Current,
            DriveSource::Voltage => Source::Voltage {
                source_resistance: 0.0,
            },
        },
        max_current: req.max_current,
        max_voltage: req.max_voltage,
    };
    Ok(Scenario {
        name: "wire-design".into(),
        material: m.clone(),
        actuator,
        environment: Environment {
            ambient: req.ambient,
            cooling: req.cooling.clone(),
            lumped: None,
        },
        load,
        inertia: None,
        antagonist,
        drive,
        supply,
        simulation: SimulationSettings {
            duration,
            output_interval: duration / samples,
            kinetics: req.model.kinetics,
            sublayers: req.model.sublayers,
            ..SimulationSettings::default()
        },
    })
}

/// The scenario written for a design: [`CYCLES`] PWM cycles at its drive.
pub fn design_scenario(m: &Material, req: &WireRequirement, d: &WireDesign) -> Result<Scenario> {
    let c = Sized {
        diameter: d.diameter_m,
        count: d.count,
        la: d.memorized_length_m,
        prestrain: d.prestrain,
        stiffness: d.spring_stiffness_N_per_m,
        preload: d.spring_preload_N,
        least_pull: d.least_pull_N,
        rest_stress: d.rest_stress_Pa,
    };
    let w = match d.source {
        DriveSource::Current => d.terminal_current_A,
        DriveSource::Voltage => d.terminal_voltage_V,
    };
    scenario(
        m,
        req,
        &c,
        d.paths,
        d.source,
        pwm(w, d.period_s, d.duty),
        CYCLES as f64 * d.period_s,
        SAMPLES,
    )
}

fn pwm(w: f64, period: f64, duty: f64) -> Drive {
    Drive::Pwm {
        current: w,
        period,
        duty,
        count: Some(CYCLES),
        start: 0.0,
    }
}

/// Largest resistivity over both phases at T∞ and A_f + 30 K, Ω·m; with the transformation-strain
/// law the martensite twinned or fully detwinned [PHYSICS §1].
fn max_resistivity(m: &Material, req: &WireRequirement) -> f64 {
    let oriented: &[f64] = if req.model.sublayers.carries_transformation_strain() {
        &[0.0, 1.0]
    } else {
        &[0.0]
    };
    let mut rho: f64 = 0.0;
    for xi in [0.0, 1.0] {
        for t in [req.ambient, m.austenite_finish + 30.0] {
            for &d in oriented {
                rho = rho.max(m.resistivity_oriented(xi, t, d));
            }
        }
    }
    rho
}

/// The wiring and current: the paths P (dividing n) whose terminal current P i and voltage
/// (n/P) i R_max fit the supply with the most headroom (all in parallel without limits), and the
/// current per wire, the nominal one or less where the supply needs it. Returns (P, i).
fn wiring(n: u32, i_nominal: f64, r_wire: f64, req: &WireRequirement) -> (u32, f64) {
    let paths = crate::model::actuator::divisors(n);
    let i_cap = |p: u32| {
        let p = p as f64;
        (req.max_current / p).min(req.max_voltage * p / (n as f64 * r_wire))
    };
    // the paths that allow the most current per wire, all-parallel first among equals
    let best = paths
        .iter()
        .copied()
        .max_by(|&a, &b| i_cap(a).total_cmp(&i_cap(b)).then(a.cmp(&b)))
        .unwrap_or(1);
    let fits: Vec<u32> = paths
        .iter()
        .copied()
        .filter(|&p| i_cap(p) >= i_nominal)
        .collect();
    if fits.is_empty() {
        (best, i_cap(best))
    } else {
        // the most parallel wiring that fits (lowest voltage)
        (*fits.iter().max().unwrap_or(&best), i_nominal)
    }
}

/// A sized candidate's wiring and cold terminals.
struct Terminals {
    /// Parallel paths P.
    paths: u32,
    /// Current per wire and at the terminals, A.
    i: f64,
    i_t: f64,
    /// Cold terminal resistance as a run starts, Ω.
    r_cold: f64,
    /// The drive's level: the terminal current, or the voltage that drives it cold.
    level: f64,
}

/// The wiring and cold terminal resistance of a sized candidate: R = ρ_e l_A (1 + ε)²/s per wire
/// at its largest resistivity for the wiring (constant volume, as `check` computes it), and cold
/// as a run starts for the terminals (ξ_c at the rest stress, on the transformation-strain law its
/// martensite formed under that stress and oriented by it, the resistivity's detwinned share)
/// [PHYSICS §1].
fn terminals(
    m: &Material,
    req: &WireRequirement,
    space: &WireSpace,
    c: &Sized,
) -> std::result::Result<Terminals, Reject> {
    let area = PI * c.diameter * c.diameter / 4.0;
    let length = c.la * (1.0 + c.prestrain);
    let stretch = (1.0 + c.prestrain).powi(2);
    let r_max = max_resistivity(m, req) * c.la * stretch / area;
    let i_nom = space
        .current_per_wire
        .unwrap_or_else(|| default_current(m, c.diameter, req.ambient, &req.cooling));
    let (paths, i) = wiring(c.count, i_nom, r_max, req);
    let i_t = paths as f64 * i;
    let sp = spec(c, paths).map_err(|_| Reject::Length(length))?;
    let law = Constitutive::with_sublayers(m, req.model.sublayers);
    let xi_c = cold_fraction(m, req, &Kinetics::new(req.model.kinetics, m), c.rest_stress);
    let share = if req.model.sublayers.carries_transformation_strain() {
        let eps_t = law.formed_strain(c.rest_stress, xi_c);
        law.orientation_share(c.rest_stress, xi_c, eps_t)
    } else {
        0.0
    };
    let r_cold = sp.terminal_resistance(sp.fiber_resistance_oriented(
        m,
        xi_c,
        req.ambient,
        c.prestrain,
        share,
    ));
    let level = match space.source {
        DriveSource::Current => i_t,
        DriveSource::Voltage => i_t * r_cold,
    };
    Ok(Terminals {
        paths,
        i,
        i_t,
        r_cold,
        level,
    })
}

/// A candidate's run at a drive for a duration, sampled `samples` times.
type Run<'a> = dyn Fn(Drive, f64, f64) -> std::result::Result<crate::sim::Outcome, Reject> + 'a;

/// Heated from cold at the drive's level: the time t_S the stroke first reaches S (interpolated
/// between samples), and the heating rate constant a of the probe, 1/s.
fn time_to_stroke(
    m: &Material,
    req: &WireRequirement,
    c: &Sized,
    t: &Terminals,
    run: &Run,
) -> std::result::Result<(f64, f64), Reject> {
    let probe = super::Speed {
        current_per_fiber: t.i,
        ambient: req.ambient,
        cooling: req.cooling.clone(),
        model: req.model,
    };
    let (cc, a) = super::speed::heating_constants(m, c.diameter, &probe);
    let need = (m.austenite_finish + 40.0 - req.ambient).max(1.0);
    let horizon = (6.0 * need / (cc * t.i * t.i))
        .min(10.0 / a)
        .clamp(1e-3, 600.0);
    let heat = run(Drive::Constant { current: t.level }, horizon, HEAT_SAMPLES)?;
    let s = req.stroke;
    let k = heat
        .samples
        .iter()
        .position(|x| x.stroke >= s)
        .ok_or(Reject::Supply)?;
    let t_s = if k == 0 {
        heat.samples[0].time
    } else {
        let (a0, b0) = (&heat.samples[k - 1], &heat.samples[k]);
        a0.time + (s - a0.stroke) / (b0.stroke - a0.stroke) * (b0.time - a0.time)
    };
    Ok((t_s, a))
}

/// The cycles as written at an on-time, at `period` or, without a required frequency, a longer
/// one where a later cycle has not returned within it (×1.3, up to six tries).
fn cycles_at(
    req: &WireRequirement,
    level: f64,
    run: &Run,
    on: f64,
    mut period: f64,
    samples: f64,
) -> std::result::Result<Trial, Reject> {
    let s = req.stroke;
    for _attempt in 0..6 {
        let duty = (on / period).min(1.0);
        let out = run(pwm(level, period, duty), CYCLES as f64 * period, samples)?;
        let cycles = cycle_strokes(&out.samples, period);
        if !cycles.iter().all(|&(mx, _)| mx >= s) {
            return Err(Reject::Supply);
        }
        if !cycles.iter().all(|&(_, end)| end <= RETURN_FRACTION * s) {
            if req.frequency.is_some() {
                return Err(Reject::Cycle(None));
            }
            period *= 1.3;
            continue;
        }
        let max_strain = out.samples.iter().map(|x| x.strain).fold(0.0, f64::max);
        let min_strain = out
            .samples
            .iter()
            .map(|x| x.strain)
            .fold(f64::INFINITY, f64::min);
        return Ok(Trial {
            on,
            period,
            duty,
            out,
            cycles,
            max_strain,
            working: max_strain - min_strain,
        });
    }
    Err(Reject::Return)
}

/// The on-time and period: 1.1 × t_S; where those cycles stroke more working strain than the limit
/// (a wire longer than its full stroke needs, stopped by the drive), shorter, down to the time that
/// reaches the stroke from cold, interpolated between the two; probed on coarse runs (kept a
/// little inside the limit).
fn on_time(
    req: &WireRequirement,
    cycles: &dyn Fn(f64, f64, f64) -> std::result::Result<Trial, Reject>,
    on: f64,
    t_s: f64,
    period: f64,
) -> std::result::Result<(f64, f64), Reject> {
    let probe_lim = req.max_strain * PROBE_STRAIN_USE;
    let full = cycles(on, period, PROBE_SAMPLES)?;
    if full.working <= probe_lim {
        return Ok((full.on, full.period));
    }
    let least = cycles(ON_TIME_MIN_FACTOR * t_s.max(1e-6), period, PROBE_SAMPLES)?;
    if least.working > probe_lim {
        return Err(Reject::Strain(least.working));
    }
    let rise = full.working - least.working;
    let between = least.on + 0.8 * (full.on - least.on) * (probe_lim - least.working) / rise;
    Ok(
        match (rise > 0.0).then(|| cycles(between, period, PROBE_SAMPLES)) {
            Some(Ok(t)) if t.working <= probe_lim => (t.on, t.period),
            _ => (least.on, least.period),
        },
    )
}

/// Simulates a sized candidate as it will be written: heated from cold to time the stroke, one
/// pulse to time its return, then its cycles at the chosen on-time and period, held to the limits.
fn evaluate(
    m: &Material,
    req: &WireRequirement,
    space: &WireSpace,
    c: &Sized,
) -> std::result::Result<WireDesign, Reject> {
    let t = terminals(m, req, space, c)?;
    // a run sampled `samples` times (the search's probes coarser than the written file: sampling,
    // not stepping, is most of a run's work)
    let run = |drive: Drive, duration: f64, samples: f64| {
        scenario(m, req, c, t.paths, space.source, drive, duration, samples)
            .and_then(|sc| simulate(&sc))
            .map_err(|_| Reject::Supply)
    };
    // 1. heat from cold: when does the stroke reach S?
    let (t_s, a) = time_to_stroke(m, req, c, &t, &run)?;
    let on = ON_TIME_FACTOR * t_s.max(1e-6);
    // 2. one pulse: how long does it take to return?
    let pulse = run(
        Drive::Pulse {
            current: t.level,
            width: on,
            start: 0.0,
        },
        on + (10.0 / a).min(300.0),
        PROBE_SAMPLES,
    )?;
    let fall = pulse.summary.fall_time_s.ok_or(Reject::Return)?;
    // 3. the cycles as written at an on-time; a longer period where a later cycle has not returned
    let period = match req.frequency {
        Some(f) => {
            let p = 1.0 / f;
            if on + fall > p {
                return Err(Reject::Cycle(Some(on + fall)));
            }
            p
        }
        None => PERIOD_FACTOR * (on + fall),
    };
    let cycles =
        |on: f64, period: f64, samples: f64| cycles_at(req, t.level, &run, on, period, samples);
    let (on, period) = on_time(req, &cycles, on, t_s, period)?;
    let trial = cycles(on, period, SAMPLES)?;
    if trial.working > req.max_strain {
        return Err(Reject::Strain(trial.working));
    }
    design_of(m, req, space, c, &t, trial)
}

/// The design of a candidate's written cycles, where they meet the limits on the cycles as
/// simulated: the rise and fall times, the peak stress and, where asked, the total strain (the
/// working strain, largest less least strain, is held within its limit by `evaluate`).
fn design_of(
    m: &Material,
    req: &WireRequirement,
    space: &WireSpace,
    c: &Sized,
    t: &Terminals,
    trial: Trial,
) -> std::result::Result<WireDesign, Reject> {
    let Trial {
        on,
        period,
        duty,
        out,
        cycles,
        max_strain,
        working,
    } = trial;
    let sm = &out.summary;
    let (Some(rise), Some(fall)) = (sm.rise_time_s, sm.fall_time_s) else {
        return Err(Reject::Return);
    };
    if req.max_rise_time.is_some_and(|t| rise > t) {
        return Err(Reject::Rise(rise));
    }
    if req.max_fall_time.is_some_and(|t| fall > t) {
        return Err(Reject::Fall(fall));
    }
    if req.max_stress.is_some_and(|lim| sm.peak_stress_Pa > lim) {
        return Err(Reject::Stress(sm.peak_stress_Pa));
    }
    if req.max_total_strain.is_some_and(|lim| max_strain > lim) {
        return Err(Reject::TotalStrain(max_strain));
    }
    let area = PI * c.diameter * c.diameter / 4.0;
    let peak_power = out.samples.iter().map(|x| x.power).fold(0.0, f64::max);
    let energy = sm.energy_J / CYCLES as f64;
    Ok(WireDesign {
        bias: req.bias,
        diameter_m: c.diameter,
        count: c.count,
        paths: t.paths,
        length_m: c.la * (1.0 + c.prestrain),
        memorized_length_m: c.la,
        prestrain: c.prestrain,
        stroke_m: req.stroke,
        force_N: req.force,
        least_pull_N: c.least_pull,
        spring_stiffness_N_per_m: c.stiffness,
        spring_preload_N: c.preload,
        source: space.source,
        current_per_wire_A: t.i,
        terminal_current_A: t.i_t,
        terminal_voltage_V: t.i_t * t.r_cold,
        terminal_resistance_ohm: t.r_cold,
        period_s: period,
        duty,
        on_time_s: on,
        rise_time_s: rise,
        fall_time_s: fall,
        cycle_time_s: period,
        simulated_stroke_m: cycles.iter().map(|c| c.0).fold(f64::INFINITY, f64::min),
        peak_stress_Pa: sm.peak_stress_Pa,
        rest_stress_Pa: c.rest_stress,
        max_strain,
        recoverable_strain: working,
        peak_temperature_C: sm.peak_temperature_C,
        energy_per_cycle_J: energy,
        average_power_W: energy / period,
        peak_power_W: peak_power,
        mass_kg: m.density * area * c.la * c.count as f64,
        short_lived: sm.peak_stress_Pa > crate::constants::LONG_LIFE_STRESS * (1.0 + 1e-9),
    })
}

/// One simulated set of cycles at an on-time and period.
struct Trial {
    on: f64,
    period: f64,
    duty: f64,
    out: crate::sim::Outcome,
    /// Per cycle, the largest stroke and the stroke at its end, m.
    cycles: Vec<(f64, f64)>,
    /// Largest strain from the memorized length, and the largest less the least, –.
    max_strain: f64,
    working: f64,
}

/// Per cycle of `period`: the largest stroke in it and the stroke at its end (the last sample
/// before the next cycle starts), m.
pub fn cycle_strokes(samples: &[crate::sim::Sample], period: f64) -> Vec<(f64, f64)> {
    let mut out = vec![(f64::NEG_INFINITY, 0.0); CYCLES as usize];
    for x in samples {
        let k = ((x.time / period) * (1.0 + 1e-12)).floor() as usize;
        let k = k.min(CYCLES as usize - 1);
        out[k].0 = out[k].0.max(x.stroke);
        out[k].1 = x.stroke;
    }
    out
}

fn score(d: &WireDesign, o: WireObjective) -> f64 {
    match o {
        WireObjective::Energy => d.energy_per_cycle_J,
        WireObjective::Mass => d.mass_kg,
        WireObjective::CycleTime => d.cycle_time_s,
        WireObjective::Length => d.length_m,
    }
}

/// Searches diameters × counts (× spring travels) for wire designs that meet the requirement, each
/// simulated over [`CYCLES`] cycles; best first by the objective.
pub fn search_wires(m: &Material, req: &WireRequirement, space: &WireSpace) -> Result<WireOutcome> {
    req.validate()?;
    validate_space(space)?;
    let law = Constitutive::with_sublayers(m, req.model.sublayers);
    let travels: Vec<f64> = match req.bias {
        Bias::Spring => space.spring_travels.clone(),
        _ => vec![0.0],
    };
    let mut cands = Vec::new();
    for &d in &space.diameters {
        for n in space.counts.0..=space.counts.1 {
            for &r in &travels {
                cands.push((d, n, r));
            }
        }
    }
    let one = |&(d, n, r): &(f64, u32, f64)| lengthened(m, &law, req, space, d, n, r);
    #[cfg(feature = "parallel")]
    let results: Vec<_> = {
        use rayon::prelude::*;
        cands.par_iter().map(one).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let results: Vec<_> = cands.iter().map(one).collect();
    let mut stats = WireStats {
        candidates: cands.len() as u64,
        bundles: (space.diameters.len() as u64) * u64::from(space.counts.1 - space.counts.0 + 1),
        ..WireStats::default()
    };
    let mut designs = tally(results, &mut stats);
    // stable: ties keep the enumeration order (thinner, fewer wires first)
    designs.sort_by(|a, b| score(a, space.objective).total_cmp(&score(b, space.objective)));
    // one design per bundle (diameter, count): the best of its spring choices
    let mut seen = Vec::new();
    designs.retain(|d| {
        let k = (d.diameter_m.to_bits(), d.count);
        if seen.contains(&k) {
            false
        } else {
            seen.push(k);
            true
        }
    });
    stats.feasible_bundles = designs.len() as u64;
    designs.truncate(space.top.max(1));
    Ok(WireOutcome {
        designs,
        evaluated: stats.candidates,
        stats,
        objective: space.objective,
    })
}

/// The search space's own checks: diameters, counts, current and margin.
fn validate_space(space: &WireSpace) -> Result<()> {
    if space.diameters.is_empty() || space.diameters.iter().any(|d| !(*d > 0.0 && d.is_finite())) {
        return Err(Error::Input("wire diameters must be > 0".into()));
    }
    if !(1 <= space.counts.0 && space.counts.0 <= space.counts.1 && space.counts.1 <= 1000) {
        return Err(Error::Input(format!(
            "--count {}..{}: expected 1 ≤ A ≤ B ≤ 1000",
            space.counts.0, space.counts.1
        )));
    }
    if let Some(i) = space.current_per_wire {
        if !(i > 0.0 && i.is_finite()) {
            return Err(Error::Input("--current must be > 0 A".into()));
        }
    }
    if !(space.margin >= 0.0 && space.margin <= 10.0) {
        return Err(Error::Input("margin must be in [0, 10]".into()));
    }
    Ok(())
}

/// One candidate (diameter, count, spring travel), sized, then simulated; where the cycles stroke
/// more working strain w than the limit even at the least on-time (later cycles start warm and
/// stroke further), the wire is lengthened by (w/ε_w)^(1/p), w falling about as l_A^-p (p measured
/// from the last two attempts): the same stroke is then a smaller strain.
#[allow(clippy::too_many_arguments)]
fn lengthened(
    m: &Material,
    law: &Constitutive,
    req: &WireRequirement,
    space: &WireSpace,
    d: f64,
    n: u32,
    r: f64,
) -> std::result::Result<WireDesign, Reject> {
    let target = req.max_strain * PROBE_STRAIN_USE * LENGTHEN_AIM;
    let try_at = |lengthen: f64| {
        size(m, law, req, space, d, n, r, lengthen).and_then(|c| evaluate(m, req, space, &c))
    };
    // (lengthening, working strain) of the last attempt, and the exponent p of w ∝ l_A^-p
    let mut last: Option<(f64, f64)> = None;
    let mut p = LENGTHEN_EXPONENT;
    let mut lengthen = 1.0;
    let mut nearest = f64::INFINITY;
    for _ in 0..LENGTHEN_ATTEMPTS {
        match try_at(lengthen) {
            Err(Reject::Strain(w)) => {
                nearest = nearest.min(w);
                if let Some((l0, w0)) = last {
                    let q = (w0 / w).ln() / (lengthen / l0).ln();
                    if q.is_finite() && q > 0.05 {
                        p = q;
                    }
                }
                last = Some((lengthen, w));
                lengthen *= (w / target).powf(1.0 / p);
            }
            // lengthened past the need (w does not fall as a power of l_A everywhere): once
            // more between the last that stroked too far and this one, kept if it passes
            Ok(design) => {
                let w = design.recoverable_strain;
                return match last {
                    Some((l0, w0)) if w < LENGTHEN_OVERSHOOT * target && w0 > w => {
                        let between = l0 + (lengthen - l0) * (w0 - target) / (w0 - w);
                        try_at(between).or(Ok(design))
                    }
                    _ => Ok(design),
                };
            }
            other => return other,
        }
    }
    Err(Reject::Strain(nearest))
}

/// The feasible designs among the candidates' results, in their order; the rejections counted by
/// limit into `stats`, with the nearest miss of each.
fn tally(
    results: Vec<std::result::Result<WireDesign, Reject>>,
    stats: &mut WireStats,
) -> Vec<WireDesign> {
    let mut designs = Vec::new();
    let near = &mut stats.closest;
    for r in results {
        match r {
            Ok(d) => {
                stats.feasible += 1;
                designs.push(d);
            }
            Err(Reject::Strain(v)) => {
                stats.rejected_strain += 1;
                least(&mut near.working_strain, v);
            }
            Err(Reject::TotalStrain(v)) => {
                stats.rejected_total_strain += 1;
                least(&mut near.total_strain, v);
            }
            Err(Reject::Stress(v)) => {
                stats.rejected_stress += 1;
                least(&mut near.stress_Pa, v);
            }
            Err(Reject::Force) => stats.rejected_force += 1,
            Err(Reject::Length(v)) => {
                stats.rejected_length += 1;
                least(&mut near.length_m, v);
            }
            Err(Reject::Supply) => stats.rejected_supply += 1,
            Err(Reject::Return) => stats.rejected_return += 1,
            Err(Reject::Cycle(v)) => {
                stats.rejected_speed += 1;
                if let Some(v) = v {
                    least(&mut near.cycle_time_s, v);
                }
            }
            Err(Reject::Rise(v)) => {
                stats.rejected_speed += 1;
                least(&mut near.rise_time_s, v);
            }
            Err(Reject::Fall(v)) => {
                stats.rejected_speed += 1;
                least(&mut near.fall_time_s, v);
            }
        }
    }
    designs
}

/// `x` at three significant digits, rounded up (or down): a limit printed so it passes `x`.
fn admit(x: f64, up: bool) -> String {
    if !(x.is_finite() && x > 0.0) {
        return format!("{x}");
    }
    let q = 10f64.powi(2 - x.log10().floor() as i32);
    let v = if up { (x * q).ceil() } else { (x * q).floor() } / q;
    crate::units::fmt_num(v)
}

/// A value at three significant digits.
fn sig3(x: f64) -> String {
    if !(x.is_finite() && x > 0.0) {
        return format!("{x}");
    }
    let q = 10f64.powi(2 - x.log10().floor() as i32);
    crate::units::fmt_num((x * q).round() / q)
}

/// A fraction as a percentage at three significant digits.
fn pct(x: f64) -> String {
    format!("{} %", sig3(x * 100.0))
}

/// A stress in MPa at three significant digits.
fn mpa(x: f64) -> String {
    format!("{} MPa", sig3(x * 1e-6))
}

/// Why no design was found: for each limit that rejected candidates, how many it rejected, how far
/// the nearest of them misses it, and the flag value (or other change) that would pass it there.
pub fn infeasible_message(s: &WireStats, req: &WireRequirement) -> String {
    let c = &s.closest;
    let mut parts = strain_stress_misses(s, req);
    if s.rejected_force > 0 {
        parts.push(format!(
            "{} the load is below the detwinning stress (no stroke) or cannot be lifted (other --fiber or --count)",
            s.rejected_force
        ));
    }
    if s.rejected_length > 0 {
        let lim = req
            .max_length
            .map_or("none".into(), |l| format!("{} mm", sig3(l * 1e3)));
        let mut t = format!("{} longer than --max-length {lim}", s.rejected_length);
        if let Some(v) = c.length_m {
            t += &format!(
                " (the shortest is {} mm: --max-length {} mm would pass it, or a larger --max-strain or a smaller --margin shortens it)",
                sig3(v * 1e3),
                admit(v * 1e3, true)
            );
        }
        parts.push(t);
    }
    if s.rejected_supply > 0 {
        let how = if req.max_current.is_finite() || req.max_voltage.is_finite() {
            "a larger --max-current or --max-voltage"
        } else {
            "a larger --current"
        };
        parts.push(format!(
            "{} the supply cannot heat it to the stroke ({how})",
            s.rejected_supply
        ));
    }
    if s.rejected_return > 0 {
        parts.push(format!(
            "{} do not return when cooled (a lower --ambient, another --bias, or a material whose M_s is higher)",
            s.rejected_return
        ));
    }
    if s.rejected_speed > 0 {
        parts.push(format!(
            "{} too slow: {}",
            s.rejected_speed,
            speed_misses(c, req).join("; ")
        ));
    }
    format!(
        "none of {} candidates meets the requirement: {}",
        s.candidates,
        parts.join("; ")
    )
}

/// The misses of the working-strain, total-strain and stress limits, and what would pass each.
fn strain_stress_misses(s: &WireStats, req: &WireRequirement) -> Vec<String> {
    let c = &s.closest;
    let mut parts: Vec<String> = Vec::new();
    if s.rejected_strain > 0 {
        let mut t = format!(
            "{} stroke more working strain than --max-strain {}",
            s.rejected_strain,
            pct(req.max_strain)
        );
        if let Some(v) = c.working_strain {
            t += &format!(
                " (the nearest needs {}: --max-strain {} % would pass it, or a larger --margin lengthens the wire)",
                pct(v),
                admit(v * 100.0, true)
            );
        }
        parts.push(t);
    }
    if s.rejected_total_strain > 0 {
        let lim = req.max_total_strain.map_or("none".into(), pct);
        let mut t = format!(
            "{} strain beyond --max-total-strain {lim} cold",
            s.rejected_total_strain
        );
        if let Some(v) = c.total_strain {
            t += &format!(
                " (the nearest needs {}: --max-total-strain {} % would pass it, or more or thicker wires lower the stress)",
                pct(v),
                admit(v * 100.0, true)
            );
        }
        parts.push(t);
    }
    if s.rejected_stress > 0 {
        let lim = req.max_stress.map_or("none".into(), mpa);
        let mut t = format!("{} above --max-stress {lim}", s.rejected_stress);
        if let Some(v) = c.stress_Pa {
            t += &format!(
                " (the nearest needs {}: more or thicker wires (--count, --fiber) lower it; --max-stress {} MPa would pass it)",
                mpa(v),
                admit(v * 1e-6, true)
            );
        }
        parts.push(t);
    }
    parts
}

/// Why the too-slow candidates are: the fastest cycle against the required frequency's period,
/// and the quickest rise and fall against their limits, with what would pass each.
fn speed_misses(c: &WireMisses, req: &WireRequirement) -> Vec<String> {
    let mut why = Vec::new();
    if let Some(f) = req.frequency {
        why.push(match c.cycle_time_s {
            Some(v) => format!(
                "the fastest cycle (on-time and return) takes {} s > the {} s period at --frequency {} Hz (--frequency {} Hz would pass it)",
                sig3(v),
                sig3(1.0 / f),
                sig3(f),
                admit(1.0 / v, false)
            ),
            None => format!(
                "a later cycle does not return within the {} s period at --frequency {} Hz (a lower --frequency)",
                sig3(1.0 / f),
                sig3(f)
            ),
        });
    }
    if let (Some(v), Some(t)) = (c.rise_time_s, req.max_rise_time) {
        why.push(format!(
            "the quickest rise takes {} s > --max-rise-time {} s (--max-rise-time {} s would pass it)",
            sig3(v),
            sig3(t),
            admit(v, true)
        ));
    }
    if let (Some(v), Some(t)) = (c.fall_time_s, req.max_fall_time) {
        why.push(format!(
            "the quickest fall takes {} s > --max-fall-time {} s (--max-fall-time {} s would pass it)",
            sig3(v),
            sig3(t),
            admit(v, true)
        ));
    }
    why
}
