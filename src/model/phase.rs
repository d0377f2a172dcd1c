//! Phase kinetics: martensite fraction ξ against the stress-shifted effective temperatures
//! u_A = T − σ/C_A and u_M = T − σ/C_M (kelvin). Rate forms dξ/dt = −p·max(du_A/dt, 0) − q·min(du_M/dt, 0)
//! [PHYSICS §2], with a return-point memory of the reversal points ([`ReturnMemory`]).
//!
//! Every branch is a chord of a major branch towards a target point (u_t, ξ_t):
//! heating ξ = ξ_t + λ (F_A(u_A) − F_A(u_t)), cooling ξ = ξ_t + μ (F_M(u_M) − F_M(u_t)), so
//! p = λ (−dF_A/du) and q = μ (−dF_M/du). The target of heating is the last heating→cooling reversal
//! not yet re-passed, else full austenite (u = +∞, ξ = 0); the target of cooling is the last
//! cooling→heating reversal, else full martensite (u = −∞, ξ = 1). With the end targets the chords
//! are Madill's scaled branches (λ = ξ/F_A(u), μ = (1 − ξ)/(1 − F_M(u))), i.e. the memoryless law;
//! with a reversal as target a re-heat returns exactly to the state it left at that reversal and then
//! continues on the branch that the reversal interrupted (Madelung's wiping-out rule, as in Ikuta's and
//! Madill's minor-loop models). So a ripple of u transforms only past the previous extreme: the
//! integrated ξ does not depend on the ripple frequency (issue 7).

use crate::model::material::Material;

/// Ikuta's default steepness κ: the 4.3 % / 95.7 % points fall on the start/finish temperatures.
pub const IKUTA_KAPPA: f64 = 6.2;

/// Smallest retreat of u from its running extreme that is remembered as a reversal, K: a smaller
/// wiggle (integration noise at a steady state) changes ξ by at most p·1 µK ≈ 1e-7 and is not stored.
pub const REVERSAL_THRESHOLD: f64 = 1e-6;

/// Most reversal points remembered per unit; beyond it the oldest pair is forgotten (its loop then
/// closes on the end states instead, as in the memoryless law).
pub const MEMORY_DEPTH: usize = 32;

/// Smallest major-branch difference |F(u) − F(u_t)| a chord is drawn over: across a flatter interval
/// (Tanaka's branches are exactly flat outside [A_s, ∞) and (−∞, M_s]) the chord transforms nothing.
const CHORD_MIN: f64 = 1e-14;

/// Which kinetic law relates ξ to the effective temperatures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KineticsKind {
    /// Ikuta's logistic law with steepness κ (default 6.2) [Ikuta, Tsukamoto & Hirose 1991].
    Ikuta { kappa: f64 },
    /// Tanaka's exponential law with 1 % / 99 % at the start/finish temperatures [Tanaka 1986].
    Tanaka,
}

/// Transformation temperatures and law, precomputed for the hot loop (K, 1/K).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinetics {
    kind: KineticsKind,
    a_s: f64,
    a_f: f64,
    m_s: f64,
    m_f: f64,
    /// Logistic steepness k_A = κ/(A_f − A_s) or Tanaka a_A = ln(0.01)/(A_s − A_f), 1/K.
    k_a: f64,
    /// Logistic steepness k_M = κ/(M_s − M_f) or Tanaka a_M = ln(0.01)/(M_s − M_f) (negative), 1/K.
    k_m: f64,
    mid_a: f64,
    mid_m: f64,
}

/// Sensitivities of the rate form at one state: dξ/dt = −p·max(u̇_A, 0) − q·min(u̇_M, 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// −∂ξ/∂u_A on the heating branch through the current state, 1/K (≥ 0).
    pub heating: f64,
    /// −∂ξ/∂u_M on the cooling branch through the current state, 1/K (≥ 0).
    pub cooling: f64,
}

