//! The time-domain engine: electro-thermal balance, rate-form kinetics and the quasi-static force
//! balance, integrated by an adaptive Dormand–Prince scheme that chooses its step afresh at every
//! drive discontinuity and writes the trace at the requested interval from its continuous extension
//! (`run`); PHYSICS §5.5.
//!
//! State y = [T₁, ξ₁, T₂, ξ₂, E_in, Q_lost, L, V, ε_t1, ε_t2] (K, –, K, –, J, J, m, m/s, –, –); index
//! 2–3 is the antagonist (frozen when there is none); ε_t is the transformation-strain law's (PHYSICS
//! §3.6), frozen for the sublayer laws. Quasi-static (the default, LGH97's model): the length is
//! algebraic, the force balance is solved for it at every evaluation at the current fractions, the
//! coupling dσ/dt ↔ dξ/dt is solved exactly (PHYSICS §3) and L, V stay frozen. With a mass on the
//! output, L and V are states: M dV/dt = F_load − F_actuator − c V.

pub mod axial;
pub mod dopri;
mod mechanics;
mod rates;
mod run;
pub mod state;
mod summary;

use crate::error::{Invalid, Result};
use crate::model::actuator::{ActuatorSpec, Mechanics};
use crate::model::constitutive::{Constitutive, Manifold};
use crate::model::drive::{Drive, Source, Supply};
use crate::model::load::{Inertia, Load};
use crate::model::material::Material;
use crate::model::phase::{Kinetics, ReturnMemory};
use crate::scenario::Scenario;
use dopri::OdeSystem;
pub use mechanics::Equilibrium;
pub use run::{simulate, simulate_with, Outcome, Simulation};
pub use summary::{drive_onsets, has_stroke, run_warnings, Summary, MIN_RISE_STROKE};

pub use state::N;
use state::{frac, strain, temp, ENERGY_IN, HEAT_LOST, LENGTH, VELOCITY};

/// Most output rows one run may write (≈ 300 MB of samples; 1e7 rows would take 12 GB).
pub const MAX_SAMPLES: usize = 2_000_000;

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
    /// Fibre temperature, K (the length-mean of a clamped wire's profile).
    pub temperature: f64,
    /// Hottest point of the fibre, K (the temperature itself for the lumped wire).
    pub temperature_max: f64,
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

/// One actuator in the system with its precomputed constants.
#[derive(Debug, Clone)]
pub(crate) struct Unit {
    pub spec: ActuatorSpec,
    pub drive: Drive,
    pub supply: Supply,
    /// Mass of one fibre segment, kg.
    pub segment_mass: f64,
    /// Number of fibre segments.
    pub fibers: f64,
    pub rest_length: f64,
    /// The geometry's chord, m (computed once: `spec.geometry.chord()`).
    pub chord: f64,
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
    /// Segment [start, end] between consecutive drive breakpoints that the integrator is in: the drive
    /// is read strictly inside it (`Drive::current_in`).
    pub(crate) segment: (f64, f64),
    /// The last force balance solved and the fractions it was solved at.
    pub(crate) last_balance: Option<(f64, f64, [f64; 2], Equilibrium)>,
    /// Each unit's transformation strain ε_t that the balance is solved at (the transformation-strain
    /// law's state, PHYSICS §3.6; ignored by the sublayer laws).
    pub(crate) eps_t: [f64; 2],
    /// A mass and damper on the output (the length becomes a state).
    pub(crate) inertia: Option<Inertia>,
    /// Return-point memory of each unit's kinetics (PHYSICS §2), updated after every accepted step.
    pub(crate) memory: Vec<ReturnMemory>,
    /// The state of the last evaluation and each unit's (u_A, u_M) there (K), for the memory update.
    pub(crate) probe: ([f64; N], [(f64, f64); 2]),
    /// Whether each unit's martensite is on the detwinning manifold ε_t = ξ D(σ), detwinning in
    /// step with it (the exact maximum's sliding mode, PHYSICS §3.6); updated after accepted steps.
    pub(crate) sliding: [bool; 2],
    /// Each unit's rates about the manifold at the probe's state, and its gap at the last accepted
    /// step (for the sliding mode's entry).
    pub(crate) manifold: [Option<Manifold>; 2],
    pub(crate) last_gap: [f64; 2],
    /// The gap above the manifold within which a unit joins it, ten of ε_t's absolute tolerances.
    pub(crate) sliding_band: f64,
}

