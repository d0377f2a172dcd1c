//! The time-domain engine: electro-thermal balance, rate-form kinetics and the quasi-static force
//! balance, integrated by an adaptive Dormand–Prince scheme that restarts at every drive
//! discontinuity and writes the trace at the requested interval from its continuous extension.
//!
//! State y = [T₁, ξ₁, T₂, ξ₂, E_in, Q_lost, L, V] (K, –, K, –, J, J, m, m/s); index 2–3 is the
//! antagonist (frozen when there is none). Quasi-static (the default, LGH97's model): the length is
//! algebraic, the force balance is solved for it at every evaluation at the current fractions, the
//! coupling dσ/dt ↔ dξ/dt is solved exactly (PHYSICS §3) and L, V stay frozen. With a mass on the
//! output, L and V are states: M dV/dt = F_load − F_actuator − c V.

pub mod dopri;
mod mechanics;
mod rates;
mod summary;

use crate::error::{Error, Result};
use crate::model::actuator::{ActuatorSpec, Mechanics};
use crate::model::constitutive::Constitutive;
use crate::model::drive::Drive;
use crate::model::load::{Inertia, Load};
use crate::model::material::Material;
use crate::model::phase::{Kinetics, ReturnMemory};
use crate::scenario::Scenario;
use dopri::{integrate, OdeSystem, Stats, Tolerances};
pub use mechanics::Equilibrium;
pub use summary::{run_warnings, Summary};

/// Dimension of the integrated state.
pub const N: usize = 8;

/// Most output rows one run may write (≈ 1.5 GB of samples).
pub const MAX_SAMPLES: usize = 10_000_000;

/// One output instant of the trace, SI (temperatures in K).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub time: f64,
    /// Terminal current of the driven actuator, A.
    pub current: f64,
    /// Terminal voltage, V.
    pub voltage: f64,
    /// Electrical power, W.
    pub power: f64,
    /// Fibre temperature, K.
    pub temperature: f64,
    pub martensite_fraction: f64,
    /// Fibre stress, Pa.
    pub stress: f64,
    pub strain: f64,
    /// Pull on the load (the load's tension), N.
    pub force: f64,
    /// Actuator length, m.
    pub length: f64,
    /// Contraction from the length at t = 0, m.
    pub stroke: f64,
    /// Terminal resistance, Ω.
    pub resistance: f64,
    /// Electrical energy in so far (both actuators), J.
    pub energy_in: f64,
    /// Heat lost to the surroundings so far (both actuators), J.
    pub heat_lost: f64,
    /// Antagonist temperature (K), fraction and stress (Pa), if there is one.
    pub antagonist: Option<(f64, f64, f64)>,
}

/// Result of a simulation: the trace, its summary and the integrator's work.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub samples: Vec<Sample>,
    pub summary: Summary,
    pub stats: Stats,
}

/// One actuator in the system with its precomputed constants.
#[derive(Debug, Clone)]
pub(crate) struct Unit {
    pub spec: ActuatorSpec,
    pub drive: Drive,
    /// Mass of one fibre segment, kg.
    pub segment_mass: f64,
    /// Number of fibre segments.
    pub fibers: f64,
    pub rest_length: f64,
}

/// Per-evaluation quantities of one actuator.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Heat {
    /// Joule power of one segment, W.
    pub joule: f64,
    /// Heat lost by one segment, W.
    pub loss: f64,
}

/// The simulated system: a scenario with its models built.
#[derive(Debug, Clone)]
pub struct System {
    pub(crate) material: Material,
    pub(crate) law: Constitutive,
    pub(crate) kinetics: Kinetics,
    pub(crate) units: Vec<Unit>,
    pub(crate) load: Load,
    pub(crate) scenario: Scenario,
    /// Sum of both lengths for an antagonist pair, m.
    pub(crate) total_length: f64,
    /// Last solved length (warm start of the force balance), m.
    pub(crate) guess: f64,
    /// Time of the current evaluation (for error messages), s.
    pub(crate) now: f64,
    /// Segment [start, end) the integrator is in: the drive is read as its left limit at `end`.
    segment_end: f64,
    /// A mass and damper on the output (the length becomes a state).
    pub(crate) inertia: Option<Inertia>,
    /// Return-point memory of each unit's kinetics (PHYSICS §2), updated after every accepted step.
    pub(crate) memory: Vec<ReturnMemory>,
    /// The state of the last evaluation and each unit's (u_A, u_M) there (K), for the memory update.
    pub(crate) probe: ([f64; N], [(f64, f64); 2]),
}

