//! Inverse design of woven actuators (LGH97 §4.1 and Fig. 6): find the geometries that meet a
//! force, stroke and envelope requirement, ranked by an objective.
//!
//! # The requirement
//! A design is feasible when its hot (ξ = 0) pull, with the actuator extended by the stroke S from
//! its zero-strain length, is at least F; its notch circle fits the envelope diameter (less a
//! clearance); its length fits the envelope length; its fibre strain and stress at rest stay under
//! the limits; and its notch pitch π D/N_n is at least the minimum (default max(0.5 mm, 4 d_f)).
//! Its memorized gap (the gap at zero strain) is at least `min_memorized_gap`, by default two
//! fibre diameters: the counter-rotating fibres cross inside the gap. A design's gap and length are those of the rest state (the extended end of the stroke, where the
//! fibres carry `fiber_strain` and the hot actuator pulls `force_N`); its memorized length is S
//! shorter. Designs above 172 MPa are flagged `short_lived` whatever the stress limit.
//!
//! # The search
//! Notches, disks, fibre diameter and (for an angle list) the offset angle are discrete; the gap is
//! continuous, and so is the chord c = D sin(β/2) when the angle is continuous. The angle and the
//! notch diameter enter the force only through c (and D through the pitch), so with a continuous
//! angle D at the envelope loses nothing; with an angle list it does (a smaller D gives a smaller
//! chord), which is why `NotchDiameters::List` exists. See [`kernel`] for the exact reduction of
//! each class to breakpoints, and [`search()`] for the enumeration and its exact pruning.
//!
//! Every reported design meets every requirement exactly as computed (the roots are taken on the
//! feasible side), and `tests/design.rs` re-checks each through `ActuatorSpec::mechanics`.
//!
//! Fig. 6: [`force_vs_length`] (force against actuator length at a given stroke has an interior
//! maximum, so below it two lengths give the same force: [`length_roots`]) and [`force_vs_disks`].

mod curves;
pub mod kernel;
pub mod material;
mod search;
pub mod speed;
pub mod stroke;
pub mod transient;
pub mod wire;

pub use curves::{
    force_at_stroke, force_vs_disks, force_vs_length, length_roots, Choice, LengthRoots,
    StrokeForce,
};
pub use search::{candidate_count, search};

use crate::model::geometry::{Geometry, GeometryError, Memory, Woven};
use crate::model::thermal::Cooling;
use std::f64::consts::PI;
use thiserror::Error;

/// Catalogue fibre diameters (Flexinol), m [PHYSICS §7].
pub const CATALOGUE_DIAMETERS: [f64; 12] = [
    25e-6, 38e-6, 50e-6, 76e-6, 100e-6, 127e-6, 150e-6, 200e-6, 250e-6, 300e-6, 380e-6, 510e-6,
];
/// Default fibre strain limit, –.
pub const DEFAULT_MAX_STRAIN: f64 = crate::constants::LONG_LIFE_STRAIN;
/// Smallest default notch pitch, m (the default is the larger of this and four fibre diameters).
pub const MIN_NOTCH_PITCH: f64 = 0.5e-3;
/// Default notch pitch in fibre diameters.
pub const NOTCH_PITCH_PER_DIAMETER: f64 = 4.0;
/// Default least memorized gap in fibre diameters (two crossing fibres).
pub const MEMORIZED_GAP_PER_DIAMETER: f64 = 2.0;
/// Smallest rest gap counted when the default disk range is derived from the envelope, m.
pub const DEFAULT_MIN_REST_GAP: f64 = 0.5e-3;
/// Upper caps of the default notch and disk ranges.
pub const DEFAULT_MAX_NOTCHES: u32 = 360;
pub const DEFAULT_MAX_DISKS: u32 = 200;
/// Long-life fibre stress (Dynalloy "maximum safe stress"), Pa [PHYSICS §7].
pub use crate::check::LONG_LIFE_STRESS;

/// An input the search cannot work with.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DesignError {
    #[error("{field}: {message}")]
    Invalid {
        field: &'static str,
        message: String,
    },
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