impl System {
    /// Builds the models of a scenario.
    pub fn new(sc: &Scenario) -> Result<Self> {
        let material = sc.material.clone();
        let mut units = vec![Unit::new(
            &sc.actuator,
            sc.drive.clone(),
            sc.supply,
            &material,
        )];
        if let Some(a) = &sc.antagonist {
            units.push(Unit::new(&a.actuator, a.drive.clone(), a.supply, &material));
        } else if matches!(sc.load, Load::Antagonist) {
            return Err(Invalid::message(
                "load",
                "kind",
                None,
                f64::NAN,
                "\"antagonist\" needs an antagonist actuator",
            )
            .into());
        }
        let total_length = units.iter().map(|u| u.rest_length).sum();
        let guess = units[0].rest_length;
        Ok(System {
            law: Constitutive::with_sublayers(&material, sc.simulation.sublayers)
                .with_detwinning_width(sc.simulation.detwinning_width),
            kinetics: Kinetics::new(sc.simulation.kinetics, &material),
            material,
            units,
            load: sc.load.clone(),
            scenario: sc.clone(),
            total_length,
            guess,
            now: 0.0,
            segment: (0.0, f64::INFINITY),
            last_balance: None,
            eps_t: [0.0; 2],
            inertia: if matches!(sc.load, Load::Blocked) {
                None
            } else {
                sc.inertia
            },
            memory: Vec::new(),
            probe: ([f64::NAN; N], [(f64::NAN, f64::NAN); 2]),
            sliding: [false; 2],
            manifold: [None; 2],
            last_gap: [f64::NAN; 2],
            sliding_band: 10.0 * run::strain_atol(&sc.simulation),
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

    /// Whether unit k's temperature is prescribed (an oven or bath) rather than integrated.
    pub(crate) fn prescribed(&self, k: usize) -> bool {
        matches!(self.units[k].supply.source, Source::Temperature)
    }

    /// Longest step inside the drive segment (a, b) that keeps every prescribed temperature ramp to
    /// an eighth of the narrowest transformation band per step, s (∞ without a ramp). The integrator's
    /// stages then sample each band: a temperature prescribed across a whole band in one step (no
    /// thermal lag limits it) would otherwise step over a branch that is flat outside the band
    /// (Tanaka's), and transform nothing.
    pub(crate) fn ramp_step_limit(&self, a: f64, b: f64) -> f64 {
        let m = &self.material;
        let band =
            (m.austenite_finish - m.austenite_start).min(m.martensite_start - m.martensite_finish);
        (0..self.units.len())
            .filter(|&k| self.prescribed(k))
            .map(|k| self.units[k].drive.slope_in(a, b).abs())
            .filter(|s| *s > 0.0)
            .map(|s| band / (8.0 * s))
            .fold(f64::INFINITY, f64::min)
    }

    /// Unit k's temperature at t = 0: the prescribed one, or the ambient, K.
    fn start_temperature(&self, k: usize) -> f64 {
        if self.prescribed(k) {
            self.units[k].drive.current(0.0)
        } else {
            self.scenario.environment.ambient
        }
    }

    /// The drive's waveform of unit k at t, on the piece that holds the current segment (A, V or W).
    pub(crate) fn drive_value(&self, k: usize, t: f64) -> f64 {
        let (a, b) = self.segment;
        self.units[k].drive.current_in(t, a, b)
    }

    /// Terminal current of unit k at t with terminal resistance r (Ω), through its supply, A.
    pub(crate) fn terminal_current(&self, k: usize, t: f64, r: f64) -> f64 {
        self.units[k].supply.current(self.drive_value(k, t), r)
    }

    /// Resistance of one fibre segment of unit k, Ω; with the paper's constants, C m c_p (so that
    /// i² R is the paper's Joule term).
    fn fiber_r(&self, k: usize, xi: f64, temp: f64, strain: f64, stress: f64) -> f64 {
        let u = &self.units[k];
        match self.scenario.environment.lumped {
            Some(l) => l.c * u.segment_mass * self.material.specific_heat,
            None => u.spec.fiber_resistance_oriented(
                &self.material,
                xi,
                temp,
                strain,
                self.detwinned_share(k, xi, stress),
            ),
        }
    }

    /// The detwinned share of unit k's martensite, d = (τ/ξ)/H_sat ∈ [0, 1] (transformation-strain
    /// law; 0 for the sublayer laws, whose martensite resistivity is the twinned one) [PHYSICS §1].
    fn detwinned_share(&self, k: usize, xi: f64, stress: f64) -> f64 {
        if !self.transformation_law() {
            return 0.0;
        }
        self.law.orientation_share(stress, xi, self.eps_t[k])
    }

    /// Whether the transformation-strain law (with its integrated ε_t) is in use.
    pub(crate) fn transformation_law(&self) -> bool {
        self.law.carries_transformation_strain()
    }

    /// Joule heating and losses of one fibre segment of unit k [PHYSICS §1]:
    /// P = i² R(ξ, T, ε), Q = q(T) π d_f l_A √(1+ε); or, with the paper's constants, m c_p (C i², a (T − T∞)).
    pub(crate) fn heat(&self, k: usize, t: f64, temp: f64, xi: f64, m: &Mechanics) -> Heat {
        let strain = m.kin.strain;
        let u = &self.units[k];
        let r = self.fiber_r(k, xi, temp, strain, m.stress);
        let i_f = self.terminal_current(k, t, u.spec.terminal_resistance(r)) / u.spec.paths as f64;
        let env = &self.scenario.environment;
        let mcp = u.segment_mass * self.material.specific_heat;
        if let Some(l) = env.lumped {
            return Heat {
                joule: i_f * i_f * r,
                loss: l.a * mcp * (temp - env.ambient),
            };
        }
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
        let start = [
            self.start_temperature(0),
            self.start_temperature(1.min(self.units.len() - 1)),
        ];
        if self.transformation_law() {
            self.eps_t = [f64::NAN; 2];
        }
        // the balance must have exactly one solution before anything is solved (snap-through)
        self.check_unique_equilibrium(1.0, 1.0)?;
        let mut xi = [1.0, 1.0];
        for _ in 0..4 {
            let eq = self.equilibrium(xi[0], xi[1])?;
            for (k, x) in xi.iter_mut().enumerate().take(self.units.len()) {
                let s = eq.unit(k).map(|m| m.stress).unwrap_or(0.0);
                *x = self
                    .kinetics
                    .cooling_branch(self.material.effective_temperatures(start[k], s).1);
            }
        }
        if self.transformation_law() {
            // the martensite formed under the rest load: ε_t = ξ max(H(σ), D(σ)) at the stress of
            // the balance solved with that law (a NaN ε_t selects it) [PHYSICS §3.6]
            let eq = self.equilibrium(xi[0], xi[1])?;
            for (k, &x) in xi.iter().enumerate().take(self.units.len()) {
                let s = eq.unit(k).map(|m| m.stress).unwrap_or(0.0);
                self.eps_t[k] = self.law.formed_strain(s, x);
            }
            for k in self.units.len()..state::UNITS {
                self.eps_t[k] = 0.0;
            }
        }
        self.check_unique_equilibrium(xi[0], xi[1])?;
        // the run starts at rest in the static balance, with or without a mass on the output
        let eq = self.equilibrium(xi[0], xi[1])?;
        let length = eq.length;
        // each unit arrived at its state on the major cooling branch: nothing remembered yet
        // no unit starts on the detwinning manifold: the first accepted step finds it
        self.sliding = [false; 2];
        self.manifold = [None; 2];
        self.last_gap = [f64::NAN; 2];
        self.memory = (0..self.units.len())
            .map(|k| {
                let s = eq.unit(k).map(|m| m.stress).unwrap_or(0.0);
                let (u_a, u_m) = self.material.effective_temperatures(start[k], s);
                ReturnMemory::new(&self.kinetics, u_a, u_m, xi[k])
            })
            .collect();
        let mut y = state::initial(start, xi, length);
        for k in 0..state::UNITS {
            y[strain(k)] = self.eps_t[k];
        }
        Ok(y)
    }

    /// The balance (quasi-static) or the mechanics at the state's length (with a mass on the output).
    fn state_mechanics(&mut self, y: &[f64; N]) -> Result<Equilibrium> {
        self.eps_t = [y[strain(0)], y[strain(1)]];
        for k in 0..state::UNITS {
            if self.sliding[k] {
                // on the manifold τ = ξ D(σ): max(0, ξ D) is that, whatever ε_t has drifted to
                self.eps_t[k] = 0.0;
            }
        }
        let (xi1, xi2) = (y[frac(0)].clamp(0.0, 1.0), y[frac(1)].clamp(0.0, 1.0));
        if self.inertia.is_some() {
            self.mechanics_at(y[LENGTH], xi1, xi2)
        } else {
            self.equilibrium(xi1, xi2)
        }
    }

    /// Right-hand side at (t, y): force balance, heat and the exact rate coupling.
    pub(crate) fn evaluate(&mut self, t: f64, y: &[f64; N]) -> Result<[f64; N]> {
        self.now = t;
        let xi = [y[frac(0)].clamp(0.0, 1.0), y[frac(1)].clamp(0.0, 1.0)];
        let eq = self.state_mechanics(y)?;
        let velocity = if self.inertia.is_some() {
            y[VELOCITY]
        } else {
            0.0
        };
        let n = self.units.len();
        let mut heat = [Heat::default(); 2];
        let mut a0 = [0.0; 2];
        let mut mech: [Option<Mechanics>; 2] = [None, None];
        let b0 = self.material.latent_heat / self.material.specific_heat;
        let mut latent = [b0; 2];
        for k in 0..n {
            let m = *eq.unit(k).expect("unit solved");
            if self.prescribed(k) {
                // an oven: dT/dt is the waveform's, and it takes the latent heat [PHYSICS §1]
                let (a, b) = self.segment;
                a0[k] = self.units[k].drive.slope_in(a, b);
                latent[k] = 0.0;
            } else {
                heat[k] = self.heat(k, t, y[temp(k)], xi[k], &m);
                let mcp = self.units[k].segment_mass * self.material.specific_heat;
                a0[k] = (heat[k].joule - heat[k].loss) / mcp;
            }
            mech[k] = Some(m);
        }
        let (dxi, dsigma) = self.fraction_rates(
            &eq,
            &mech,
            rates::Heating { a0, latent },
            xi,
            [y[temp(0)], y[temp(1)]],
            velocity,
        );
        let mut dy = [0.0; N];
        for k in 0..n {
            dy[temp(k)] = a0[k] + latent[k] * dxi[k];
            dy[frac(k)] = dxi[k];
            if self.transformation_law() {
                dy[strain(k)] = self.strain_rate(k, &mech, xi[k], y[strain(k)], dxi[k], dsigma[k]);
            }
            dy[ENERGY_IN] += self.units[k].fibers * heat[k].joule;
            dy[HEAT_LOST] += self.units[k].fibers * heat[k].loss;
        }
        if let Some(inertia) = self.inertia {
            // M dV/dt = F_load − F_actuator − c V, where the residual G = F₁ − F_load [PHYSICS §5]
            dy[LENGTH] = y[VELOCITY];
            dy[VELOCITY] = (-eq.residual - inertia.damping * y[VELOCITY]) / inertia.mass;
        }
        Ok(dy)
    }

    /// dε_t/dt of unit k moving at (ξ̇, σ̇) [PHYSICS §3.6]: off the detwinning manifold
    /// H ξ̇₊ + (ε_t/ξ) ξ̇₋ + θ ξ D′ σ̇₊ (θ the weight of the maximum, 0 or 1 when exact); on it
    /// d(ξD)/dt = D ξ̇ + ξ D′ σ̇, so that ε_t keeps to ξ D(σ). Leaves the manifold's rates for the
    /// sliding mode's update after the step.
    fn strain_rate(
        &mut self,
        k: usize,
        mech: &[Option<Mechanics>; 2],
        xi: f64,
        eps_t: f64,
        dxi: f64,
        dsigma: f64,
    ) -> f64 {
        let m = mech[k].expect("unit solved");
        let on = self.law.manifold(m.stress, xi, eps_t, dxi, dsigma);
        self.manifold[k] = Some(on);
        if self.sliding[k] {
            on.along
        } else {
            on.off
        }
    }

    /// The sliding mode's update after an accepted step [PHYSICS §3.6]: a unit joins the manifold
    /// when its gap ξD − ε_t has reached it from below (or lies within `band` above it) and both
    /// sides carry the state onto it (Filippov's condition); it leaves when either side carries the
    /// state off. Only with the exact maximum (a rounded one has no manifold to slide on). Returns
    /// whether a unit changed mode (the right-hand side changed).
    fn update_sliding(&mut self, band: f64) -> bool {
        if !self.transformation_law() || self.law.moduli().width > 0.0 {
            return false;
        }
        let mut changed = false;
        for k in 0..self.units.len() {
            let Some(on) = self.manifold[k] else { continue };
            let was = self.sliding[k];
            if was {
                self.sliding[k] = !on.releases();
            } else {
                let arrived = self.last_gap[k] < 0.0 && on.gap >= 0.0;
                let near = (0.0..=band).contains(&on.gap);
                self.sliding[k] = (arrived || near) && on.attracts();
            }
            self.last_gap[k] = on.gap;
            changed |= self.sliding[k] != was;
        }
        changed
    }

    /// Terminal resistance of unit k at y, Ω.
    pub(crate) fn terminal_resistance_at(&mut self, k: usize, y: &[f64; N]) -> Result<f64> {
        let eq = self.state_mechanics(y)?;
        let u = &self.units[k];
        let strain = eq.unit(k).map(|m| m.kin.strain).unwrap_or(0.0);
        let stress = eq.unit(k).map(|m| m.stress).unwrap_or(0.0);
        let fiber_r = self.fiber_r(k, y[frac(k)].clamp(0.0, 1.0), y[temp(k)], strain, stress);
        Ok(u.spec.terminal_resistance(fiber_r))
    }

    /// Output sample at (t, y): the force balance and the electrical state (no rates, no losses).
    pub(crate) fn sample(&mut self, t: f64, y: &[f64; N], l0: f64) -> Result<Sample> {
        self.now = t;
        let eq = self.state_mechanics(y)?;
        let u = &self.units[0];
        let m = eq.unit(0).expect("unit 0");
        let fiber_r = self.fiber_r(
            0,
            y[frac(0)].clamp(0.0, 1.0),
            y[temp(0)],
            m.kin.strain,
            m.stress,
        );
        let resistance = u.spec.terminal_resistance(fiber_r);
        let current = self.terminal_current(0, t, resistance);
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
            temperature: y[temp(0)],
            temperature_max: y[temp(0)],
            martensite_fraction: y[frac(0)].clamp(0.0, 1.0),
            stress: m.stress,
            strain: m.kin.strain,
            force,
            length: eq.length,
            stroke: l0 - eq.length,
            resistance,
            energy_in: y[ENERGY_IN],
            heat_lost: y[HEAT_LOST],
            antagonist: eq
                .unit(1)
                .map(|m2| (y[temp(1)], y[frac(1)].clamp(0.0, 1.0), m2.stress)),
        })
    }
}

impl Unit {
    fn new(spec: &ActuatorSpec, drive: Drive, supply: Supply, m: &Material) -> Self {
        Unit {
            spec: spec.clone(),
            drive,
            supply,
            segment_mass: spec.fiber_segment_mass(m),
            fibers: spec.geometry.fiber_count() as f64,
            rest_length: spec.geometry.rest_length(),
            chord: spec.geometry.chord(),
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

    /// The switch to detwinning inside a step: a unit off the manifold whose gap ξD − ε_t went
    /// from below 0 at the step's start to above it at its end (the last evaluation), at the
    /// fraction where the gap, linear over the step, crosses 0 (the stress–strain stiffness drops
    /// about 25-fold there, PHYSICS §3.6).
    fn kink_fraction(&mut self, _y0: &[f64; N], y1: &[f64; N]) -> Option<f64> {
        if self.probe.0 != *y1 {
            return None;
        }
        (0..self.units.len())
            .filter(|&k| !self.sliding[k])
            .filter_map(|k| {
                let (g0, g1) = (self.last_gap[k], self.manifold[k]?.gap);
                (g0 < 0.0 && g1 > 0.0).then(|| g0 / (g0 - g1))
            })
            .reduce(f64::min)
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
            let xi = y[frac(k)].clamp(0.0, 1.0);
            changed |= self.memory[k].observe(&self.kinetics, u_a, u_m, xi);
        }
        changed |= self.update_sliding(self.sliding_band);
        changed
    }

    /// The physical domain of a trial stage: finite, T > 0 K and ξ within [−0.5, 1.5] for each unit
    /// (ξ is clamped to [0, 1] when read; further out, a stage is an overshoot of a too-long step), a
    /// positive length when the length is a state.
    fn admissible(&self, y: &[f64; N]) -> bool {
        y.iter().all(|v| v.is_finite())
            && (0..self.units.len()).all(|k| y[temp(k)] > 0.0 && (-0.5..=1.5).contains(&y[frac(k)]))
            && (self.inertia.is_none() || y[LENGTH] > 0.0)
    }

    /// Rest: no moving mass, a drive that does not change in this segment, and for each unit a
    /// temperature within a tenth of its tolerance of the steady state, |dT/dt| / a < atol_T / 10,
    /// with the decay rate a = −∂(dT/dt)/∂T > 0 by a finite difference (a stable balance), and a
    /// fraction whose remaining change is within its tolerance: |dξ/dt| min(b − t, 1/a) < atol_ξ (ξ
    /// follows the temperature's decaying deviation). The deviation then only decays: T and ξ stay, the energy in grows at its
    /// present rate and all of it is lost.
    fn rest_rates(
        &mut self,
        t: f64,
        y: &[f64; N],
        dy: &[f64; N],
        tol: &dopri::Tolerances<N>,
    ) -> Option<[f64; N]> {
        let (a, b) = self.segment;
        if self.inertia.is_some()
            || !self
                .units
                .iter()
                .all(|u| u.drive.current_in(a, a, b) == u.drive.current_in(b, a, b))
        {
            return None;
        }
        let n = self.units.len();
        for k in 0..n {
            let moving = dy[frac(k)].abs() * (b - t) > tol.atol[frac(k)];
            let delta = 1e-3;
            let mut yp = *y;
            yp[temp(k)] += delta;
            let dp = self.evaluate(t, &yp).ok()?;
            let decay = -(dp[temp(k)] - dy[temp(k)]) / delta;
            if decay.is_nan() || decay <= 0.0 || dy[temp(k)].abs() / decay > 0.1 * tol.atol[temp(k)]
            {
                return None;
            }
            // ξ follows the temperature, whose deviation decays at the rate a: what is left of the
            // transformation is |ξ̇|/a, not |ξ̇| (b − t) (a wire at rest inside its band)
            if moving && dy[frac(k)].abs() / decay > tol.atol[frac(k)] {
                return None;
            }
        }
        // at the steady state every joule that comes in is lost (the deviation's heat stays stored)
        let mut rates = [0.0; N];
        rates[ENERGY_IN] = dy[ENERGY_IN];
        rates[HEAT_LOST] = dy[ENERGY_IN];
        Some(rates)
    }

    fn describe(&self, y: &[f64; N]) -> String {
        let mut s = format!(
            "T = {:.6} °C, ξ = {:.6}",
            y[temp(0)] - crate::model::thermal::ZERO_CELSIUS,
            y[frac(0)]
        );
        if self.has_antagonist() {
            s += &format!(
                "; antagonist T = {:.6} °C, ξ = {:.6}",
                y[temp(1)] - crate::model::thermal::ZERO_CELSIUS,
                y[frac(1)]
            );
        }
        if self.inertia.is_some() {
            s += &format!("; L = {:.6e} m, V = {:.6e} m/s", y[LENGTH], y[VELOCITY]);
        }
        s
    }
}

/// The trace's rows after the first, the duration over the output interval; refused above
/// [`MAX_SAMPLES`] (at `output_interval`).
pub(crate) fn trace_rows(s: &crate::scenario::SimulationSettings) -> Result<usize> {
    let (duration, dt_out) = (s.duration, s.output_interval);
    let rows = (duration / dt_out * (1.0 + 1e-12)).floor();
    if !(rows.is_finite() && rows <= MAX_SAMPLES as f64) {
        return Err(Invalid::message(
            "simulation",
            "output_interval",
            None,
            dt_out,
            format!(
                "the trace would have {rows:.3e} rows (the duration over the output interval); at most {MAX_SAMPLES:.0e}: raise the interval"
            ),
        )
        .into());
    }
    Ok(rows as usize)
}