impl System {
    /// Builds the models of a scenario.
    pub fn new(sc: &Scenario) -> Result<Self> {
        let material = sc.material.clone();
        let mut units = vec![Unit::new(&sc.actuator, sc.drive.clone(), &material)];
        if let Some(a) = &sc.antagonist {
            units.push(Unit::new(&a.actuator, a.drive.clone(), &material));
        } else if matches!(sc.load, Load::Antagonist) {
            return Err(Error::Input(
                "load.kind = \"antagonist\" needs an antagonist actuator".into(),
            ));
        }
        let total_length = units.iter().map(|u| u.rest_length).sum();
        let guess = units[0].rest_length;
        Ok(System {
            law: Constitutive::with_sublayers(&material, sc.simulation.sublayers),
            kinetics: Kinetics::new(sc.simulation.kinetics, &material),
            material,
            units,
            load: sc.load.clone(),
            scenario: sc.clone(),
            total_length,
            guess,
            now: 0.0,
            segment_end: f64::INFINITY,
            inertia: if matches!(sc.load, Load::Blocked) {
                None
            } else {
                sc.inertia
            },
            memory: Vec::new(),
            probe: ([f64::NAN; N], [(f64::NAN, f64::NAN); 2]),
        })
    }

    /// The scenario simulated.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Whether the second unit (antagonist) exists.
    pub fn has_antagonist(&self) -> bool {
        self.units.len() > 1
    }

    /// Terminal current of unit k at t, read as the left limit at the end of the current segment.
    fn terminal_current(&self, k: usize, t: f64) -> f64 {
        let te = if t >= self.segment_end {
            self.segment_end - 4.0 * f64::EPSILON * self.segment_end.abs().max(1e-300)
        } else {
            t
        };
        self.units[k].drive.current(te)
    }

    /// Joule heating and losses of one fibre segment of unit k [PHYSICS §1]:
    /// P = i² R(ξ, T, ε), Q = q(T) π d_f l_A √(1+ε); or, with the paper's constants, m c_p (C i², a (T − T∞)).
    pub(crate) fn heat(&self, k: usize, t: f64, temp: f64, xi: f64, strain: f64) -> Heat {
        let u = &self.units[k];
        let i_f = self.terminal_current(k, t) / u.spec.paths as f64;
        let env = &self.scenario.environment;
        let mcp = u.segment_mass * self.material.specific_heat;
        if let Some(l) = env.lumped {
            let r = l.c * mcp;
            return Heat {
                joule: i_f * i_f * r,
                loss: l.a * mcp * (temp - env.ambient),
            };
        }
        let r = u.spec.fiber_resistance(&self.material, xi, temp, strain);
        let q = env.cooling.heat_flux(
            temp,
            env.ambient,
            u.spec.geometry.fiber_diameter(),
            self.material.emissivity,
        );
        Heat {
            joule: i_f * i_f * r,
            loss: q * u.spec.fiber_surface(strain),
        }
    }

    /// Initial state: ambient temperature, ξ on the major cooling branch at the rest stress.
    pub fn initial_state(&mut self) -> Result<[f64; N]> {
        let amb = self.scenario.environment.ambient;
        // the balance must have exactly one solution before anything is solved (snap-through)
        self.check_unique_equilibrium(1.0, 1.0)?;
        let mut xi = [1.0, 1.0];
        for _ in 0..4 {
            let eq = self.equilibrium(xi[0], xi[1])?;
            for (k, x) in xi.iter_mut().enumerate().take(self.units.len()) {
                let s = eq.unit(k).map(|m| m.stress).unwrap_or(0.0);
                *x = self
                    .kinetics
                    .cooling_branch(amb - s / self.material.stress_slope_martensite);
            }
        }
        self.check_unique_equilibrium(xi[0], xi[1])?;
        // the run starts at rest in the static balance, with or without a mass on the output
        let eq = self.equilibrium(xi[0], xi[1])?;
        let length = eq.length;
        let (ca, cm) = (
            self.material.stress_slope_austenite,
            self.material.stress_slope_martensite,
        );
        // each unit arrived at its state on the major cooling branch: nothing remembered yet
        self.memory = (0..self.units.len())
            .map(|k| {
                let s = eq.unit(k).map(|m| m.stress).unwrap_or(0.0);
                ReturnMemory::new(&self.kinetics, amb - s / ca, amb - s / cm, xi[k])
            })
            .collect();
        Ok([amb, xi[0], amb, xi[1], 0.0, 0.0, length, 0.0])
    }

