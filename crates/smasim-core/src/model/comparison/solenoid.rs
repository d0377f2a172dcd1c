//! Plunger solenoid, magnetic-circuit model [lit; PHYSICS §6].
//!
//! A coil of N turns carrying i drives flux across the working gap g in series with an equivalent
//! fringe gap g0 (iron path, bushing clearance): B = μ0 N i/(g + g0), saturating at B_sat in the
//! plunger. The pull is the Maxwell stress on the plunger face, F = B² A_p/(2 μ0), i.e.
//! F(g, i) = μ0 A_p (N i)²/(2 (g + g0)²) capped at B_sat² A_p/(2 μ0). The coil's inductance is
//! L = μ0 N² A_p/(g + g0) and its resistance R = ρ_Cu N l_mt/a_w; its speed is the time constant L/R.
//! It starts open: travel x from the start of the stroke S gives the gap g = S − x.

use super::{positive, Comparable, ComparisonError, MU0};
use std::f64::consts::PI;

/// Resistivity of annealed copper at 20 °C, Ω·m.
pub const COPPER_RESISTIVITY: f64 = 1.72e-8;
/// Density of copper, kg/m³.
pub const COPPER_DENSITY: f64 = 8960.0;
/// Density of low-carbon steel (plunger, housing, pole pieces), kg/m³.
pub const IRON_DENSITY: f64 = 7870.0;
/// Saturation (knee) flux density of low-carbon steel, T.
pub const IRON_SATURATION: f64 = 1.6;

/// A cylindrical plunger solenoid: envelope, magnetic circuit, coil and drive, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Solenoid {
    /// Preset name this solenoid was built from (or "custom").
    pub name: String,
    /// Outer diameter of the envelope (iron housing), m.
    pub outer_diameter: f64,
    /// Length of the envelope, m.
    pub length: f64,
    /// Plunger (pole face) diameter d_p, m.
    pub plunger_diameter: f64,
    /// Equivalent fringe gap g0 in series with the working gap, m.
    pub fringe_gap: f64,
    /// Stroke S: the working gap when open, m.
    pub stroke: f64,
    /// Coil turns N.
    pub turns: u32,
    /// Coil current i while actuating, A.
    pub current: f64,
    /// Flux density at which the plunger saturates B_sat, T.
    pub saturation_flux_density: f64,
    /// Bare copper wire diameter d_w, m.
    pub wire_diameter: f64,
    /// Inner diameter of the winding (bobbin bore), m.
    pub coil_inner_diameter: f64,
    /// Outer diameter of the winding, m.
    pub coil_outer_diameter: f64,
    /// Axial length of the winding, m.
    pub coil_length: f64,
    /// Resistivity of the wire, Ω·m.
    pub resistivity: f64,
}

impl Solenoid {
    /// Ku & Salcudean's microgripper solenoid as LGH97 §4.3 estimate it: Ø6 × 13 mm, 0.3 mm stroke.
    ///
    /// Given: envelope Ø6 × 13 mm (LGH97's estimate), "≈ 1 N at 0.3 mm" (< 1 N in LGH97), Ø3 mm
    /// plunger, g0 = 0.05 mm, 166 A-turns (PHYSICS §6): F(0.3 mm) = 0.999 N. Assumed: 0.5 mm iron
    /// housing wall and 1 mm end plates (winding Ø3.5–5 × 11 mm, 0.25 mm bobbin), 0.1 mm copper wire
    /// at 60 % copper fill, so N = 630 and i = 166/630 = 0.2635 A (33.5 A/mm², intermittent duty),
    /// B_sat = 1.6 T (cap 7.20 N, reached below g = 0.080 mm). Derived: R = 18.42 Ω, 4.85 V, 1.28 W,
    /// L = 10.1 mH at the open gap, L/R = 0.55 ms, rise 1.2 ms; mass 2.38 g (1.79 g iron, 0.59 g copper).
    pub fn microgripper() -> Self {
        let turns = 630;
        Solenoid {
            name: "microgripper".into(),
            outer_diameter: 6.0e-3,
            length: 13.0e-3,
            plunger_diameter: 3.0e-3,
            fringe_gap: 0.05e-3,
            stroke: 0.3e-3,
            turns,
            current: 166.0 / turns as f64,
            saturation_flux_density: IRON_SATURATION,
            wire_diameter: 0.1e-3,
            coil_inner_diameter: 3.5e-3,
            coil_outer_diameter: 5.0e-3,
            coil_length: 11.0e-3,
            resistivity: COPPER_RESISTIVITY,
        }
    }