impl From<DesignError> for crate::Error {
    fn from(e: DesignError) -> Self {
        crate::Error::Input(e.to_string())
    }
}

fn invalid(field: &'static str, message: impl Into<String>) -> DesignError {
    DesignError::Invalid {
        field,
        message: message.into(),
    }
}

/// What the actuator must do and where it must fit (SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Requirement {
    /// Least hot pull at the extended end of the stroke F, N.
    pub force: f64,
    /// Stroke S: contraction from the rest length to the memorized length, m.
    pub stroke: f64,
    /// Envelope diameter, m.
    pub diameter: f64,
    /// Envelope length, m.
    pub length: f64,
    /// The notch circle must be at most `diameter − clearance`, m.
    pub clearance: f64,
    /// Fibre strain limit at rest, –.
    pub max_strain: f64,
    /// Fibre stress limit at rest (hot), Pa.
    pub max_stress: Option<f64>,
    /// Least notch pitch π D/N_n, m; `None`: max(0.5 mm, 4 d_f).
    pub min_notch_pitch: Option<f64>,
    /// Longest rise time, s. The library applies an exact lower bound of the rise time (see
    /// [`speed::rise_time_lower_bound`], needs `SearchSpace::speed`); the simulated value is
    /// checked by [`SearchOutcome::apply_rise_times`].
    pub max_rise_time: Option<f64>,
    /// Largest stroke over rest length S/L, –; `None`: none. A minimum length S/c_max: the
    /// single high-gain cell that contracts by half its length is not a buildable actuator.
    pub max_contraction: Option<f64>,
}

impl Requirement {
    /// A requirement with the default limits (4 % strain, no stress limit, default pitch, no clearance).
    pub fn new(force: f64, stroke: f64, diameter: f64, length: f64) -> Self {
        Requirement {
            force,
            stroke,
            diameter,
            length,
            clearance: 0.0,
            max_strain: DEFAULT_MAX_STRAIN,
            max_stress: None,
            min_notch_pitch: None,
            max_rise_time: None,
            max_contraction: None,
        }
    }

    /// Largest notch-circle diameter D_max = diameter − clearance, m.
    pub fn max_notch_diameter(&self) -> f64 {
        self.diameter - self.clearance
    }

    /// Shortest rest length the contraction limit allows, S/c_max, m (0 without one).
    pub fn min_length(&self) -> f64 {
        self.max_contraction.map_or(0.0, |c| self.stroke / c)
    }

    /// Least notch pitch for a fibre diameter: the given one or max(0.5 mm, 4 d_f), m.
    pub fn min_pitch(&self, fiber_diameter: f64) -> f64 {
        self.min_notch_pitch
            .unwrap_or((NOTCH_PITCH_PER_DIAMETER * fiber_diameter).max(MIN_NOTCH_PITCH))
    }

    fn validate(&self) -> Result<(), DesignError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(self.force) {
            return Err(invalid(
                "force",
                format!("must be > 0 N, got {}", self.force),
            ));
        }
        if !pos(self.stroke) {
            return Err(invalid(
                "stroke",
                format!("must be > 0 m, got {}", self.stroke),
            ));
        }
        if !pos(self.diameter) {
            return Err(invalid(
                "diameter",
                format!("must be > 0 m, got {}", self.diameter),
            ));
        }
        if !pos(self.length) {
            return Err(invalid(
                "length",
                format!("must be > 0 m, got {}", self.length),
            ));
        }
        if !(self.clearance.is_finite() && self.clearance >= 0.0 && self.clearance < self.diameter)
        {
            return Err(invalid(
                "clearance",
                format!("must be in [0, diameter), got {}", self.clearance),
            ));
        }
        if !(self.max_strain.is_finite() && self.max_strain > 0.0 && self.max_strain < 1.0) {
            return Err(invalid(
                "max_strain",
                format!("must be in (0, 1), got {}", self.max_strain),
            ));
        }
        if let Some(s) = self.max_stress {
            if !pos(s) {
                return Err(invalid("max_stress", format!("must be > 0 Pa, got {s}")));
            }
        }
        if let Some(p) = self.min_notch_pitch {
            if !pos(p) {
                return Err(invalid(
                    "min_notch_pitch",
                    format!("must be > 0 m, got {p}"),
                ));
            }
        }
        if let Some(t) = self.max_rise_time {
            if !pos(t) {
                return Err(invalid("max_rise_time", format!("must be > 0 s, got {t}")));
            }
        }
        if let Some(c) = self.max_contraction {
            if !(pos(c) && c <= 1.0) {
                return Err(invalid(
                    "max_contraction",
                    format!("must be in (0, 1], got {c}"),
                ));
            }
        }
        Ok(())
    }
}

