//! LGH97 Fig. 6: the hot force of one discrete choice at a given stroke against the actuator length
//! (with its two roots F(L) = F_req) and against the number of disks.

use super::kernel::{self, Hot, MIN_MEMORIZED_GAP};
use super::{invalid, DesignError};
use crate::model::actuator::ActuatorSpec;
use crate::model::constitutive::Constitutive;
use crate::model::geometry::{Geometry, Memory, Woven};
use crate::model::material::Material;
use std::f64::consts::PI;

/// The discrete part of a woven design (everything but the gap), SI.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Choice {
    /// Fibre diameter d_f, m.
    pub fiber_diameter: f64,
    /// Disks N_s + 1.
    pub disks: u32,
    /// Notches per disk N_n.
    pub notches: u32,
    /// Offset angle β, rad.
    pub offset_angle: f64,
    /// Notch-circle diameter D, m.
    pub notch_diameter: f64,
    /// Disk thickness t, m.
    pub disk_thickness: f64,
}

impl Choice {
    /// Chord c = D sin(β/2), m [PHYSICS §4].
    pub fn chord(&self) -> f64 {
        self.notch_diameter * (0.5 * self.offset_angle).sin()
    }

    /// Cells N_s = disks − 1.
    pub fn cells(&self) -> u32 {
        self.disks.saturating_sub(1)
    }

    /// Length at rest gap d: L = N_s d + (N_s + 1) t, m [PHYSICS §4].
    pub fn length_at_gap(&self, gap: f64) -> f64 {
        self.cells() as f64 * gap + self.disks as f64 * self.disk_thickness
    }

    /// Rest gap at length L: d = (L − (N_s + 1) t)/N_s, m [PHYSICS §4].
    pub fn gap_at_length(&self, length: f64) -> f64 {
        (length - self.disks as f64 * self.disk_thickness) / self.cells() as f64
    }

    /// Shortest rest length at which a stroke S leaves a memorized gap: (N_s + 1) t + S, m.
    pub fn min_length(&self, stroke: f64) -> f64 {
        self.disks as f64 * self.disk_thickness + stroke
    }

    /// Force per unit hot pull ψ: 2 N_n s, m² [PHYSICS §4].
    pub fn force_factor(&self) -> f64 {
        2.0 * self.notches as f64 * PI * self.fiber_diameter * self.fiber_diameter / 4.0
    }

    /// The design at rest length L whose fibres are memorized at L − S.
    pub fn woven(&self, stroke: f64, length: f64) -> Result<Woven, DesignError> {
        self.validate()?;
        Ok(Woven::new(
            self.fiber_diameter,
            self.disks,
            self.notches,
            self.offset_angle,
            self.notch_diameter,
            self.disk_thickness,
            self.gap_at_length(length),
            Memory::FreeStroke(stroke),
        )?)
    }

    fn validate(&self) -> Result<(), DesignError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(self.fiber_diameter) {
            return Err(invalid("fiber_diameter", "must be > 0 m"));
        }
        if self.disks < 2 {
            return Err(invalid("disks", "at least 2 disks make a cell"));
        }
        if self.notches < 1 {
            return Err(invalid("notches", "at least 1 notch"));
        }
        if !(self.offset_angle.is_finite() && (0.0..=PI).contains(&self.offset_angle)) {
            return Err(invalid("offset_angle", "must be in [0, π] rad"));
        }
        if !pos(self.notch_diameter) {
            return Err(invalid("notch_diameter", "must be > 0 m"));
        }
        if !(self.disk_thickness.is_finite() && self.disk_thickness >= 0.0) {
            return Err(invalid("disk_thickness", "must be ≥ 0 m"));
        }
        Ok(())
    }
}

/// The hot state of one design at its rest length (the stroke from its memorized length), SI.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StrokeForce {
    pub length_m: f64,
    pub gap_m: f64,
    pub disks: u32,
    pub force_N: f64,
    pub fiber_strain: f64,
    pub fiber_stress_Pa: f64,
    pub gain: f64,
}

/// Hot pull of the design at rest length L memorized at L − S, F = 2 N_n sin α SS(ε, 0) s, through
/// `ActuatorSpec::mechanics` with ξ = 0 [PHYSICS §4, §8 "max force"], N.
pub fn force_at_stroke(
    material: &Material,
    choice: &Choice,
    stroke: f64,
    length: f64,
) -> Result<StrokeForce, DesignError> {
    let law = Constitutive::new(material);
    let woven = choice.woven(stroke, length)?;
    let gap = woven.rest_gap;
    let spec = ActuatorSpec {
        geometry: Geometry::Woven(woven),
        paths: 1,
        springs: None,
    };
    let m = spec.mechanics(&law, length, 0.0);
    Ok(StrokeForce {
        length_m: length,
        gap_m: gap,
        disks: choice.disks,
        force_N: m.force,
        fiber_strain: m.kin.strain,
        fiber_stress_Pa: m.stress,
        gain: 1.0 / m.kin.sin_alpha,
    })
}