    /// The same design in another envelope D × L: radial sizes ∝ D (so the plunger stays D/2 for the
    /// microgripper), axial sizes ∝ L (winding length, stroke and g0, so the curve keeps its shape in
    /// x/S); the same wire, fill and current (same current density), so N ∝ winding window ∝ D L.
    pub fn scaled(&self, diameter: f64, length: f64) -> Result<Self, ComparisonError> {
        positive("solenoid diameter", diameter)?;
        positive("solenoid length", length)?;
        let kd = diameter / self.outer_diameter;
        let kl = length / self.length;
        let turns = (self.turns as f64 * kd * kl).round();
        if turns < 1.0 {
            return Err(ComparisonError::Envelope(format!(
                "Ø{:.2} × {:.2} mm leaves room for less than one turn",
                diameter * 1e3,
                length * 1e3
            )));
        }
        let s = Solenoid {
            name: format!(
                "{} scaled to Ø{:.1} × {:.1} mm",
                self.name,
                diameter * 1e3,
                length * 1e3
            ),
            outer_diameter: diameter,
            length,
            plunger_diameter: self.plunger_diameter * kd,
            fringe_gap: self.fringe_gap * kl,
            stroke: self.stroke * kl,
            turns: turns as u32,
            current: self.current,
            saturation_flux_density: self.saturation_flux_density,
            wire_diameter: self.wire_diameter,
            coil_inner_diameter: self.coil_inner_diameter * kd,
            coil_outer_diameter: self.coil_outer_diameter * kd,
            coil_length: self.coil_length * kl,
            resistivity: self.resistivity,
        };
        s.check()?;
        Ok(s)
    }

    /// Checks that the parts fit: d_p < d_i < d_o < D, winding + stroke < L, copper fill ≤ 0.9.
    pub fn check(&self) -> Result<(), ComparisonError> {
        for (what, v) in [
            ("outer diameter", self.outer_diameter),
            ("length", self.length),
            ("plunger diameter", self.plunger_diameter),
            ("stroke", self.stroke),
            ("wire diameter", self.wire_diameter),
            ("coil length", self.coil_length),
            ("current", self.current),
            ("saturation flux density", self.saturation_flux_density),
            ("resistivity", self.resistivity),
        ] {
            positive(what, v)?;
        }
        if !(self.fringe_gap.is_finite() && self.fringe_gap > 0.0) {
            return Err(ComparisonError::NotPositive {
                what: "fringe gap",
                value: self.fringe_gap,
            });
        }
        if !(self.plunger_diameter <= self.coil_inner_diameter
            && self.coil_inner_diameter < self.coil_outer_diameter
            && self.coil_outer_diameter < self.outer_diameter)
        {
            return Err(ComparisonError::Envelope(
                "need plunger ≤ coil bore < coil outer diameter < envelope diameter".into(),
            ));
        }
        if self.coil_length + self.stroke >= self.length {
            return Err(ComparisonError::Envelope(
                "winding length plus stroke must be shorter than the envelope".into(),
            ));
        }
        if self.turns == 0 || self.window_fill() > 0.9 {
            return Err(ComparisonError::Envelope(format!(
                "{} turns of {:.3} mm wire fill {:.0} % of the winding window (at most 90 %)",
                self.turns,
                self.wire_diameter * 1e3,
                100.0 * self.window_fill()
            )));
        }
        Ok(())
    }

    /// Pole-face area A_p = π d_p²/4, m².
    pub fn plunger_area(&self) -> f64 {
        PI * self.plunger_diameter * self.plunger_diameter / 4.0
    }

    /// Magnetomotive force N i, A.
    pub fn ampere_turns(&self) -> f64 {
        self.turns as f64 * self.current
    }

    /// Working gap after travel x from the open position, g = S − x (clamped to [0, S]), m.
    pub fn gap_at_travel(&self, travel: f64) -> f64 {
        (self.stroke - travel).clamp(0.0, self.stroke)
    }

    /// Gap flux density B = min(μ0 N i/(g + g0), B_sat), T.
    pub fn flux_density(&self, gap: f64, current: f64) -> f64 {
        let b = MU0 * self.turns as f64 * current.abs() / (gap.max(0.0) + self.fringe_gap);
        b.min(self.saturation_flux_density)
    }

    /// Unsaturated pull F = μ0 A_p (N i)²/(2 (g + g0)²), N [lit, PHYSICS §6].
    pub fn unsaturated_force(&self, gap: f64, current: f64) -> f64 {
        let ni = self.turns as f64 * current;
        let g = gap.max(0.0) + self.fringe_gap;
        MU0 * self.plunger_area() * ni * ni / (2.0 * g * g)
    }

    /// Saturation cap F_sat = B_sat² A_p/(2 μ0), N [lit, PHYSICS §6].
    pub fn saturation_force(&self) -> f64 {
        let b = self.saturation_flux_density;
        b * b * self.plunger_area() / (2.0 * MU0)
    }

    /// Pull at gap g and current i, min(μ0 A_p (N i)²/(2 (g + g0)²), B_sat² A_p/(2 μ0)), N [lit, PHYSICS §6].
    pub fn force(&self, gap: f64, current: f64) -> f64 {
        self.unsaturated_force(gap, current)
            .min(self.saturation_force())
    }