impl Kinetics {
    /// Precomputes the law for a material's zero-stress transformation temperatures.
    pub fn new(kind: KineticsKind, m: &Material) -> Self {
        let (k_a, k_m) = match kind {
            KineticsKind::Ikuta { kappa } => (
                kappa / (m.austenite_finish - m.austenite_start),
                kappa / (m.martensite_start - m.martensite_finish),
            ),
            KineticsKind::Tanaka => (
                0.01f64.ln() / (m.austenite_start - m.austenite_finish),
                0.01f64.ln() / (m.martensite_start - m.martensite_finish),
            ),
        };
        Kinetics {
            kind,
            a_s: m.austenite_start,
            a_f: m.austenite_finish,
            m_s: m.martensite_start,
            m_f: m.martensite_finish,
            k_a,
            k_m,
            mid_a: 0.5 * (m.austenite_start + m.austenite_finish),
            mid_m: 0.5 * (m.martensite_start + m.martensite_finish),
        }
    }

    /// The law in use.
    pub fn kind(&self) -> KineticsKind {
        self.kind
    }

    /// Major heating branch ξ = F_A(u_A).
    /// Ikuta: F_A = 1/(1 + exp[k_A (u − (A_s + A_f)/2)]); Tanaka: exp[a_A (A_s − u)] for u > A_s, else 1.
    pub fn heating_branch(&self, u: f64) -> f64 {
        match self.kind {
            KineticsKind::Ikuta { .. } => logistic(self.k_a * (u - self.mid_a)),
            KineticsKind::Tanaka => {
                if u <= self.a_s {
                    1.0
                } else {
                    (self.k_a * (self.a_s - u)).exp()
                }
            }
        }
    }

    /// Major cooling branch ξ = F_M(u_M).
    /// Ikuta: F_M = 1/(1 + exp[k_M (u − (M_s + M_f)/2)]); Tanaka: 1 − exp[a_M (M_s − u)] for u < M_s, else 0.
    pub fn cooling_branch(&self, u: f64) -> f64 {
        match self.kind {
            KineticsKind::Ikuta { .. } => logistic(self.k_m * (u - self.mid_m)),
            KineticsKind::Tanaka => {
                if u >= self.m_s {
                    0.0
                } else {
                    1.0 - (self.k_m * (self.m_s - u)).exp()
                }
            }
        }
    }

    /// Major heating branch and its complement (F_A(u), 1 − F_A(u)), each to full relative precision.
    fn heating_pair(&self, u: f64) -> (f64, f64) {
        match self.kind {
            KineticsKind::Ikuta { .. } => {
                let x = self.k_a * (u - self.mid_a);
                (logistic(x), logistic(-x))
            }
            KineticsKind::Tanaka => {
                if u <= self.a_s {
                    (1.0, 0.0)
                } else {
                    let x = self.k_a * (self.a_s - u);
                    (x.exp(), -x.exp_m1())
                }
            }
        }
    }

    /// Major cooling branch and its complement (F_M(u), 1 − F_M(u)), each to full relative precision.
    fn cooling_pair(&self, u: f64) -> (f64, f64) {
        match self.kind {
            KineticsKind::Ikuta { .. } => {
                let x = self.k_m * (u - self.mid_m);
                (logistic(x), logistic(-x))
            }
            KineticsKind::Tanaka => {
                if u >= self.m_s {
                    (0.0, 1.0)
                } else {
                    let x = self.k_m * (self.m_s - u);
                    (-x.exp_m1(), x.exp())
                }
            }
        }
    }

    /// Slope of the major heating branch, −dF_A/du (1/K, ≥ 0): Ikuta k_A F_A (1 − F_A); Tanaka a_A F_A [u > A_s].
    fn heating_slope(&self, u: f64) -> f64 {
        let (f, g) = self.heating_pair(u);
        match self.kind {
            KineticsKind::Ikuta { .. } => self.k_a * f * g,
            KineticsKind::Tanaka => {
                if u > self.a_s {
                    self.k_a * f
                } else {
                    0.0
                }
            }
        }
    }

    /// Slope of the major cooling branch, −dF_M/du (1/K, ≥ 0): Ikuta k_M F_M (1 − F_M); Tanaka −a_M (1 − F_M) [u < M_s].
    fn cooling_slope(&self, u: f64) -> f64 {
        let (f, g) = self.cooling_pair(u);
        match self.kind {
            KineticsKind::Ikuta { .. } => self.k_m * f * g,
            KineticsKind::Tanaka => {
                if u < self.m_s {
                    -self.k_m * g
                } else {
                    0.0
                }
            }
        }
    }