/// Offset angles β to consider, rad.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum Angles {
    /// Any angle in [min, max] ⊂ [0, π]: the chord c = D_max sin(β/2) is optimised continuously
    /// with the notch circle at the envelope (lossless when min = 0; β = 0 is the straight-fibre limit).
    Continuous { min: f64, max: f64 },
    /// Only these angles; each is a discrete choice (a range with a step is a list).
    List(Vec<f64>),
}

impl Default for Angles {
    /// Continuous over [0, π] (the open end at 0 closed by its straight-fibre limit).
    fn default() -> Self {
        Angles::Continuous { min: 0.0, max: PI }
    }
}

impl Angles {
    /// Angles from `min` to `max` (inclusive, within rounding) in steps of `step`, rad.
    pub fn range(min: f64, max: f64, step: f64) -> Result<Self, DesignError> {
        if !(step.is_finite() && step > 0.0 && min.is_finite() && max.is_finite() && max >= min) {
            return Err(invalid(
                "angles",
                format!("range {min}..{max} step {step} is empty or malformed"),
            ));
        }
        let n = ((max - min) / step + 1e-9).floor() as usize;
        if n > 1_000_000 {
            return Err(invalid("angles", "more than a million angles"));
        }
        Ok(Angles::List(
            (0..=n).map(|i| min + i as f64 * step).collect(),
        ))
    }

    /// A list of angles given in degrees.
    pub fn degrees(list: &[f64]) -> Self {
        Angles::List(list.iter().map(|d| d.to_radians()).collect())
    }

    fn validate(&self) -> Result<(), DesignError> {
        let ok = |b: f64| b.is_finite() && (0.0..=PI * (1.0 + 1e-12)).contains(&b);
        match self {
            Angles::Continuous { min, max } => {
                if !(ok(*min) && ok(*max) && min < max) {
                    return Err(invalid(
                        "angles",
                        format!("continuous range must satisfy 0 ≤ min < max ≤ 180°, got {min}..{max} rad"),
                    ));
                }
            }
            Angles::List(v) => {
                if v.is_empty() {
                    return Err(invalid("angles", "the list is empty"));
                }
                if let Some(b) = v.iter().find(|b| !(ok(**b) && **b > 0.0)) {
                    return Err(invalid("angles", format!("{b} rad is outside (0°, 180°]")));
                }
            }
        }
        Ok(())
    }
}

/// Notch-circle diameters to consider.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub enum NotchDiameters {
    /// The envelope's: D = diameter − clearance.
    #[default]
    Envelope,
    /// These diameters, m (each a discrete choice; all must fit the envelope). Useful with an
    /// angle list, where D below the envelope gives chords the list does not reach (and with a
    /// continuous range that starts above 0°, for chords below D_max sin(β_min/2)).
    List(Vec<f64>),
}

/// The stress–strain law and kinetics that design runs simulate: what a configuration's
/// `[simulation] sublayers` and `[simulation] kappa` build to (a preset's `[preset] sublayers` and `kappa`
/// when unset, [`Model::default`] the parallel law and Ikuta's κ = 6.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Model {
    pub sublayers: crate::model::constitutive::Sublayers,
    pub kinetics: crate::model::phase::KineticsKind,
}