    /// Gap below which the plunger saturates at current i, g_s = μ0 N i/B_sat − g0 (≤ 0: never), m.
    pub fn saturation_gap(&self, current: f64) -> f64 {
        MU0 * self.turns as f64 * current.abs() / self.saturation_flux_density - self.fringe_gap
    }

    /// Closed-form work over the stroke at the set current: with K = μ0 A_p (N i)²/2 and
    /// g_s = clamp(saturation gap, 0, S), W = F_sat g_s + K [1/(g_s + g0) − 1/(S + g0)], J.
    pub fn work_exact(&self) -> f64 {
        let ni = self.ampere_turns();
        let k = MU0 * self.plunger_area() * ni * ni / 2.0;
        let gs = self.saturation_gap(self.current).clamp(0.0, self.stroke);
        let g0 = self.fringe_gap;
        self.saturation_force() * gs + k * (1.0 / (gs + g0) - 1.0 / (self.stroke + g0))
    }

    /// Cross-section of the bare wire a_w = π d_w²/4, m².
    pub fn wire_area(&self) -> f64 {
        PI * self.wire_diameter * self.wire_diameter / 4.0
    }

    /// Mean length of one turn l_mt = π (d_i + d_o)/2, m.
    pub fn mean_turn_length(&self) -> f64 {
        PI * 0.5 * (self.coil_inner_diameter + self.coil_outer_diameter)
    }

    /// Copper fraction of the winding window N a_w / ((d_o − d_i)/2 · l_c).
    pub fn window_fill(&self) -> f64 {
        let window = 0.5 * (self.coil_outer_diameter - self.coil_inner_diameter) * self.coil_length;
        self.turns as f64 * self.wire_area() / window
    }

    /// Coil resistance R = ρ N l_mt/a_w, Ω [lit, PHYSICS §6].
    pub fn resistance(&self) -> f64 {
        self.resistivity * self.turns as f64 * self.mean_turn_length() / self.wire_area()
    }

    /// Copper loss i² R at the set current, W.
    pub fn copper_loss(&self) -> f64 {
        self.current * self.current * self.resistance()
    }

    /// Drive voltage i R, V.
    pub fn voltage(&self) -> f64 {
        self.current * self.resistance()
    }

    /// Current density in the wire i/a_w, A/m².
    pub fn current_density(&self) -> f64 {
        self.current / self.wire_area()
    }

    /// Inductance at gap g, L = μ0 N² A_p/(g + g0), H (gap reluctance only, unsaturated) [lit, PHYSICS §6].
    pub fn inductance(&self, gap: f64) -> f64 {
        let n = self.turns as f64;
        MU0 * n * n * self.plunger_area() / (gap.max(0.0) + self.fringe_gap)
    }

    /// Electrical time constant L/R at the open gap (where the current is switched on), s.
    pub fn time_constant(&self) -> f64 {
        self.inductance(self.stroke) / self.resistance()
    }

    /// Copper mass ρ_Cu N l_mt a_w, kg.
    pub fn copper_mass(&self) -> f64 {
        COPPER_DENSITY * self.turns as f64 * self.mean_turn_length() * self.wire_area()
    }

    /// Iron mass ρ_Fe [π D² L/4 − π (d_o² − d_p²) l_c/4 − A_p S], kg: the envelope is steel except the
    /// winding annulus (copper and bobbin) and the open gap.
    pub fn iron_mass(&self) -> f64 {
        let env = PI * self.outer_diameter.powi(2) / 4.0 * self.length;
        let annulus = PI * (self.coil_outer_diameter.powi(2) - self.plunger_diameter.powi(2)) / 4.0
            * self.coil_length;
        IRON_DENSITY * (env - annulus - self.plunger_area() * self.stroke).max(0.0)
    }
}

impl Comparable for Solenoid {
    fn kind(&self) -> &'static str {
        "solenoid"
    }

    fn name(&self) -> String {
        self.name.clone()
    }

    /// Pull at gap g = S − x and the set current, N.
    fn force_at_travel(&self, travel: f64) -> f64 {
        self.force(self.gap_at_travel(travel), self.current)
    }

    fn stroke(&self) -> f64 {
        self.stroke
    }

    /// Iron + copper, kg (bobbin, insulation and leads left out).
    fn mass(&self) -> f64 {
        self.iron_mass() + self.copper_mass()
    }

    /// Electrical 10–90 % rise 2.2 L/R at the open gap, s (plunger inertia and the back-EMF of its
    /// motion left out).
    fn rise_time(&self) -> Option<f64> {
        Some(2.2 * self.time_constant())
    }

    /// Copper loss i² R, W.
    fn input_power(&self) -> Option<f64> {
        Some(self.copper_loss())
    }
}