    /// Heating chord coefficient from a state (pair (F_A, 1 − F_A) at u, ξ) to a target:
    /// λ = (ξ − ξ_t)/(F_A(u) − F_A(u_t)) (≥ 0; 0 if ξ is at the target already or the branch is flat).
    fn heating_coefficient(&self, at: (f64, f64), xi: f64, t: Target) -> f64 {
        let num = xi - t.xi;
        let den = difference(at, t.pair);
        if num > 0.0 && den > CHORD_MIN {
            num / den
        } else {
            0.0
        }
    }

    /// Cooling chord coefficient from a state (pair (F_M, 1 − F_M) at u, ξ) to a target:
    /// μ = (ξ_t − ξ)/(F_M(u_t) − F_M(u)) (≥ 0; 0 if ξ is at the target already or the branch is flat).
    fn cooling_coefficient(&self, at: (f64, f64), xi: f64, t: Target) -> f64 {
        let num = t.xi - xi;
        let den = difference(t.pair, at);
        if num > 0.0 && den > CHORD_MIN {
            num / den
        } else {
            0.0
        }
    }

    /// A heating→cooling reversal as the target of a heating chord.
    fn heating_target(&self, r: &Reversal) -> Target {
        Target {
            pair: self.heating_pair(r.u_a),
            xi: r.xi,
        }
    }

    /// A cooling→heating reversal as the target of a cooling chord.
    fn cooling_target(&self, r: &Reversal) -> Target {
        Target {
            pair: self.cooling_pair(r.u_m),
            xi: r.xi,
        }
    }

    /// Heating chord from an integrated state to a target, λ = (ξ − ξ_t)/(F_A(u) − F_A(u_t)), of either
    /// sign (a negative λ returns an integration error); 0 where the branch is flat between them.
    fn heating_steer(&self, at: (f64, f64), xi: f64, t: Target) -> f64 {
        let den = difference(at, t.pair);
        if den > CHORD_MIN {
            (xi - t.xi) / den
        } else {
            0.0
        }
    }

    /// Cooling chord from an integrated state to a target, μ = (ξ_t − ξ)/(F_M(u_t) − F_M(u)), of either sign.
    fn cooling_steer(&self, at: (f64, f64), xi: f64, t: Target) -> f64 {
        let den = difference(t.pair, at);
        if den > CHORD_MIN {
            (t.xi - xi) / den
        } else {
            0.0
        }
    }

    /// Heating minor branch anchored at a reversal (u_r, ξ_r): ξ = ξ_r F_A(u)/F_A(u_r) [PHYSICS §2, Madill].
    pub fn heating_from(&self, u_r: f64, xi_r: f64, u: f64) -> f64 {
        xi_r * self.heating_branch(u) / self.heating_branch(u_r)
    }

    /// Cooling minor branch anchored at (u_r, ξ_r): ξ = 1 − (1 − ξ_r)(1 − F_M(u))/(1 − F_M(u_r)) [PHYSICS §2].
    pub fn cooling_from(&self, u_r: f64, xi_r: f64, u: f64) -> f64 {
        1.0 - (1.0 - xi_r) * (1.0 - self.cooling_branch(u)) / (1.0 - self.cooling_branch(u_r))
    }

    /// Rate-form sensitivities at (u_A, u_M, ξ) [PHYSICS §2, derived]:
    /// Ikuta p = k_A (1 − F_A(u_A)) ξ, q = k_M F_M(u_M) (1 − ξ); Tanaka p = a_A ξ [u_A > A_s], q = −a_M (1 − ξ) [u_M < M_s].
    #[inline]
    pub fn rates(&self, u_a: f64, u_m: f64, xi: f64) -> Rates {
        let xi = xi.clamp(0.0, 1.0);
        match self.kind {
            KineticsKind::Ikuta { .. } => Rates {
                heating: self.k_a * (1.0 - logistic(self.k_a * (u_a - self.mid_a))) * xi,
                cooling: self.k_m * logistic(self.k_m * (u_m - self.mid_m)) * (1.0 - xi),
            },
            KineticsKind::Tanaka => Rates {
                heating: if u_a > self.a_s { self.k_a * xi } else { 0.0 },
                cooling: if u_m < self.m_s {
                    -self.k_m * (1.0 - xi)
                } else {
                    0.0
                },
            },
        }
    }