impl Default for Model {
    fn default() -> Self {
        let s = crate::scenario::SimulationSettings::default();
        Model {
            sublayers: s.sublayers,
            kinetics: s.kinetics,
        }
    }
}

impl Model {
    /// `[simulation] sublayers`'s name of the law.
    pub fn sublayers_name(&self) -> &'static str {
        self.sublayers.name()
    }

    /// The `[simulation]` lines that state the model in a written configuration.
    pub fn config_lines(&self) -> String {
        let kinetics = self.kinetics.config_lines();
        format!("sublayers = \"{}\"\n{kinetics}\n", self.sublayers_name())
    }
}

/// Drive and surroundings for the speed estimates: a constant current per fibre from ambient.
#[derive(Debug, Clone, PartialEq)]
pub struct Speed {
    /// Current through every fibre, A.
    pub current_per_fiber: f64,
    /// Ambient temperature T∞, K.
    pub ambient: f64,
    /// Heat transfer to the surroundings (as in `check`, evaluated at a 90 °C surface).
    pub cooling: Cooling,
    /// The law and kinetics the speed runs simulate.
    pub model: Model,
}

/// Which designs the search considers (everything not in the requirement).
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSpace {
    /// Fibre diameters d_f, m (default: the catalogue).
    pub fiber_diameters: Vec<f64>,
    /// Disk thickness t, m (default 0).
    pub disk_thickness: f64,
    /// Notches per disk, inclusive; `None`: 2 up to what the notch pitch allows on the envelope.
    pub notches: Option<(u32, u32)>,
    /// Disks, inclusive; `None`: 2 up to what the envelope length allows with rest gaps of at
    /// least max(0.5 mm, S/N_s) (at most 200).
    pub disks: Option<(u32, u32)>,
    /// Offset angles (default continuous over [0°, 180°]).
    pub angles: Angles,
    /// Notch-circle diameters (default the envelope's).
    pub notch_diameters: NotchDiameters,
    /// Least memorized gap d_A = d − S/N_s, m; `None`: two fibre diameters (the two counter-rotating
    /// fibres of a cell cross inside the gap, so the disks cannot close further). At least 1 nm.
    pub min_memorized_gap: Option<f64>,
    /// Drive for the speed estimate and bound (needed by `Objective::RiseTime` and `max_rise_time`).
    pub speed: Option<Speed>,
    /// How many designs to report (best first).
    pub top: usize,
}

impl Default for SearchSpace {
    fn default() -> Self {
        SearchSpace {
            fiber_diameters: CATALOGUE_DIAMETERS.to_vec(),
            disk_thickness: 0.0,
            notches: None,
            disks: None,
            angles: Angles::default(),
            notch_diameters: NotchDiameters::Envelope,
            min_memorized_gap: None,
            speed: None,
            top: 10,
        }
    }
}

/// What "best" means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// Least fibre mass (each candidate at its shortest feasible gap, with the smallest chord).
    #[default]
    Mass,
    /// Largest force margin F/F_req − 1 (each candidate at its strongest feasible point).
    Margin,
    /// Least fibre strain at rest (each candidate with the largest chord that still meets the force).
    Strain,
    /// Shortest heating-time estimate ([`speed::heating_time_estimate`]) at the strongest point.
    RiseTime,
}

impl std::str::FromStr for Objective {
    type Err = DesignError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "mass" => Ok(Objective::Mass),
            "margin" => Ok(Objective::Margin),
            "strain" => Ok(Objective::Strain),
            "rise-time" => Ok(Objective::RiseTime),
            _ => Err(invalid(
                "objective",
                format!("expected mass, margin, strain or rise-time, got {s:?}"),
            )),
        }
    }
}

impl std::fmt::Display for Objective {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Objective::Mass => "mass",
            Objective::Margin => "margin",
            Objective::Strain => "strain",
            Objective::RiseTime => "rise-time",
        })
    }
}