/// Fig. 6 (left): hot pull at stroke S against the rest length, at each of `lengths` that leaves a
/// memorized gap (the others are skipped), N.
pub fn force_vs_length(
    material: &Material,
    choice: &Choice,
    stroke: f64,
    lengths: &[f64],
) -> Result<Vec<StrokeForce>, DesignError> {
    choice.validate()?;
    let l_min = choice.min_length(stroke);
    lengths
        .iter()
        .filter(|&&l| l.is_finite() && l > l_min)
        .map(|&l| force_at_stroke(material, choice, stroke, l))
        .collect()
}

/// Fig. 6 (right): hot pull at stroke S and fixed rest length L against the number of disks (the
/// choice's own `disks` is replaced); counts that leave no memorized gap are skipped, N.
pub fn force_vs_disks(
    material: &Material,
    choice: &Choice,
    stroke: f64,
    length: f64,
    disks: std::ops::RangeInclusive<u32>,
) -> Result<Vec<StrokeForce>, DesignError> {
    let mut out = Vec::new();
    for n in disks {
        let c = Choice {
            disks: n,
            ..*choice
        };
        c.validate()?;
        if length > c.min_length(stroke) {
            out.push(force_at_stroke(material, &c, stroke, length)?);
        }
    }
    Ok(out)
}

/// The two lengths where one discrete choice pulls F_req at stroke S (LGH97 Fig. 6 left), with the
/// peak between them, SI. Not limited by an envelope.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LengthRoots {
    /// Largest hot pull at any length, N, and the rest length where it occurs, m.
    pub max_force_N: f64,
    pub max_force_length_m: f64,
    /// Root on the rising side; None if the force is ≥ F_req down to the shortest length (or the
    /// peak is below F_req), m.
    pub shorter_m: Option<f64>,
    /// Root on the falling side; None if the peak is below F_req, m.
    pub longer_m: Option<f64>,
    /// Shortest admissible rest length (a memorized gap of 1 nm), m.
    pub min_length_m: f64,
}

/// Both roots of F(L) = F_req for one discrete choice at stroke S: the peak from dF/dL = 0, then
/// Brent's method on each monotone side [LGH97 §4.1 "two lengths"; PHYSICS §4].
pub fn length_roots(
    material: &Material,
    choice: &Choice,
    stroke: f64,
    force: f64,
) -> Result<LengthRoots, DesignError> {
    choice.validate()?;
    if !(stroke.is_finite() && stroke > 0.0) {
        return Err(invalid("stroke", "must be > 0 m"));
    }
    if !(force.is_finite() && force > 0.0) {
        return Err(invalid("force", "must be > 0 N"));
    }
    let hot = Hot::new(Constitutive::new(material));
    let k = choice.force_factor();
    let r = roots_in_gap(
        &hot,
        k,
        choice.chord(),
        stroke / choice.cells() as f64,
        0.0,
        force,
    );
    Ok(LengthRoots {
        max_force_N: r.max_force,
        max_force_length_m: choice.length_at_gap(r.d_max_force),
        shorter_m: r.short.map(|d| choice.length_at_gap(d)),
        longer_m: r.long.map(|d| choice.length_at_gap(d)),
        min_length_m: choice.length_at_gap(r.d_lo),
    })
}

/// Roots of K ψ(d, c) = F in the gap (kernel units).
pub(crate) struct GapRoots {
    pub d_lo: f64,
    pub max_force: f64,
    pub d_max_force: f64,
    pub short: Option<f64>,
    pub long: Option<f64>,
}

/// Peak and both roots of K ψ(·, c) = F over d > δ + g_min (fact 2 of the kernel).
pub(crate) fn roots_in_gap(
    hot: &Hot,
    k: f64,
    c: f64,
    delta: f64,
    min_memorized_gap: f64,
    force: f64,
) -> GapRoots {
    let d_lo = delta + min_memorized_gap.max(MIN_MEMORIZED_GAP);
    let d_star = kernel::psi_argmax(hot, c, delta, d_lo);
    let f = |d: f64| k * kernel::psi(hot, d, c, delta);
    let f_max = f(d_star);
    let (mut short, mut long) = (None, None);
    if f_max >= force {
        let g = |d: f64| f(d) - force;
        if g(d_lo) < 0.0 {
            short = Some(kernel::crossing(g, d_lo, d_star));
        }
        let mut hi = 2.0 * d_star;
        for _ in 0..200 {
            if g(hi) < 0.0 {
                break;
            }
            hi *= 2.0;
        }
        if g(hi) < 0.0 {
            long = Some(kernel::crossing(g, d_star, hi));
        }
    }
    GapRoots {
        d_lo,
        max_force: f_max,
        d_max_force: d_star,
        short,
        long,
    }
}