    /// The balance (quasi-static) or the mechanics at the state's length (with a mass on the output).
    fn state_mechanics(&mut self, y: &[f64; N]) -> Result<Equilibrium> {
        let (xi1, xi2) = (y[1].clamp(0.0, 1.0), y[3].clamp(0.0, 1.0));
        if self.inertia.is_some() {
            self.mechanics_at(y[6], xi1, xi2)
        } else {
            self.equilibrium(xi1, xi2)
        }
    }

    /// Right-hand side at (t, y): force balance, heat and the exact rate coupling.
    pub(crate) fn evaluate(&mut self, t: f64, y: &[f64; N]) -> Result<[f64; N]> {
        self.now = t;
        let xi = [y[1].clamp(0.0, 1.0), y[3].clamp(0.0, 1.0)];
        let eq = self.state_mechanics(y)?;
        let velocity = if self.inertia.is_some() { y[7] } else { 0.0 };
        let n = self.units.len();
        let mut heat = [Heat::default(); 2];
        let mut a0 = [0.0; 2];
        let mut mech: [Option<Mechanics>; 2] = [None, None];
        for k in 0..n {
            let m = *eq.unit(k).expect("unit solved");
            heat[k] = self.heat(k, t, y[2 * k], xi[k], m.kin.strain);
            let mcp = self.units[k].segment_mass * self.material.specific_heat;
            a0[k] = (heat[k].joule - heat[k].loss) / mcp;
            mech[k] = Some(m);
        }
        let dxi = self.fraction_rates(&eq, &mech, a0, xi, [y[0], y[2]], velocity);
        let b0 = self.material.latent_heat / self.material.specific_heat;
        let mut dy = [0.0; N];
        for k in 0..n {
            dy[2 * k] = a0[k] + b0 * dxi[k];
            dy[2 * k + 1] = dxi[k];
            dy[4] += self.units[k].fibers * heat[k].joule;
            dy[5] += self.units[k].fibers * heat[k].loss;
        }
        if let Some(inertia) = self.inertia {
            // M dV/dt = F_load − F_actuator − c V, where the residual G = F₁ − F_load [PHYSICS §5]
            dy[6] = y[7];
            dy[7] = (-eq.residual - inertia.damping * y[7]) / inertia.mass;
        }
        Ok(dy)
    }

    /// Output sample at (t, y): the force balance and the electrical state (no rates, no losses).
    pub(crate) fn sample(&mut self, t: f64, y: &[f64; N], l0: f64) -> Result<Sample> {
        self.now = t;
        let eq = self.state_mechanics(y)?;
        let u = &self.units[0];
        let m = eq.unit(0).expect("unit 0");
        let current = self.terminal_current(0, t);
        let fiber_r = match self.scenario.environment.lumped {
            Some(l) => l.c * u.segment_mass * self.material.specific_heat,
            None => {
                u.spec
                    .fiber_resistance(&self.material, y[1].clamp(0.0, 1.0), y[0], m.kin.strain)
            }
        };
        let resistance = u.spec.terminal_resistance(fiber_r);
        let voltage = current * resistance;
        let force = match self.load {
            Load::None => 0.0,
            _ => m.force,
        };
        Ok(Sample {
            time: t,
            current,
            voltage,
            power: current * voltage,
            temperature: y[0],
            martensite_fraction: y[1].clamp(0.0, 1.0),
            stress: m.stress,
            strain: m.kin.strain,
            force,
            length: eq.length,
            stroke: l0 - eq.length,
            resistance,
            energy_in: y[4],
            heat_lost: y[5],
            antagonist: eq.unit(1).map(|m2| (y[2], y[3].clamp(0.0, 1.0), m2.stress)),
        })
    }
}

impl Unit {
    fn new(spec: &ActuatorSpec, drive: Drive, m: &Material) -> Self {
        Unit {
            spec: spec.clone(),
            drive,
            segment_mass: spec.fiber_segment_mass(m),
            fibers: spec.geometry.fiber_count() as f64,
            rest_length: spec.geometry.rest_length(),
        }
    }
}

impl OdeSystem<N> for System {
    fn rhs(&mut self, t: f64, y: &[f64; N]) -> Result<[f64; N]> {
        let dy = self.evaluate(t, y)?;
        // fraction_rates left this state's effective temperatures in probe.1
        self.probe.0 = *y;
        Ok(dy)
    }