/// One feasible design, at its rest state (the extended end of the stroke), SI.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Design {
    pub disks: u32,
    pub notches: u32,
    pub offset_angle_deg: f64,
    pub notch_diameter_m: f64,
    pub fiber_diameter_m: f64,
    pub disk_thickness_m: f64,
    /// Rest gap d, m.
    pub gap_m: f64,
    /// Rest length N_s d + (N_s + 1) t, m.
    pub length_m: f64,
    /// Memorized (zero-strain) length: `length_m − stroke_m`, m.
    pub memorized_length_m: f64,
    pub stroke_m: f64,
    /// Hot pull at the rest state (the required stroke from the memorized length), N.
    pub force_N: f64,
    /// force_N / F_req − 1.
    pub margin: f64,
    pub fiber_strain: f64,
    /// Hot fibre stress at rest, Pa.
    pub fiber_stress_Pa: f64,
    /// Displacement gain 1/sin α at rest (LGH97 eq. 7).
    pub gain: f64,
    pub fiber_mass_kg: f64,
    /// Fibre segments 2 N_n N_s.
    pub fiber_count: u32,
    /// Notch pitch π D/N_n, m.
    pub notch_pitch_m: f64,
    /// Hot fibre stress above the 172 MPa long-life figure.
    pub short_lived: bool,
    /// Lengths where the hot pull at this stroke equals F_req, for this discrete choice at any
    /// length (Fig. 6 left): the shorter root (None if the force meets F_req down to the shortest
    /// admissible length) and the longer one, m.
    pub force_root_short_m: Option<f64>,
    pub force_root_long_m: Option<f64>,
    /// Largest hot pull of this discrete choice at any length, N, and where, m.
    pub max_force_N: f64,
    pub max_force_length_m: f64,
    /// The feasible length interval around this design (force, strain, stress and envelope), m.
    pub feasible_length_min_m: f64,
    pub feasible_length_max_m: f64,
    /// Closed-form heating-time estimate (with `SearchSpace::speed`), s.
    pub heating_time_estimate_s: Option<f64>,
    /// Simulated rise time, s: filled by the caller ([`SearchOutcome::apply_rise_times`]).
    pub rise_time_s: Option<f64>,
    /// Simulated cooling time (current off at the rise time until the pull is back within 10 % of
    /// its cold value), s; filled by [`transient::speed`].
    pub cooling_time_s: Option<f64>,
}

impl Design {
    /// The discrete choice of this design (for the Fig. 6 curves).
    pub fn choice(&self) -> Choice {
        Choice {
            fiber_diameter: self.fiber_diameter_m,
            disks: self.disks,
            notches: self.notches,
            offset_angle: self.offset_angle_deg.to_radians(),
            notch_diameter: self.notch_diameter_m,
            disk_thickness: self.disk_thickness_m,
        }
    }

    /// The woven geometry at the rest gap with `Memory::FreeStroke(stroke)`, for the simulator.
    pub fn to_geometry(&self) -> Result<Geometry, GeometryError> {
        Ok(Geometry::Woven(Woven::new(
            self.fiber_diameter_m,
            self.disks,
            self.notches,
            self.offset_angle_deg.to_radians(),
            self.notch_diameter_m,
            self.disk_thickness_m,
            self.gap_m,
            Memory::FreeStroke(self.stroke_m),
        )?))
    }
}

/// Counts of the candidates examined and what happened to each (they add up to `candidates`).
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct SearchStats {
    /// Every discrete candidate: notches × disks × angles × notch diameters × fibres (a continuous
    /// angle counts once: its chord is optimised inside the candidate).
    pub candidates: u64,
    /// Rejected with their whole class (disks, angle): no gap fits the envelope length.
    pub rejected_length: u64,
    /// Rejected with their whole class: no admissible gap and chord meets the strain/stress cap.
    pub rejected_strain: u64,
    /// Rejected one by one: notch pitch below the minimum.
    pub rejected_pitch: u64,
    /// Rejected one by one: the class's best hot pull times 2 N_n s is below F (exact bound).
    pub rejected_force: u64,
    /// Rejected one by one: the rise-time lower bound exceeds `max_rise_time`.
    pub rejected_rise_time: u64,
    /// Feasible candidates (every one passed all exact checks).
    pub feasible: u64,
    /// Feasible ones not solved because a lower bound of their objective could not enter the top N.
    pub pruned_by_objective: u64,
    /// Feasible ones whose objective was computed (a root solve for mass and strain; closed form
    /// from the class for margin and rise time).
    pub solved: u64,
}