    /// Rate-form sensitivities with return-point memory [module doc]: p = λ (−dF_A/du_A) and
    /// q = μ (−dF_M/du_M) with each direction's chord coefficient (towards its last reversal, and past
    /// it the branch that reversal interrupted); equal to [`Kinetics::rates`] where a direction has no
    /// reversal to return to.
    pub fn rates_with(&self, u_a: f64, u_m: f64, xi: f64, memory: &ReturnMemory) -> Rates {
        let xi = xi.clamp(0.0, 1.0);
        let free = self.rates(u_a, u_m, xi);
        let pick = |plan: &Plan, passed: &dyn Fn(f64) -> bool| match plan.first {
            None => None,
            Some((u1, before, after)) => {
                if passed(u1) {
                    after
                } else {
                    Some(before)
                }
            }
        };
        let lambda = pick(&memory.plan[0], &|u1| u_a >= u1);
        let mu = pick(&memory.plan[1], &|u1| u_m <= u1);
        // the end states bound ξ: no heating at ξ = 0, no cooling at ξ = 1
        Rates {
            heating: match lambda {
                Some(l) if xi > 0.0 => l * self.heating_slope(u_a),
                Some(_) => 0.0,
                None => free.heating,
            },
            cooling: match mu {
                Some(m) if xi < 1.0 => m * self.cooling_slope(u_m),
                Some(_) => 0.0,
                None => free.cooling,
            },
        }
    }

    /// Zero-stress finish temperatures (A_f, M_f), K.
    pub fn finish_temperatures(&self) -> (f64, f64) {
        (self.a_f, self.m_f)
    }
}

/// F(u) − F(v) from the pairs (F, 1 − F), subtracting whichever pair is small to keep the digits.
fn difference(u: (f64, f64), v: (f64, f64)) -> f64 {
    if u.0 <= 0.5 && v.0 <= 0.5 {
        u.0 - v.0
    } else {
        v.1 - u.1
    }
}

/// Direction of a reversal of the effective temperature.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Turn {
    /// A maximum of u_A: heating stopped, cooling began.
    HeatToCool,
    /// A minimum of u_M: cooling stopped, heating began.
    CoolToHeat,
}

/// A remembered reversal point: effective temperatures (K) and the law's fraction there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reversal {
    pub turn: Turn,
    pub u_a: f64,
    pub u_m: f64,
    pub xi: f64,
}

/// The end of a chord: the major-branch pair (F, 1 − F) there and the fraction.
#[derive(Debug, Clone, Copy)]
struct Target {
    pair: (f64, f64),
    xi: f64,
}

/// Full austenite, the end of every heating branch with no reversal to return to (F_A = 0, ξ = 0).
const AUSTENITE: Target = Target {
    pair: (0.0, 1.0),
    xi: 0.0,
};

/// Full martensite, the end of every cooling branch with no reversal to return to (F_M = 1, ξ = 1).
const MARTENSITE: Target = Target {
    pair: (1.0, 0.0),
    xi: 1.0,
};

/// How one direction transforms until the next step's end: towards the most recent reversal of its
/// kind at u₁ with coefficient `before`, and past it with `after` (None: the memoryless branch).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Plan {
    first: Option<(f64, f64, Option<f64>)>,
}

