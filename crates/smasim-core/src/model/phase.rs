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
//! integrated ξ does not depend on the ripple frequency.
//!
//! Chord coefficients: λ = (ξ_s − ξ_t)/(F_A(u_s) − F_A(u_t)), μ = (ξ_t − ξ_s)/(F_M(u_t) − F_M(u_s)) from
//! the state s where the branch starts; reversals are found from the effective temperatures at the
//! ends of accepted integration steps ([`ReturnMemory`], which also states the errors of doing so).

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

mod ikuta;
mod tanaka;

pub use ikuta::Ikuta;
pub use tanaka::Tanaka;

/// A branch law: the major branches F_A(u), F_M(u) of the martensite fraction against the effective
/// temperature (K), their slopes, the minor-branch scaling and the memoryless rate-form sensitivities
/// [PHYSICS §2]. Each law lives in its own file of `model/phase/` and is listed once in
/// [`kinetics_laws!`]'s registry below.
pub trait BranchLaw {
    /// Major heating branch ξ = F_A(u).
    fn heating_branch(&self, u: f64) -> f64;
    /// Major cooling branch ξ = F_M(u).
    fn cooling_branch(&self, u: f64) -> f64;
    /// (F_A(u), 1 − F_A(u)), each to full relative precision.
    fn heating_pair(&self, u: f64) -> (f64, f64);
    /// (F_M(u), 1 − F_M(u)), each to full relative precision.
    fn cooling_pair(&self, u: f64) -> (f64, f64);
    /// −dF_A/du at u (1/K, ≥ 0), given `pair` = [`BranchLaw::heating_pair`] at u.
    fn heating_slope(&self, u: f64, pair: (f64, f64)) -> f64;
    /// −dF_M/du at u (1/K, ≥ 0), given `pair` = [`BranchLaw::cooling_pair`] at u.
    fn cooling_slope(&self, u: f64, pair: (f64, f64)) -> f64;
    /// Memoryless sensitivities p = −∂ξ/∂u_A, q = −∂ξ/∂u_M on the scaled branches through (u_A, u_M, ξ),
    /// ξ in [0, 1] (1/K).
    fn rates(&self, u_a: f64, u_m: f64, xi: f64) -> Rates;

    /// Heating minor branch anchored at a reversal (u_r, ξ_r): ξ = ξ_r F_A(u)/F_A(u_r) [PHYSICS §2, Madill].
    #[inline]
    fn heating_from(&self, u_r: f64, xi_r: f64, u: f64) -> f64 {
        xi_r * self.heating_branch(u) / self.heating_branch(u_r)
    }

    /// Cooling minor branch anchored at (u_r, ξ_r): ξ = 1 − (1 − ξ_r)(1 − F_M(u))/(1 − F_M(u_r)) [PHYSICS §2].
    #[inline]
    fn cooling_from(&self, u_r: f64, xi_r: f64, u: f64) -> f64 {
        1.0 - (1.0 - xi_r) * (1.0 - self.cooling_branch(u)) / (1.0 - self.cooling_branch(u_r))
    }
}