impl SearchStats {
    /// Adds another search's counts to these.
    pub fn add(&mut self, o: &SearchStats) {
        self.candidates += o.candidates;
        self.rejected_length += o.rejected_length;
        self.rejected_strain += o.rejected_strain;
        self.rejected_pitch += o.rejected_pitch;
        self.rejected_force += o.rejected_force;
        self.rejected_rise_time += o.rejected_rise_time;
        self.feasible += o.feasible;
        self.pruned_by_objective += o.pruned_by_objective;
        self.solved += o.solved;
    }
}

/// Which requirement fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Failing {
    /// The envelope length leaves no room for the stroke (plus the disks).
    Length,
    /// No gap and chord keeps the fibre strain (or stress) under the limit.
    Strain,
    /// The notch pitch is below the minimum for every candidate that fits.
    NotchPitch,
    /// No buildable candidate pulls F.
    Force,
    /// Every candidate that pulls F is slower than `max_rise_time` (lower bound).
    RiseTime,
}

/// What limits the force of the closest candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// The envelope length (the strongest gap is the longest one).
    Length,
    /// The fibre strain limit.
    Strain,
    /// The fibre stress limit.
    Stress,
    /// The peak of F(L) of this choice (Fig. 6): longer or shorter would be weaker.
    Peak,
    /// The least memorized gap.
    MemorizedGap,
}

/// The discrete part of a candidate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Candidate {
    pub disks: u32,
    pub notches: u32,
    /// None for a continuous angle (the closest design, if any, has the optimised one).
    pub offset_angle_deg: Option<f64>,
    pub notch_diameter_m: f64,
    pub fiber_diameter_m: f64,
}

/// Why nothing is feasible: the closest candidate, the requirement it fails and by how much.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Shortfall {
    pub requirement: Failing,
    /// The required value and what the closest candidate achieves, in the requirement's unit
    /// (force N, length m, strain –, pitch m, rise time s).
    pub required: f64,
    pub achieved: f64,
    /// What bounds the closest candidate's force (for `Failing::Force`).
    pub limited_by: Option<Limit>,
    pub candidate: Candidate,
    /// The closest candidate at its strongest point (for `Failing::Force` and `Failing::RiseTime`).
    pub design: Option<Design>,
    /// One sentence for people.
    pub message: String,
}

/// The result of a search.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SearchOutcome {
    /// At most `top` designs, best first.
    pub designs: Vec<Design>,
    /// Candidates examined (= `stats.candidates`, pruned ones included).
    pub evaluated: u64,
    pub stats: SearchStats,
    pub objective: Objective,
    /// Present exactly when no candidate is feasible.
    pub infeasible: Option<Shortfall>,
}

impl SearchOutcome {
    /// Fills `rise_time_s` from a simulator, drops designs slower than `req.max_rise_time`, and
    /// re-ranks by the simulated rise time when the objective is `RiseTime`.
    pub fn apply_rise_times<F: Fn(&Design) -> Option<f64>>(&mut self, req: &Requirement, rise: F) {
        for d in &mut self.designs {
            d.rise_time_s = rise(d);
        }
        if let Some(t) = req.max_rise_time {
            self.designs
                .retain(|d| d.rise_time_s.is_none_or(|r| r <= t));
        }
        if self.objective == Objective::RiseTime {
            self.designs.sort_by(|a, b| {
                let ka = a.rise_time_s.unwrap_or(f64::INFINITY);
                let kb = b.rise_time_s.unwrap_or(f64::INFINITY);
                ka.total_cmp(&kb)
            });
        }
    }
}