/// Return-point memory of one unit [module doc; PHYSICS §2]: a stack of alternating reversal points
/// (Madelung's rules: a new reversal is pushed; a loop closes when u re-passes the reversal it
/// started from, and both are wiped), the running extreme of u since the last reversal, and the chord
/// coefficients of both directions until the next step's end.
///
/// The memory is an algebraic hysteresis operator on the effective temperatures at the ends of
/// accepted integration steps: it carries the law's own ξ along the branches ([`Self::fraction`]) and
/// the reversal points store that value, not the integrated one. The integrated ξ is steered to it:
/// each chord's coefficient is taken from the integrated state where the chord starts to the stored
/// target, so an integration error made on one branch is returned at the next target instead of
/// accumulating from cycle to cycle; for this the coefficient of such a chord may be slightly negative
/// (the size of the integration error). Within a step the rates switch to the continuing branch where
/// u passes the target (the integrator's error control sees that corner); the loop is closed in the
/// memory at the step's end.
///
/// Reversals: a maximum of u_A (minimum of u_M) is recorded once u has retreated from it by more than
/// [`REVERSAL_THRESHOLD`]. At drive discontinuities (PWM edges) the extreme is a step end, so it is
/// exact; inside a smooth turn it is the best step end, at most one step's change of u short of the
/// true extreme (a re-heat then returns to that step end's state, an error of at most p·|Δu| of one
/// step, not accumulated). Between the turn and its recording the reverse motion already follows the
/// right chord (towards the previous reversal), because a chord drawn from any of its own points is
/// the same chord.
#[derive(Debug, Clone, PartialEq)]
pub struct ReturnMemory {
    stack: Vec<Reversal>,
    /// Direction of the branch in progress: heating (true) or cooling.
    heating: bool,
    /// Running extreme of u since the last reversal, with the law's ξ there (`turn` unused).
    extreme: Reversal,
    /// The integrated ξ at the running extreme.
    extreme_xi: f64,
    /// Chord coefficient (λ or μ) of the law's branch in progress.
    law: f64,
    /// Chord coefficient from the integrated state to the branch's target, if that is a reversal.
    slope: Option<f64>,
    /// Heating and cooling until the next step's end.
    plan: [Plan; 2],
    /// The law's ξ at the last observed state.
    fraction: f64,
}

impl ReturnMemory {
    /// The memory of a unit that arrived at (u_A, u_M, ξ) on a cooling branch (the initial state of
    /// a run, on the major cooling branch): cooling, nothing remembered.
    pub fn new(kin: &Kinetics, u_a: f64, u_m: f64, xi: f64) -> Self {
        let xi = xi.clamp(0.0, 1.0);
        ReturnMemory {
            stack: Vec::new(),
            heating: false,
            extreme: Reversal {
                turn: Turn::CoolToHeat,
                u_a,
                u_m,
                xi,
            },
            extreme_xi: xi,
            law: kin.cooling_coefficient(kin.cooling_pair(u_m), xi, MARTENSITE),
            slope: None,
            plan: [Plan { first: None }; 2],
            fraction: xi,
        }
    }

    /// The reversal points remembered, oldest first.
    pub fn reversals(&self) -> &[Reversal] {
        &self.stack
    }

    /// Whether the branch in progress is a heating one.
    pub fn is_heating(&self) -> bool {
        self.heating
    }

    /// The law's (rate-independent) ξ for the history observed so far, at the last observed state.
    pub fn fraction(&self) -> f64 {
        self.fraction
    }

    /// The reversal the branch in progress returns to, if any (below the top of the stack).
    fn active(&self) -> Option<&Reversal> {
        let want = if self.heating {
            Turn::CoolToHeat
        } else {
            Turn::HeatToCool
        };
        match &self.stack[..] {
            [.., below, top] if top.turn == want && below.turn != want => Some(below),
            _ => None,
        }
    }

    /// The end of the branch in progress as a chord target.
    fn active_target(&self, kin: &Kinetics) -> Target {
        match (self.active(), self.heating) {
            (Some(r), true) => kin.heating_target(r),
            (Some(r), false) => kin.cooling_target(r),
            (None, true) => AUSTENITE,
            (None, false) => MARTENSITE,
        }
    }

    /// The law's chord coefficient from (u, ξ) to the end of the branch in progress.
    fn coefficient(&self, kin: &Kinetics, u_a: f64, u_m: f64, xi: f64) -> f64 {
        let t = self.active_target(kin);
        if self.heating {
            kin.heating_coefficient(kin.heating_pair(u_a), xi, t)
        } else {
            kin.cooling_coefficient(kin.cooling_pair(u_m), xi, t)
        }
    }

