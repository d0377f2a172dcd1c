//! Clamped ends (PHYSICS §1.9): a straight wire whose ends are held at a temperature by crimped
//! terminals, with its axial temperature profile solved by the method of lines on the half-length
//! (the centre is a plane of symmetry, insulated). Each node is a segment of the wire under the same
//! tension, with its own temperature, fraction, transformation strain and return-point memory; the
//! wire's length and resistance are the sums of the segments'.
//!
//! Node i's heat balance, memorized coordinate x from the centre (W per segment):
//! m_i c_p dT_i/dt = I_f² R_i − q(T_i) S_i + k A (T_{i+1} − T_i)/Δ_i − k A (T_i − T_{i−1})/Δ_{i−1}
//! + m_i ΔH dξ_i/dt, on a grid graded toward the end (node n, held at the end temperature).
//!
//! The tension is the load's (a dead weight or none), so dσ/dt = 0 and each node's rate coupling
//! dξ/dt ↔ dT/dt is the one-unit case of `sim::rates`, solved exactly.

use super::dopri::{integrate, DenseStep, OdeSystem, Stats, Tolerances};
use super::rates::solve_directed;
use super::run::{Clock, Outcome};
use super::summary::{drive_onsets, has_stroke, Summary};
use super::{trace_rows, Sample};
use crate::error::{Error, Invalid, Result, Setting};
use crate::model::actuator::ActuatorSpec;
use crate::model::constitutive::{Constitutive, StressStrainLaw};
use crate::model::drive::{Drive, Supply};
use crate::model::geometry::Geometry;
use crate::model::load::Load;
use crate::model::material::Material;
use crate::model::phase::{Kinetics, ReturnMemory};
use crate::model::thermal::ZERO_CELSIUS;
use crate::scenario::{Ends, Scenario, SimulationSettings, MAX_AXIAL_NODES};

/// Dimension of the clamped wire's state: (T, ξ, ε_t) per node, then the energy integrals.
const M: usize = 3 * MAX_AXIAL_NODES + 2;
/// Electrical energy in, J.
const E_IN: usize = 3 * MAX_AXIAL_NODES;
/// Heat lost to the surroundings and into the terminals, J.
const Q_LOST: usize = 3 * MAX_AXIAL_NODES + 1;
/// Largest ratio of neighbouring spacings of the graded grid.
const MAX_GROWTH: f64 = 1.3;
/// Rise (K) at which the grid's characteristic length √(k d / 4h) is estimated from the cooling.
const GRID_RISE: f64 = 50.0;

#[inline]
const fn t_(i: usize) -> usize {
    3 * i
}
#[inline]
const fn x_(i: usize) -> usize {
    3 * i + 1
}
#[inline]
const fn e_(i: usize) -> usize {
    3 * i + 2
}

/// The nodes of the half-length in the memorized coordinate, m: node 0 at the centre, node n at the
/// end; spacings Δ_j = x_{j+1} − x_j grow geometrically from the end toward the centre.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Node positions x_0 = 0 … x_n = l_A/2, m.
    pub x: Vec<f64>,
    /// Control length of each node (half of each neighbouring spacing; the centre's and the end's
    /// are half a spacing), m: they sum to l_A/2.
    pub control: Vec<f64>,
}