    /// Feeds the accepted state to each unit's return-point memory (PHYSICS §2).
    fn accepted(&mut self, t: f64, y: &[f64; N], _dy: &[f64; N]) -> bool {
        // the integrator's last evaluation is normally at this very state; otherwise evaluate it
        if self.probe.0 != *y && self.rhs(t, y).is_err() {
            return false;
        }
        let mut changed = false;
        for k in 0..self.memory.len() {
            let (u_a, u_m) = self.probe.1[k];
            let xi = y[2 * k + 1].clamp(0.0, 1.0);
            changed |= self.memory[k].observe(&self.kinetics, u_a, u_m, xi);
        }
        changed
    }
}

/// Tolerances for the state vector from the simulation settings.
fn tolerances(sc: &Scenario, energy_scale: f64) -> Tolerances<N> {
    let s = &sc.simulation;
    let at = s.atol_temperature;
    let ax = at / 100.0;
    // length to 1e-12 m and velocity to 1e-9 m/s at least (the relative part dominates)
    Tolerances {
        rtol: s.rtol,
        atol: [
            at,
            ax,
            at,
            ax,
            energy_scale * ax,
            energy_scale * ax,
            1e-12,
            1e-9,
        ],
        max_step: s.max_step,
        fixed_step: None,
    }
}

/// Simulates a scenario with its own settings.
pub fn simulate(sc: &Scenario) -> Result<Outcome> {
    simulate_with(sc, None)
}

/// Simulates a scenario; `fixed_step` forces constant steps (no error control) for convergence studies.
pub fn simulate_with(sc: &Scenario, fixed_step: Option<f64>) -> Result<Outcome> {
    let started = std::time::Instant::now();
    let mut sys = System::new(sc)?;
    let y0 = sys.initial_state()?;
    let duration = sc.simulation.duration;
    let dt_out = sc.simulation.output_interval;
    // energy scale: heat capacity of all fibres times one kelvin
    let energy_scale: f64 = sys
        .units
        .iter()
        .map(|u| u.fibers * u.segment_mass * sys.material.specific_heat)
        .sum();
    let mut tol = tolerances(sc, energy_scale);
    tol.fixed_step = fixed_step;
    let rows = (duration / dt_out * (1.0 + 1e-12)).floor();
    if !(rows.is_finite() && rows <= MAX_SAMPLES as f64) {
        return Err(Error::Input(format!(
            "the trace would have {rows:.3e} rows (simulation.duration / simulation.output_interval); at most {MAX_SAMPLES:.0e}: raise simulation.output_interval"
        )));
    }
    let n_out = rows as usize;
    let out_time = |k: usize| (k as f64 * dt_out).min(duration);
    let mut samples = Vec::with_capacity(n_out + 2);
    let l0 = sys.equilibrium(y0[1], y0[3])?.length;
    samples.push(sys.sample(0.0, &y0, l0)?);
    let mut next = 1usize;
    let mut bps: Vec<f64> = Vec::new();
    for u in &sys.units {
        bps.extend(u.drive.breakpoints(duration));
    }
    bps.push(duration);
    bps.sort_by(f64::total_cmp);
    bps.dedup();
    let mut stats = Stats::default();
    let mut t = 0.0;
    let mut y = y0;
    let mut h = 0.0;
    for &b in &bps {
        if b <= t {
            continue;
        }
        sys.segment_end = b;
        let mut pending: Vec<(usize, [f64; N])> = Vec::new();
        let (y_end, h_last) = integrate(&mut sys, t, y, b, h, &tol, &mut stats, |step| {
            while next <= n_out && out_time(next) <= step.t1() * (1.0 + 1e-14) {
                let tk = out_time(next);
                if tk < step.t0 {
                    break;
                }
                pending.push((next, step.eval(tk)));
                next += 1;
            }
            Ok(())
        })?;
        // samples are evaluated after the segment so the system's warm start follows the steps
        for (k, yk) in pending {
            samples.push(sys.sample(out_time(k), &yk, l0)?);
        }
        t = b;
        y = y_end;
        h = h_last;
    }
    if samples
        .last()
        .is_some_and(|s| s.time < duration * (1.0 - 1e-12))
    {
        samples.push(sys.sample(duration, &y, l0)?);
    }
    let drive = &sc.drive;
    let summary = summary::summarize(
        &samples,
        drive,
        duration,
        stats,
        started.elapsed().as_secs_f64(),
        &sys,
        &y0,
        &y,
    );
    Ok(Outcome {
        samples,
        summary,
        stats,
    })
}