    /// Updates the memory with the state at the end of an accepted step (ξ the integrated fraction);
    /// returns true if the rates it gives changed.
    pub fn observe(&mut self, kin: &Kinetics, u_a: f64, u_m: f64, xi: f64) -> bool {
        let xi = xi.clamp(0.0, 1.0);
        let mut changed = false;
        let retreat = if self.heating {
            self.extreme.u_a - u_a
        } else {
            u_m - self.extreme.u_m
        };
        if retreat > REVERSAL_THRESHOLD {
            // a reversal at the extreme: the new branch starts from the law's state there
            let turn = if self.heating {
                Turn::HeatToCool
            } else {
                Turn::CoolToHeat
            };
            let e = self.extreme;
            self.stack.push(Reversal { turn, ..e });
            if self.stack.len() > MEMORY_DEPTH {
                self.stack.drain(..2);
            }
            self.heating = !self.heating;
            self.law = self.coefficient(kin, e.u_a, e.u_m, e.xi);
            changed = true;
        }
        // wiping-out: the loop opened at the top reversal closes once u re-passes the one below it,
        // and the law continues from there on the branch that reversal had interrupted
        while let Some(&r) = self.active() {
            let closed = if self.heating {
                u_a >= r.u_a
            } else {
                u_m <= r.u_m
            };
            if !closed {
                break;
            }
            self.stack.truncate(self.stack.len() - 2);
            self.law = self.coefficient(kin, r.u_a, r.u_m, r.xi);
            changed = true;
        }
        let t = self.active_target(kin);
        self.fraction = if self.heating {
            t.xi + self.law * difference(kin.heating_pair(u_a), t.pair)
        } else {
            t.xi - self.law * difference(t.pair, kin.cooling_pair(u_m))
        }
        .clamp(0.0, 1.0);
        let further = if self.heating {
            u_a >= self.extreme.u_a
        } else {
            u_m <= self.extreme.u_m
        };
        if changed || further {
            self.extreme = Reversal {
                u_a,
                u_m,
                xi: self.fraction,
                ..self.extreme
            };
            self.extreme_xi = xi;
        }
        if changed {
            // the integrated state is steered to the law's target
            self.slope = self.active().map(|r| {
                if self.heating {
                    kin.heating_steer(kin.heating_pair(u_a), xi, kin.heating_target(r))
                } else {
                    kin.cooling_steer(kin.cooling_pair(u_m), xi, kin.cooling_target(r))
                }
            });
        }
        let before = changed;
        self.plan = [self.plan_for(kin, true), self.plan_for(kin, false)];
        before
    }

    /// The plan of one direction: the branch in progress keeps its coefficient; the reverse motion is
    /// a chord from the integrated state at the running extreme to the last reversal.
    fn plan_for(&self, kin: &Kinetics, heating: bool) -> Plan {
        let kind = if heating {
            Turn::HeatToCool
        } else {
            Turn::CoolToHeat
        };
        let mut of_kind = self.stack.iter().rev().filter(|r| r.turn == kind);
        let Some(first) = of_kind.next() else {
            return Plan { first: None };
        };
        let second = of_kind.next();
        let e = self.extreme;
        let (u1, before, after) = if heating {
            let t1 = kin.heating_target(first);
            let before = if self.heating {
                self.slope.unwrap_or(0.0)
            } else {
                kin.heating_steer(kin.heating_pair(e.u_a), self.extreme_xi, t1)
            };
            let after =
                second.map(|r2| kin.heating_coefficient(t1.pair, first.xi, kin.heating_target(r2)));
            (first.u_a, before, after)
        } else {
            let t1 = kin.cooling_target(first);
            let before = if self.heating {
                kin.cooling_steer(kin.cooling_pair(e.u_m), self.extreme_xi, t1)
            } else {
                self.slope.unwrap_or(0.0)
            };
            let after =
                second.map(|r2| kin.cooling_coefficient(t1.pair, first.xi, kin.cooling_target(r2)));
            (first.u_m, before, after)
        };
        Plan {
            first: Some((u1, before, after)),
        }
    }
}

/// Logistic 1/(1 + eˣ), evaluated without overflow.
#[inline]
pub fn logistic(x: f64) -> f64 {
    if x >= 0.0 {
        let e = (-x).exp();
        e / (1.0 + e)
    } else {
        1.0 / (1.0 + x.exp())
    }
}