/// The registry of branch laws: one line per law,
/// `Variant { parameter: type = default, … } = "config name" => file::Type,` with a doc comment.
/// It generates [`KineticsKind`] (the choice, with its parameters and its names), and [`Law`], the
/// law precomputed for a material, an enum over the files' types that dispatches statically; the
/// file's type has `fn new(&Material, parameter, …)` and implements [`BranchLaw`].
macro_rules! kinetics_laws {
    ($( $(#[doc = $doc:expr])* $name:ident $({ $($field:ident : $fty:ty = $def:expr),* })?
        = $key:literal => $ty:ty, )*) => {
        /// Which kinetic law relates ξ to the effective temperatures.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum KineticsKind {
            $( $(#[doc = $doc])* $name $({ $($field: $fty),* })?, )*
        }

        impl KineticsKind {
            /// The configuration names of the laws, in registry order.
            pub const NAMES: &'static [&'static str] = &[$($key),*];

            /// The law of a configuration name, with its parameters at their defaults.
            pub fn from_name(name: &str) -> Option<Self> {
                match name {
                    $( $key => Some(KineticsKind::$name $({ $($field: $def),* })?), )*
                    _ => None,
                }
            }

            /// The law's configuration name.
            pub fn name(&self) -> &'static str {
                match self {
                    $( KineticsKind::$name { .. } => $key, )*
                }
            }

            /// The `[simulation]` lines that choose this law: `kinetics = "name"` then one
            /// `parameter = value` line per parameter.
            pub fn config_lines(&self) -> String {
                match *self {
                    $( KineticsKind::$name $({ $($field),* })? => {
                        #[allow(unused_mut)]
                        let mut s = format!("kinetics = \"{}\"", $key);
                        $($( s += &format!("\n{} = {:?}", stringify!($field), $field); )*)?
                        s
                    } )*
                }
            }
        }

        /// A branch law precomputed for one material: one variant per registry line.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum Law {
            $( $(#[doc = $doc])* $name($ty), )*
        }

        impl Law {
            /// Precomputes the chosen law for a material's zero-stress transformation temperatures.
            pub fn new(kind: KineticsKind, m: &Material) -> Self {
                match kind {
                    $( KineticsKind::$name $({ $($field),* })? => {
                        Law::$name(<$ty>::new(m $($(, $field)*)?))
                    } )*
                }
            }
        }

        impl BranchLaw for Law {
            #[inline]
            fn heating_branch(&self, u: f64) -> f64 {
                match self { $( Law::$name(l) => l.heating_branch(u), )* }
            }
            #[inline]
            fn cooling_branch(&self, u: f64) -> f64 {
                match self { $( Law::$name(l) => l.cooling_branch(u), )* }
            }
            #[inline]
            fn heating_pair(&self, u: f64) -> (f64, f64) {
                match self { $( Law::$name(l) => l.heating_pair(u), )* }
            }
            #[inline]
            fn cooling_pair(&self, u: f64) -> (f64, f64) {
                match self { $( Law::$name(l) => l.cooling_pair(u), )* }
            }
            #[inline]
            fn heating_slope(&self, u: f64, pair: (f64, f64)) -> f64 {
                match self { $( Law::$name(l) => l.heating_slope(u, pair), )* }
            }
            #[inline]
            fn cooling_slope(&self, u: f64, pair: (f64, f64)) -> f64 {
                match self { $( Law::$name(l) => l.cooling_slope(u, pair), )* }
            }
            #[inline]
            fn rates(&self, u_a: f64, u_m: f64, xi: f64) -> Rates {
                match self { $( Law::$name(l) => l.rates(u_a, u_m, xi), )* }
            }
            #[inline]
            fn heating_from(&self, u_r: f64, xi_r: f64, u: f64) -> f64 {
                match self { $( Law::$name(l) => l.heating_from(u_r, xi_r, u), )* }
            }
            #[inline]
            fn cooling_from(&self, u_r: f64, xi_r: f64, u: f64) -> f64 {
                match self { $( Law::$name(l) => l.cooling_from(u_r, xi_r, u), )* }
            }
        }
    };
}

kinetics_laws! {
    /// Ikuta's logistic law with steepness κ (default 6.2) [Ikuta, Tsukamoto & Hirose 1991].
    Ikuta { kappa: f64 = IKUTA_KAPPA } = "ikuta" => ikuta::Ikuta,
    /// Tanaka's exponential law with 1 % / 99 % at the start/finish temperatures [Tanaka 1986].
    Tanaka = "tanaka" => tanaka::Tanaka,
}

/// Transformation temperatures and law, precomputed for the hot loop (K, 1/K).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinetics {
    kind: KineticsKind,
    law: Law,
    a_s: f64,
    a_f: f64,
    m_s: f64,
    m_f: f64,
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
        Kinetics {
            kind,
            law: Law::new(kind, m),
            a_s: m.austenite_start,
            a_f: m.austenite_finish,
            m_s: m.martensite_start,
            m_f: m.martensite_finish,
        }
    }

    /// The law in use.
    pub fn kind(&self) -> KineticsKind {
        self.kind
    }

    /// Major heating branch ξ = F_A(u_A) of the law in use ([`BranchLaw::heating_branch`]).
    #[inline]
    pub fn heating_branch(&self, u: f64) -> f64 {
        self.law.heating_branch(u)
    }

    /// Major cooling branch ξ = F_M(u_M) of the law in use ([`BranchLaw::cooling_branch`]).
    #[inline]
    pub fn cooling_branch(&self, u: f64) -> f64 {
        self.law.cooling_branch(u)
    }

    /// Major heating branch and its complement (F_A(u), 1 − F_A(u)), each to full relative precision.
    #[inline]
    fn heating_pair(&self, u: f64) -> (f64, f64) {
        self.law.heating_pair(u)
    }

    /// Major cooling branch and its complement (F_M(u), 1 − F_M(u)), each to full relative precision.
    #[inline]
    fn cooling_pair(&self, u: f64) -> (f64, f64) {
        self.law.cooling_pair(u)
    }

    /// Slope of the major heating branch, −dF_A/du (1/K, ≥ 0).
    #[inline]
    fn heating_slope(&self, u: f64) -> f64 {
        self.law.heating_slope(u, self.law.heating_pair(u))
    }

    /// Slope of the major cooling branch, −dF_M/du (1/K, ≥ 0).
    #[inline]
    fn cooling_slope(&self, u: f64) -> f64 {
        self.law.cooling_slope(u, self.law.cooling_pair(u))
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
        self.law.heating_from(u_r, xi_r, u)
    }

    /// Cooling minor branch anchored at (u_r, ξ_r): ξ = 1 − (1 − ξ_r)(1 − F_M(u))/(1 − F_M(u_r)) [PHYSICS §2].
    pub fn cooling_from(&self, u_r: f64, xi_r: f64, u: f64) -> f64 {
        self.law.cooling_from(u_r, xi_r, u)
    }

    /// Rate-form sensitivities at (u_A, u_M, ξ) on the scaled branches, ξ clamped to [0, 1]
    /// ([`BranchLaw::rates`]; each law's file states its p and q) [PHYSICS §2, derived].
    #[inline]
    pub fn rates(&self, u_a: f64, u_m: f64, xi: f64) -> Rates {
        self.law.rates(u_a, u_m, xi.clamp(0.0, 1.0))
    }

    /// Rate-form sensitivities with return-point memory [module doc]: p = λ (−dF_A/du_A) and
    /// q = μ (−dF_M/du_M) with each direction's chord coefficient (towards its last reversal, and past
    /// it the branch that reversal interrupted); equal to [`Kinetics::rates`] where a direction has no
    /// reversal to return to.
    pub fn rates_with(&self, u_a: f64, u_m: f64, xi: f64, memory: &ReturnMemory) -> Rates {
        let xi = xi.clamp(0.0, 1.0);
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
        let lambda = pick(&memory.plan[0], &|u1| u_a > u1);
        let mu = pick(&memory.plan[1], &|u1| u_m < u1);
        let free = |heating: bool| {
            let r = self.rates(u_a, u_m, xi);
            if heating {
                r.heating
            } else {
                r.cooling
            }
        };
        // the end states bound ξ: no heating at ξ = 0, no cooling at ξ = 1
        Rates {
            heating: match lambda {
                Some(l) if xi > 0.0 => l * self.heating_slope(u_a),
                Some(_) => 0.0,
                None => free(true),
            },
            cooling: match mu {
                Some(m) if xi < 1.0 => m * self.cooling_slope(u_m),
                Some(_) => 0.0,
                None => free(false),
            },
        }
    }

    /// Zero-stress start temperatures (A_s, M_s), K.
    pub fn start_temperatures(&self) -> (f64, f64) {
        (self.a_s, self.m_s)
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

/// The logistic and its complement (1/(1 + eˣ), eˣ/(1 + eˣ)) from one exponential, each to full precision.
#[inline]
fn logistic_pair(x: f64) -> (f64, f64) {
    let e = (-x.abs()).exp();
    let (small, large) = (e / (1.0 + e), 1.0 / (1.0 + e));
    if x >= 0.0 {
        (small, large)
    } else {
        (large, small)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_models::flexinol_lt;

    #[test]
    fn registry_names_round_trip_with_their_defaults() {
        assert_eq!(KineticsKind::NAMES, &["ikuta", "tanaka"]);
        for name in KineticsKind::NAMES {
            assert_eq!(KineticsKind::from_name(name).map(|k| k.name()), Some(*name));
        }
        assert_eq!(
            KineticsKind::from_name("ikuta"),
            Some(KineticsKind::Ikuta { kappa: 6.2 })
        );
        assert_eq!(KineticsKind::from_name("liang"), None);
        assert_eq!(
            KineticsKind::Ikuta { kappa: 3.0 }.config_lines(),
            "kinetics = \"ikuta\"\nkappa = 3.0"
        );
        assert_eq!(KineticsKind::Tanaka.config_lines(), "kinetics = \"tanaka\"");
    }

    const C0: f64 = crate::model::thermal::ZERO_CELSIUS;

    fn laws() -> [KineticsKind; 2] {
        [
            KineticsKind::Ikuta { kappa: IKUTA_KAPPA },
            KineticsKind::Tanaka,
        ]
    }

    /// Drives a memory at zero stress (u_A = u_M = u) along `path` in steps of at most `du`,
    /// integrating dξ/du = −p (u rising) or −q (u falling) with RK4 on each step and observing the
    /// memory at its end, as the simulator does after an accepted step. Returns ξ at every node of the
    /// path. `memoryless` integrates the old rate form instead.
    fn drive(kin: &Kinetics, path: &[f64], du: f64, memoryless: bool) -> (Vec<f64>, ReturnMemory) {
        let xi0 = kin.cooling_branch(path[0]);
        let mut mem = ReturnMemory::new(kin, path[0], path[0], xi0);
        let mut xi = xi0;
        let mut out = vec![xi];
        // Tanaka's branches have corners at A_s and M_s: make them step ends, and read the rates at a
        // step's ends from inside the step, as a step-size-controlled run resolves them
        let corners = [kin.a_s, kin.m_s];
        let mut nodes = vec![path[0]];
        for w in path.windows(2) {
            let (lo, hi) = (w[0].min(w[1]), w[0].max(w[1]));
            let mut inner: Vec<f64> = corners.into_iter().filter(|c| *c > lo && *c < hi).collect();
            inner.sort_by(|a, b| a.total_cmp(b));
            if w[1] < w[0] {
                inner.reverse();
            }
            nodes.extend(inner);
            nodes.push(w[1]);
        }
        let marks: Vec<usize> = {
            let mut m = vec![0];
            let mut j = 0;
            for &p in &path[1..] {
                while nodes[j] != p || j <= *m.last().unwrap() {
                    j += 1;
                }
                m.push(j);
            }
            m
        };
        let mut at = vec![xi];
        for w in nodes.windows(2) {
            let n = ((w[1] - w[0]).abs() / du).ceil().max(1.0) as usize;
            let h = (w[1] - w[0]) / n as f64;
            let up = h > 0.0;
            for k in 0..n {
                let u = w[0] + k as f64 * h;
                let f = |u: f64, x: f64| {
                    let r = if memoryless {
                        kin.rates(u, u, x)
                    } else {
                        kin.rates_with(u, u, x, &mem)
                    };
                    -if up { r.heating } else { r.cooling }
                };
                let inside = 1e-9 * h;
                let k1 = f(u + inside, xi);
                let k2 = f(u + h / 2.0, xi + h / 2.0 * k1);
                let k3 = f(u + h / 2.0, xi + h / 2.0 * k2);
                let k4 = f(u + h - inside, xi + h * k3);
                xi += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                // within [0, 1] up to the overshoot of one RK step (the simulator clamps ξ when read)
                assert!(
                    xi.is_finite() && (-1e-4..=1.0 + 1e-4).contains(&xi),
                    "ξ = {xi}"
                );
                mem.observe(kin, u + h, u + h, xi);
            }
            at.push(xi);
        }
        out.extend(marks[1..].iter().map(|&j| at[j]));
        (out, mem)
    }

    /// A loop for each law: heat into the heating band, cool into the cooling band, heat back past
    /// the first reversal (K, zero stress).
    fn loop_temperatures(kind: KineticsKind) -> (f64, f64, f64, f64) {
        match kind {
            KineticsKind::Ikuta { .. } => (20.0 + C0, 73.0 + C0, 48.0 + C0, 78.0 + C0),
            KineticsKind::Tanaka => (20.0 + C0, 71.0 + C0, 48.0 + C0, 76.0 + C0),
        }
    }

    #[test]
    fn with_nothing_remembered_the_rates_are_the_memoryless_ones() {
        for kind in laws() {
            let kin = Kinetics::new(kind, &flexinol_lt());
            let mem = ReturnMemory::new(&kin, 300.0, 300.0, 1.0);
            for (u, xi) in [(300.0, 1.0), (343.0, 0.7), (330.0, 0.2), (360.0, 0.01)] {
                assert_eq!(kin.rates_with(u, u, xi, &mem), kin.rates(u, u, xi));
            }
        }
    }

    #[test]
    fn the_law_returns_to_the_reversal_point_and_continues_on_the_interrupted_branch() {
        // the operator alone, ξ = its own fraction: hand values from the major branches F_A, F_M
        for kind in laws() {
            let kin = Kinetics::new(kind, &flexinol_lt());
            let (fa, fm) = (|u| kin.heating_branch(u), |u| kin.cooling_branch(u));
            let (u0, ur, uc, u_end) = loop_temperatures(kind);
            let mut mem = ReturnMemory::new(&kin, u0, u0, fm(u0));
            let x0 = fm(u0);
            let go = |from: f64, to: f64, mem: &mut ReturnMemory| {
                let n = 2000;
                for k in 1..=n {
                    let u = from + (to - from) * k as f64 / n as f64;
                    let x = mem.fraction();
                    mem.observe(&kin, u, u, x);
                }
            };
            go(u0, ur, &mut mem);
            // heating from the start: Madill's scaled major branch ξ0 F_A(u)/F_A(u0)
            let xr = x0 * fa(ur) / fa(u0);
            assert!((mem.fraction() - xr).abs() < 1e-12, "{kind:?}");
            assert!(xr > 0.2 && xr < 0.9, "{kind:?}: ξ_r = {xr}");
            go(ur, uc, &mut mem);
            // cooling heads back to the start: ξ = ξ0 + (ξ_r − ξ0)(F_M(u) − F_M(u0))/(F_M(u_r) − F_M(u0))
            let xc = x0 + (xr - x0) * (fm(uc) - fm(u0)) / (fm(ur) - fm(u0));
            assert!((mem.fraction() - xc).abs() < 1e-12, "{kind:?}");
            assert!(xc > xr + 0.1, "{kind:?}: the cooling formed martensite");
            let um = 0.5 * (uc + ur);
            go(uc, um, &mut mem);
            // re-heat: the chord of F_A to the reversal, ξ = ξ_r + (ξ_c − ξ_r)(F_A(u) − F_A(u_r))/(F_A(u_c) − F_A(u_r))
            let chord = xr + (xc - xr) * (fa(um) - fa(ur)) / (fa(uc) - fa(ur));
            assert!((mem.fraction() - chord).abs() < 1e-12, "{kind:?}");
            go(um, ur, &mut mem);
            assert!((mem.fraction() - xr).abs() < 1e-12, "{kind:?}: back at ξ_r");
            go(ur, u_end, &mut mem);
            // the loop is wiped and the first branch continues
            assert!((mem.fraction() - x0 * fa(u_end) / fa(u0)).abs() < 1e-12);
            assert_eq!(mem.reversals().len(), 1, "only the start remains");
        }
    }

    #[test]
    fn the_integrated_rate_form_returns_to_the_reversal_point() {
        for kind in laws() {
            let kin = Kinetics::new(kind, &flexinol_lt());
            let (u0, ur, uc, _) = loop_temperatures(kind);
            let (with, _) = drive(&kin, &[u0, ur, uc, ur], 0.01, false);
            let (without, _) = drive(&kin, &[u0, ur, uc, ur], 0.01, true);
            assert!(
                (with[3] - with[1]).abs() < 1e-6,
                "{kind:?}: re-heated to u_r, ξ = {} vs ξ_r = {}",
                with[3],
                with[1]
            );
            // the memoryless form transforms more on the re-heat than the cooling had undone
            assert!(
                without[3] < without[1] - 0.02,
                "{kind:?}: the old form re-heats to {} from ξ_r = {}",
                without[3],
                without[1]
            );
        }
    }

    #[test]
    fn a_small_ripple_transforms_only_past_the_previous_maximum() {
        // 400 cycles of ±0.05 K ripple around a mean that rises 2 K: ξ ends where the scaled major
        // branch puts the largest u, whatever the number of cycles; the old form transforms on every re-heat
        for kind in laws() {
            let kin = Kinetics::new(kind, &flexinol_lt());
            let u0 = 20.0 + C0;
            let base = match kind {
                KineticsKind::Ikuta { .. } => 70.0 + C0,
                KineticsKind::Tanaka => 69.0 + C0,
            };
            let mut path = vec![u0, base];
            for k in 0..400 {
                let m = base + 2.0 * k as f64 / 400.0;
                path.push(m + 0.05);
                path.push(m - 0.05);
            }
            let u_max = base + 2.0 * 399.0 / 400.0 + 0.05;
            let expect =
                kin.cooling_branch(u0) * kin.heating_branch(u_max) / kin.heating_branch(u0);
            let (with, mem) = drive(&kin, &path, 0.005, false);
            let (without, _) = drive(&kin, &path, 0.005, true);
            let end = *with.last().unwrap();
            // after the last maximum the cooling by 0.1 K adds at most the cooling branch's change
            assert!(
                (end - expect).abs() < 1e-4,
                "{kind:?}: ξ = {end} vs branch at the largest u {expect}"
            );
            // the integrated ξ is within one step's transformation of the law's, p·Δu ≤ (κ/4)/(A_f − A_s)·Δu
            assert!(
                (mem.fraction() - end).abs() < 0.5 * 0.005,
                "{kind:?}: law {} vs integrated {end}",
                mem.fraction()
            );
            let old = *without.last().unwrap();
            assert!(
                old < 0.5 * expect,
                "{kind:?}: the old form ends at {old}, not {expect}"
            );
            assert!(
                mem.reversals().len() <= 3,
                "{kind:?}: {:?}",
                mem.reversals()
            );
        }
    }

    #[test]
    fn a_random_walk_keeps_the_fraction_in_bounds() {
        // deterministic pseudo-random excursions over both bands, nested and crossing loops
        for kind in laws() {
            let kin = Kinetics::new(kind, &flexinol_lt());
            let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
            let mut path = vec![20.0 + C0];
            for _ in 0..300 {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                let r = (state >> 11) as f64 / (1u64 << 53) as f64;
                path.push(C0 + 30.0 + 70.0 * r);
            }
            let (xs, mem) = drive(&kin, &path, 0.05, false);
            assert!(mem.reversals().len() <= MEMORY_DEPTH);
            // the integrated ξ stays within one step's transformation of the law's (|dξ/du| < 0.5/K)
            let end = *xs.last().unwrap();
            assert!(
                (end - mem.fraction()).abs() < 0.5 * 0.05,
                "{kind:?}: {end} vs {}",
                mem.fraction()
            );
        }
    }
}