impl Grid {
    /// n integrated nodes on the half-length `half` (m), the spacing at the end at most `lc`/8 (lc
    /// the characteristic length √(k d / 4h), m) where n uniform spacings would be wider, the others
    /// growing by a constant ratio of at most 1.3 toward the centre.
    pub fn graded(half: f64, n: usize, lc: f64) -> Grid {
        let uniform = half / n as f64;
        let target = 0.125 * lc;
        let sum = |r: f64| {
            if r == 1.0 {
                n as f64
            } else {
                (r.powi(n as i32) - 1.0) / (r - 1.0)
            }
        };
        let ratio = if uniform <= target {
            1.0
        } else if target * sum(MAX_GROWTH) <= half {
            MAX_GROWTH
        } else {
            // target (rⁿ − 1)/(r − 1) = half, increasing in r: bisection
            let (mut lo, mut hi) = (1.0, MAX_GROWTH);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if target * sum(mid) < half {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        let smallest = half / sum(ratio);
        // Δ_j for j = 0 (at the centre) … n − 1 (at the end)
        let spacing: Vec<f64> = (0..n)
            .map(|j| smallest * ratio.powi((n - 1 - j) as i32))
            .collect();
        let mut x = vec![0.0; n + 1];
        for j in 0..n {
            x[j + 1] = x[j] + spacing[j];
        }
        x[n] = half;
        let control = (0..=n)
            .map(|i| {
                let left = if i > 0 { x[i] - x[i - 1] } else { 0.0 };
                let right = if i < n { x[i + 1] - x[i] } else { 0.0 };
                0.5 * (left + right)
            })
            .collect();
        Grid { x, control }
    }
}

/// The characteristic length √(k d / 4h) of a wire of diameter d with the scenario's cooling, h
/// the surface loss per kelvin (convection and radiation) at a rise of 50 K, m [PHYSICS §1.9].
pub fn characteristic_length(sc: &Scenario) -> f64 {
    let d = sc.actuator.geometry.fiber_diameter();
    let amb = sc.environment.ambient;
    let h = sc
        .environment
        .cooling
        .heat_flux(amb + GRID_RISE, amb, d, sc.material.emissivity)
        / GRID_RISE;
    (sc.material.thermal_conductivity * d / (4.0 * h)).sqrt()
}

/// A clamped wire with its models built.
#[derive(Debug, Clone)]
struct Axial {
    material: Material,
    law: Constitutive,
    kinetics: Kinetics,
    spec: ActuatorSpec,
    drive: Drive,
    supply: Supply,
    sc: Scenario,
    /// Integrated nodes of the half-length.
    n: usize,
    /// Each node's share of the fibre's memorized length (the end's included; they sum to 1).
    share: Vec<f64>,
    /// 2 k A / Δ_j between nodes j and j + 1 (in both halves) over the whole fibre's m c_p, 1/s.
    conduction: Vec<f64>,
    /// The end temperature, K.
    end_temperature: f64,
    /// The end segment's fraction and transformation strain (held: its temperature and stress are).
    end_state: (f64, f64),
    /// The tension's fibre stress, Pa.
    stress: f64,
    /// Fibres (wires) carrying the current in parallel paths.
    fibers: f64,
    /// m c_p of one whole fibre, J/K.
    mcp: f64,
    transformation: bool,
    memory: Vec<ReturnMemory>,
    /// Drive segment [start, end] being integrated.
    segment: (f64, f64),
}

/// A node's temperature, fraction and transformation strain.
#[derive(Debug, Clone, Copy)]
struct Node {
    temp: f64,
    xi: f64,
    eps_t: f64,
}

impl Axial {
    fn new(sc: &Scenario) -> Result<Self> {
        let Ends::Clamped { temperature, nodes } = sc.simulation.ends else {
            return Err(Error::Input(
                "internal: the axial model needs clamped ends".into(),
            ));
        };
        let Geometry::Wire(w) = &sc.actuator.geometry else {
            return Err(Invalid::message(
                "actuator",
                "ends",
                None,
                f64::NAN,
                "\"clamped\" applies to straight wires",
            )
            .into());
        };
        let material = sc.material.clone();
        let law = Constitutive::with_sublayers(&material, sc.simulation.sublayers)
            .with_detwinning_width(sc.simulation.detwinning_width);
        let kinetics = Kinetics::new(sc.simulation.kinetics, &material);
        let spec = sc.actuator.clone();
        let la = w.memorized_length;
        let grid = Grid::graded(0.5 * la, nodes, characteristic_length(sc));
        let share: Vec<f64> = grid.control.iter().map(|c| 2.0 * c / la).collect();
        let mcp = spec.fiber_segment_mass(&material) * material.specific_heat;
        // k A / Δ_j, twice (both halves), over the whole fibre's m c_p = ρ c_p A l_A
        let conduction = (0..nodes)
            .map(|j| {
                2.0 * material.thermal_conductivity
                    / (material.density * material.specific_heat * la * (grid.x[j + 1] - grid.x[j]))
            })
            .collect();
        let force_factor = sc.actuator.geometry.kinematics(w.rest_length).force_factor;
        let stress =
            match sc.load {
                Load::None => 0.0,
                Load::Force { force } => force / force_factor,
                _ => return Err(Invalid::message(
                    "actuator",
                    "ends",
                    None,
                    f64::NAN,
                    "\"clamped\" needs a constant tension (a load of kind \"none\" or \"force\")",
                )
                .into()),
            };
        Ok(Axial {
            kinetics,
            law,
            spec,
            drive: sc.drive.clone(),
            supply: sc.supply,
            n: nodes,
            share,
            conduction,
            end_temperature: temperature.unwrap_or(sc.environment.ambient),
            end_state: (1.0, 0.0),
            stress,
            fibers: sc.actuator.geometry.fiber_count() as f64,
            mcp,
            transformation: sc.simulation.sublayers.carries_transformation_strain(),
            memory: Vec::new(),
            segment: (0.0, f64::INFINITY),
            material,
            sc: sc.clone(),
        })
    }

    /// Node i of y (node n: the end segment, held).
    #[inline]
    fn node(&self, y: &[f64; M], i: usize) -> Node {
        if i == self.n {
            let (xi, eps_t) = self.end_state;
            Node {
                temp: self.end_temperature,
                xi,
                eps_t,
            }
        } else {
            Node {
                temp: y[t_(i)],
                xi: y[x_(i)].clamp(0.0, 1.0),
                eps_t: y[e_(i)],
            }
        }
    }

    /// The fraction on the major cooling branch at temperature T under the tension, and the
    /// transformation strain formed with it [PHYSICS §2, §3.6].
    fn cold_state(&self, temp: f64) -> (f64, f64) {
        let xi = self
            .kinetics
            .cooling_branch(self.material.effective_temperatures(temp, self.stress).1);
        let eps_t = if self.transformation {
            self.law.formed_strain(self.stress, xi)
        } else {
            0.0
        };
        (xi, eps_t)
    }

    fn initial_state(&mut self) -> [f64; M] {
        let amb = self.sc.environment.ambient;
        self.end_state = self.cold_state(self.end_temperature);
        let (xi, eps_t) = self.cold_state(amb);
        let mut y = [0.0; M];
        for i in 0..self.n {
            y[t_(i)] = amb;
            y[x_(i)] = xi;
            y[e_(i)] = eps_t;
        }
        let (u_a, u_m) = self.material.effective_temperatures(amb, self.stress);
        self.memory = (0..self.n)
            .map(|_| ReturnMemory::new(&self.kinetics, u_a, u_m, xi))
            .collect();
        y
    }

    /// A node's fibre strain under the tension, –.
    #[inline]
    fn strain(&self, nd: Node) -> f64 {
        self.law.strain_with(self.stress, nd.xi, nd.eps_t)
    }

    /// A whole fibre's resistance at a node's state, Ω (the segment's is its share of it) [PHYSICS §1].
    #[inline]
    fn fiber_r(&self, nd: Node, strain: f64) -> f64 {
        let d = if self.transformation {
            self.law.orientation_share(self.stress, nd.xi, nd.eps_t)
        } else {
            0.0
        };
        self.spec
            .fiber_resistance_oriented(&self.material, nd.xi, nd.temp, strain, d)
    }

    /// Terminal current at t with the terminal resistance r, A.
    fn terminal_current(&self, t: f64, r: f64) -> f64 {
        let (a, b) = self.segment;
        self.supply.current(self.drive.current_in(t, a, b), r)
    }

    /// Effective temperatures (u_A, u_M) of a node and their gradients in T [PHYSICS §2, §2.1].
    #[inline]
    fn effective(&self, temp: f64) -> (f64, f64, f64, f64) {
        let m = &self.material;
        if m.rigid_bands() {
            let s = self.stress - m.reference_stress;
            (
                temp - s / m.stress_slope_austenite,
                temp - s / m.stress_slope_martensite,
                1.0,
                1.0,
            )
        } else {
            let [a, mm] = m.effective_gradients(temp, self.stress);
            (a.0, mm.0, a.1, mm.1)
        }
    }

    /// The resistances of every segment (whole-fibre values at each node's state) and the strains.
    fn segments(&self, y: &[f64; M]) -> ([f64; MAX_AXIAL_NODES + 1], [f64; MAX_AXIAL_NODES + 1]) {
        let mut r = [0.0; MAX_AXIAL_NODES + 1];
        let mut eps = [0.0; MAX_AXIAL_NODES + 1];
        for i in 0..=self.n {
            let nd = self.node(y, i);
            eps[i] = self.strain(nd);
            r[i] = self.fiber_r(nd, eps[i]);
        }
        (r, eps)
    }

    fn evaluate(&self, t: f64, y: &[f64; M]) -> [f64; M] {
        let n = self.n;
        let (r, eps) = self.segments(y);
        let fiber_r: f64 = (0..=n).map(|i| self.share[i] * r[i]).sum();
        let i_f = self.terminal_current(t, self.spec.terminal_resistance(fiber_r))
            / self.spec.paths as f64;
        let i2 = i_f * i_f;
        let env = &self.sc.environment;
        let d = self.spec.geometry.fiber_diameter();
        let latent = self.material.latent_heat / self.material.specific_heat;
        let mut dy = [0.0; M];
        let mut joule = 0.0;
        let mut lost = 0.0;
        for i in 0..n {
            let nd = self.node(y, i);
            let w = self.share[i];
            // dT/dt = (I_f² R − q S)/(m c_p) of the segment, the whole fibre's values at its state
            let q = env
                .cooling
                .heat_flux(nd.temp, env.ambient, d, self.material.emissivity)
                * self.spec.fiber_surface(eps[i]);
            let mut a0 = (i2 * r[i] - q) / self.mcp;
            // k A ∂²T/∂x²: the fluxes to the neighbours, over the segment's m c_p
            let right = self.node(y, i + 1).temp;
            a0 += self.conduction[i] * (right - nd.temp) / w;
            if i > 0 {
                a0 += self.conduction[i - 1] * (y[t_(i - 1)] - nd.temp) / w;
            }
            let (u_a, u_m, ta, tm) = self.effective(nd.temp);
            let rates = self.kinetics.rates_with(u_a, u_m, nd.xi, &self.memory[i]);
            let (ka, km) = (ta * latent, tm * latent);
            let p = rates.heating.max(-0.5 / ka.abs().max(1e-300));
            let qk = rates.cooling.max(-0.5 / km.abs().max(1e-300));
            let dxi = solve_directed(
                1,
                [ta * a0, 0.0],
                [tm * a0, 0.0],
                [p, 0.0],
                [qk, 0.0],
                [[[ka, 0.0], [0.0, 0.0]]; 2],
                [[[km, 0.0], [0.0, 0.0]]; 2],
            )[0];
            dy[t_(i)] = a0 + latent * dxi;
            dy[x_(i)] = dxi;
            if self.transformation {
                // ε̇_t = H ξ̇₊ + (τ/ξ) ξ̇₋ (the tension is constant) [PHYSICS §3.6]
                let sr = self.law.strain_rates(self.stress, nd.xi, nd.eps_t);
                dy[e_(i)] = sr.forming * dxi.max(0.0) + sr.reverting * dxi.min(0.0);
            }
            joule += w * i2 * r[i];
            lost += w * q;
        }
        // the end segment: its Joule heat and what the last node conducts into it go to the terminal
        let end = self.conduction[n - 1] * self.mcp * (y[t_(n - 1)] - self.end_temperature);
        joule += self.share[n] * i2 * r[n];
        lost += self.share[n] * i2 * r[n] + end;
        dy[E_IN] = self.fibers * joule;
        dy[Q_LOST] = self.fibers * lost;
        dy
    }

    /// The trace row at (t, y): length-mean temperature and fraction, the hottest node, the
    /// segments' summed length and resistance.
    fn sample(&self, t: f64, y: &[f64; M], l0: f64) -> Sample {
        let (r, eps) = self.segments(y);
        let la = self.spec.geometry.memorized_fiber_length();
        let (mut fiber_r, mut temp, mut xi, mut strain) = (0.0, 0.0, 0.0, 0.0);
        let mut hottest = f64::NEG_INFINITY;
        for i in 0..=self.n {
            let nd = self.node(y, i);
            let w = self.share[i];
            fiber_r += w * r[i];
            temp += w * nd.temp;
            xi += w * nd.xi;
            strain += w * eps[i];
            hottest = hottest.max(nd.temp);
        }
        let resistance = self.spec.terminal_resistance(fiber_r);
        let current = self.terminal_current(t, resistance);
        let voltage = current * resistance;
        let length = la * (1.0 + strain);
        let force = match self.sc.load {
            Load::None => 0.0,
            _ => self.stress * self.spec.geometry.kinematics(length).force_factor,
        };
        Sample {
            time: t,
            current,
            voltage,
            power: current * voltage,
            temperature: temp,
            temperature_max: hottest,
            martensite_fraction: xi,
            stress: self.stress,
            strain,
            force,
            length,
            stroke: l0 - length,
            resistance,
            energy_in: y[E_IN],
            heat_lost: y[Q_LOST],
            antagonist: None,
        }
    }

    /// The integrator's tolerances: `atol_temperature` on the node temperatures, a hundredth of it
    /// on the fractions (ε_t's own, `strain_atol`, on the transformation strain), that fraction of
    /// the heat capacity `energy_scale` (J/K) on the energy integrals; the rest frozen.
    fn tolerances(&self, s: &SimulationSettings, energy_scale: f64) -> Tolerances<M> {
        let at = s.atol_temperature;
        let ax = at / 100.0;
        let mut atol = [f64::INFINITY; M];
        let mut integral = [false; M];
        for i in 0..self.n {
            atol[t_(i)] = at;
            atol[x_(i)] = ax;
            if self.transformation {
                atol[e_(i)] = super::run::strain_atol(s);
            }
        }
        for i in [E_IN, Q_LOST] {
            atol[i] = energy_scale * ax;
            integral[i] = true;
        }
        Tolerances {
            rtol: s.rtol,
            atol,
            max_step: s.max_step,
            fixed_step: None,
            max_steps: s.max_steps,
            integral,
        }
    }

    /// Energy stored in the nodes since `y0`, Σ m_i c_p ΔT_i − Σ m_i ΔH Δξ_i, J: with the heat
    /// lost, what E_in should equal [PHYSICS §1].
    fn stored_energy(&self, y: &[f64; M], y0: &[f64; M]) -> f64 {
        let mut stored = 0.0;
        for i in 0..self.n {
            let m = self.fibers * self.share[i] * self.mcp / self.material.specific_heat;
            stored += m * self.material.specific_heat * (y[t_(i)] - y0[t_(i)])
                - m * self.material.latent_heat * (y[x_(i)] - y0[x_(i)]);
        }
        stored
    }

    /// `peak` raised to the hottest node's temperature on eight points of the step, K; stopped
    /// at the first point above `max_temperature`.
    #[inline]
    fn step_peak(&self, step: &DenseStep<M>, peak: f64, max_temperature: f64) -> Result<f64> {
        let mut peak = peak;
        for j in 1..=8 {
            let tj = step.t0 + step.h * j as f64 / 8.0;
            let yj = step.eval(tj);
            let hot = self.hottest(&yj);
            peak = peak.max(hot);
            if hot > max_temperature {
                return Err(too_hot(hot, tj, max_temperature));
            }
        }
        Ok(peak)
    }

    /// The hottest node's temperature, K.
    fn hottest(&self, y: &[f64; M]) -> f64 {
        (0..self.n)
            .map(|i| y[t_(i)])
            .fold(self.end_temperature, f64::max)
    }
}

impl OdeSystem<M> for Axial {
    fn rhs(&mut self, t: f64, y: &[f64; M]) -> Result<[f64; M]> {
        Ok(self.evaluate(t, y))
    }

    /// Feeds each node's accepted state to its return-point memory (PHYSICS §2).
    fn accepted(&mut self, _t: f64, y: &[f64; M], _dy: &[f64; M]) -> bool {
        let mut changed = false;
        for i in 0..self.n {
            let (u_a, u_m, _, _) = self.effective(y[t_(i)]);
            let xi = y[x_(i)].clamp(0.0, 1.0);
            changed |= self.memory[i].observe(&self.kinetics, u_a, u_m, xi);
        }
        changed
    }

    /// Finite, every node above 0 K and its fraction within [−0.5, 1.5] (as the lumped wire's).
    fn admissible(&self, y: &[f64; M]) -> bool {
        y.iter().all(|v| v.is_finite())
            && (0..self.n).all(|i| y[t_(i)] > 0.0 && (-0.5..=1.5).contains(&y[x_(i)]))
    }

    fn describe(&self, y: &[f64; M]) -> String {
        format!(
            "hottest T = {:.6} °C, centre ξ = {:.6}",
            self.hottest(y) - ZERO_CELSIUS,
            y[x_(0)]
        )
    }
}

/// The first time at or after `after` at which the values cross `level` (upward when `rising`),
/// linear between the points, s.
fn crossing(points: &[(f64, f64)], after: f64, level: f64, rising: bool) -> Option<f64> {
    let past = |v: f64| if rising { v >= level } else { v <= level };
    let mut prev: Option<(f64, f64)> = None;
    for &(t, v) in points.iter().filter(|p| p.0 >= after) {
        if past(v) {
            return Some(match prev {
                Some((t0, v0)) if v != v0 => t0 + (t - t0) * (level - v0) / (v - v0),
                _ => t,
            });
        }
        prev = Some((t, v));
    }
    None
}

/// The ends of the integration segments: the drive's breakpoints inside (0, duration), then the
/// duration, sorted and without repeats (the integrator never steps across a waveform edge).
fn segment_ends(drive: &Drive, duration: f64) -> Vec<f64> {
    let mut bps: Vec<f64> = drive.breakpoints(duration);
    bps.retain(|&b| b > 0.0 && b < duration);
    bps.push(duration);
    bps.sort_by(f64::total_cmp);
    bps.dedup();
    bps
}

/// The rise time (from the drive's first rise, [`drive_onsets`], to 90 % of the largest stroke)
/// and fall time (from its last fall to 10 %), s, linear between the stroke points; none without
/// a stroke to time.
fn rise_fall(
    sc: &Scenario,
    points: &[(f64, f64)],
    max_stroke: f64,
    duration: f64,
) -> (Option<f64>, Option<f64>) {
    let (rise_on, fall_on) = drive_onsets(sc, duration);
    let timed = max_stroke > 0.0 && has_stroke(sc, max_stroke);
    let rise = rise_on
        .filter(|_| timed)
        .and_then(|t0| crossing(points, t0, 0.9 * max_stroke, true).map(|t| t - t0));
    let fall = fall_on
        .filter(|_| timed)
        .and_then(|t0| crossing(points, t0, 0.1 * max_stroke, false).map(|t| t - t0));
    (rise, fall)
}

/// The stop when the hottest node passes the temperature limit (K) at time `t` (s).
fn too_hot(hot: f64, t: f64, max_temperature: f64) -> Error {
    let limit = Setting::MAX_TEMPERATURE;
    Error::Stopped {
        limit,
        message: format!(
            "the clamped wire's hottest point reaches {:.0} °C by t = {t:.6} s, the limit {limit} = {:.0} °C; lower the current or raise the limit",
            hot - ZERO_CELSIUS,
            max_temperature - ZERO_CELSIUS
        ),
    }
}

/// Simulates a clamped wire from t = 0 to the duration: the trace and its summary (peaks on eight
/// points of every step, the hottest node's; rise and fall times interpolated between each step's
/// midpoint and end and the written rows).
pub fn simulate(sc: &Scenario) -> Result<Outcome> {
    let started = Clock::now();
    sc.validate()?;
    let mut sys = Axial::new(sc)?;
    let y0 = sys.initial_state();
    let s = &sc.simulation;
    let (duration, dt_out) = (s.duration, s.output_interval);
    let n_rows = trace_rows(s)?;
    let at = s.atol_temperature;
    let energy_scale = sys.fibers * sys.mcp;
    let tol = sys.tolerances(s, energy_scale);
    let l0 = sys.sample(0.0, &y0, 0.0).length;
    let max_temperature = s.max_temperature;
    let bps = segment_ends(&sys.drive, duration);
    let mut stats = Stats::default();
    let mut samples: Vec<Sample> = Vec::with_capacity(n_rows + 2);
    sys.segment = (0.0, bps[0]);
    let first = sys.sample(0.0, &y0, l0);
    let mut points = vec![(0.0, first.stroke)];
    let mut peak_t = first.temperature_max;
    let (mut min_xi, mut max_stroke, mut peak_force) =
        (first.martensite_fraction, first.stroke, first.force);
    let mut energy = 0.0;
    samples.push(first);
    let mut next = 1usize;
    let out_time = |k: usize| (k as f64 * dt_out).min(duration);
    let (mut t, mut y) = (0.0, y0);
    for &b in &bps {
        sys.segment = (t, b);
        let mut p_prev = sys.sample(t, &y, l0).power;
        let (y_end, _) = integrate(
            &mut sys,
            t,
            y,
            b,
            0.0,
            &tol,
            &mut stats,
            |sys, step: &DenseStep<M>| {
                peak_t = sys.step_peak(step, peak_t, max_temperature)?;
                let (tm, t1) = (step.t0 + 0.5 * step.h, step.t1());
                let mut take = |s: &Sample, points: &mut Vec<(f64, f64)>| {
                    min_xi = min_xi.min(s.martensite_fraction);
                    max_stroke = max_stroke.max(s.stroke);
                    peak_force = peak_force.max(s.force);
                    points.push((s.time, s.stroke));
                };
                let mut write_until =
                    |until: f64, points: &mut Vec<(f64, f64)>, samples: &mut Vec<Sample>| {
                        while next <= n_rows && out_time(next) <= until * (1.0 + 1e-14) {
                            let tk = out_time(next);
                            if tk < step.t0 {
                                break;
                            }
                            let s = sys.sample(tk, &step.eval(tk), l0);
                            take(&s, points);
                            samples.push(s);
                            next += 1;
                        }
                    };
                write_until(tm * (1.0 - 1e-15), &mut points, &mut samples);
                let sm = sys.sample(tm, &step.eval(tm), l0);
                write_until(t1, &mut points, &mut samples);
                let s1 = sys.sample(t1, &step.y1, l0);
                energy += step.h / 6.0 * (p_prev + 4.0 * sm.power + s1.power);
                p_prev = s1.power;
                // the midpoint after the rows before it, the end after the rest: time order
                let at_mid = points.partition_point(|p| p.0 <= tm);
                points.insert(at_mid, (tm, sm.stroke));
                min_xi = min_xi.min(sm.martensite_fraction.min(s1.martensite_fraction));
                max_stroke = max_stroke.max(sm.stroke.max(s1.stroke));
                peak_force = peak_force.max(sm.force.max(s1.force));
                points.push((t1, s1.stroke));
                Ok(())
            },
        )?;
        t = b;
        y = y_end;
    }
    if samples.last().is_some_and(|s| s.time < t * (1.0 - 1e-12)) {
        samples.push(sys.sample(t, &y, l0));
    }
    let peak_stress = sys.stress;
    let (rise, fall) = rise_fall(sc, &points, max_stroke, duration);
    let stored = sys.stored_energy(&y, &y0);
    let e_in = y[E_IN];
    let scale = e_in.max(energy_scale * at);
    Ok(Outcome {
        samples,
        summary: Summary {
            peak_temperature_C: peak_t - ZERO_CELSIUS,
            max_stroke_m: max_stroke,
            rise_time_s: rise,
            fall_time_s: fall,
            peak_force_N: peak_force,
            peak_stress_Pa: peak_stress,
            min_martensite_fraction: min_xi,
            energy_J: e_in,
            heat_lost_J: y[Q_LOST],
            energy_balance_error: if scale > 0.0 {
                (e_in - stored - y[Q_LOST]).abs() / scale
            } else {
                0.0
            },
            electrical_energy_J: energy,
            electrical_energy_error: if e_in > 0.0 {
                (energy - e_in).abs() / e_in
            } else {
                0.0
            },
            steps: stats.steps,
            rejected_steps: stats.rejected,
            rhs_evaluations: stats.evaluations,
            wall_time_s: started.elapsed(),
        },
        stats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_graded_grid_spans_the_half_length_and_refines_toward_the_end() {
        // long wire: spacings grow from ≤ lc/8 at the end by ≤ 1.3; short: uniform
        let g = Grid::graded(0.1, 24, 1.7e-3);
        assert_eq!(g.x.len(), 25);
        assert!((g.x[24] - 0.1).abs() < 1e-15);
        assert!((g.control.iter().sum::<f64>() - 0.1).abs() < 1e-12);
        let end = g.x[24] - g.x[23];
        assert!(end <= 0.125 * 1.7e-3 * (1.0 + 1e-9), "{end}");
        for j in 1..24 {
            let r = (g.x[j] - g.x[j - 1]) / (g.x[j + 1] - g.x[j]);
            assert!((1.0..=1.3 + 1e-12).contains(&r), "{r}");
        }
        let u = Grid::graded(0.004, 24, 1.7e-2);
        assert!((u.x[1] - 0.004 / 24.0).abs() < 1e-15);
    }
}
