//! The quasi-static force balance F_actuator(L) = F_load(L) [PHYSICS §5], solved for the length L
//! by safeguarded Newton on the analytic tangent stiffness (which the rate coupling needs anyway).

use super::System;
use crate::error::{Error, Result};
use crate::model::actuator::Mechanics;
use crate::model::load::Load;

/// Largest fibre strain the balance may reach before the load is declared too heavy.
const STRAIN_LIMIT: f64 = 0.2;

/// The solved balance at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Equilibrium {
    /// Length of the driven actuator, m.
    pub length: f64,
    /// dG/dL of the residual G = F₁ − F_load (N/m); 0 for a blocked output.
    pub stiffness: f64,
    /// How the length responds to the fractions: dL/dt = −(∂G/∂ξ₁ ξ̇₁ + ∂G/∂ξ₂ ξ̇₂)/G_L.
    pub(crate) dg_dxi: [f64; 2],
    /// ∂G/∂ξ as martensite reverts (differs from `dg_dxi` for the transformation-strain law).
    pub(crate) dg_dxi_reverse: [f64; 2],
    pub(crate) units: [Option<Mechanics>; 2],
    /// The residual G = F₁ − F_load at this length, N (0 when solved; the net pull on a moving mass).
    pub residual: f64,
}

impl Equilibrium {
    /// Mechanics of unit k (0: driven actuator, 1: antagonist).
    pub fn unit(&self, k: usize) -> Option<&Mechanics> {
        self.units.get(k).and_then(|m| m.as_ref())
    }
}

impl System {
    /// Residual G(L) = F₁(L, ξ₁) − F_load(L) and its slope, with both units' mechanics.
    fn residual(&self, length: f64, xi1: f64, xi2: f64) -> (f64, f64, [Option<Mechanics>; 2]) {
        let u1 = &self.units[0];
        let m1 = u1
            .spec
            .mechanics_with_chord(&self.law, length, xi1, self.eps_t[0], u1.chord);
        match self.load {
            Load::Antagonist => {
                let u2 = &self.units[1];
                let m2 = u2.spec.mechanics_with_chord(
                    &self.law,
                    self.total_length - length,
                    xi2,
                    self.eps_t[1],
                    u2.chord,
                );
                (
                    m1.force - m2.force,
                    m1.dforce_dlength + m2.dforce_dlength,
                    [Some(m1), Some(m2)],
                )
            }
            _ => {
                let (f, df) = self.load.tension(length, u1.rest_length);
                (m1.force - f, m1.dforce_dlength - df, [Some(m1), None])
            }
        }
    }

    /// Admissible interval of the driven actuator's length.
    fn bracket_limits(&self) -> (f64, f64) {
        let g1 = &self.units[0].spec.geometry;
        let lo1 = g1.min_length();
        let hi1 = g1.length_at_strain(STRAIN_LIMIT);
        if let (Load::Antagonist, Some(u2)) = (&self.load, self.units.get(1)) {
            let g2 = &u2.spec.geometry;
            let lo = lo1.max(self.total_length - g2.length_at_strain(STRAIN_LIMIT));
            let hi = hi1.min(self.total_length - g2.min_length());
            (lo, hi)
        } else {
            (lo1, hi1)
        }
    }

    /// The error when no length keeps both actuators within their limits (an antagonist pair that
    /// cannot be assembled: one would be stretched beyond 20 % or the other closed up).
    fn no_admissible_length(&self, lo: f64, hi: f64) -> Error {
        Error::Run(format!(
            "no admissible length at t = {:.6} s: the pair's lengths cannot both stay within their limits (the driven actuator would need {:.4} mm to {:.4} mm)",
            self.now,
            lo * 1e3,
            hi * 1e3
        ))
    }

    /// Solves the balance at fractions (ξ₁, ξ₂), warm-started from the last solution.
    pub fn equilibrium(&mut self, xi1: f64, xi2: f64) -> Result<Equilibrium> {
        // the balance depends on the fractions alone: the last one solved serves again as it is
        // (the end of every accepted step is solved twice: its last stage and its probe)
        if let Some((a, b, e, eq)) = self.last_balance {
            if a.to_bits() == xi1.to_bits()
                && b.to_bits() == xi2.to_bits()
                && e[0].to_bits() == self.eps_t[0].to_bits()
                && e[1].to_bits() == self.eps_t[1].to_bits()
            {
                return Ok(eq);
            }
        }
        let eq = self.solve_equilibrium(xi1, xi2)?;
        self.last_balance = Some((xi1, xi2, self.eps_t, eq));
        Ok(eq)
    }

    fn solve_equilibrium(&mut self, xi1: f64, xi2: f64) -> Result<Equilibrium> {
        if matches!(self.load, Load::Blocked) {
            let u1 = &self.units[0];
            let m1 = u1.spec.mechanics_with_chord(
                &self.law,
                u1.rest_length,
                xi1,
                self.eps_t[0],
                u1.chord,
            );
            return Ok(Equilibrium {
                length: u1.rest_length,
                stiffness: 0.0,
                dg_dxi: [m1.dforce_dxi, 0.0],
                dg_dxi_reverse: [m1.dforce_dxi_reverse, 0.0],
                units: [Some(m1), None],
                residual: 0.0,
            });
        }
        let (lo0, hi0) = self.bracket_limits();
        // NaN bounds fail this too
        if lo0.partial_cmp(&hi0) != Some(std::cmp::Ordering::Less) {
            return Err(self.no_admissible_length(lo0, hi0));
        }
        let (mut lo, mut hi) = (lo0, hi0);
        let scale = hi0 - lo0;
        let xtol = 1e-14 * hi0.abs().max(scale);
        let mut x = self.guess.clamp(lo, hi);
        let (mut g, mut dg, mut mech) = self.residual(x, xi1, xi2);
        let mut iterations = 0;
        loop {
            iterations += 1;
            if g > 0.0 {
                hi = x;
            } else {
                lo = x;
            }
            let force_scale = mech[0].map(|m| m.force.abs()).unwrap_or(0.0) + 1e-9;
            if g.abs() <= 1e-12 * force_scale && dg > 0.0 {
                break;
            }
            if hi - lo <= xtol {
                break;
            }
            let newton = if dg > 0.0 { x - g / dg } else { f64::NAN };
            let next = if newton.is_finite() && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - x).abs() <= xtol {
                x = next;
                (g, dg, mech) = self.residual(x, xi1, xi2);
                break;
            }
            x = next;
            (g, dg, mech) = self.residual(x, xi1, xi2);
            if iterations > 200 {
                return Err(Error::Run(format!(
                    "force balance did not converge at t = {:.6} s",
                    self.now
                )));
            }
        }
        // the bracket never moved off an end: no equilibrium inside the admissible range
        if (x - hi0).abs() <= xtol && g < 0.0 {
            return Err(Error::Run(format!(
                "equilibrium lost at t = {:.6} s: the load stretches the fibres beyond {:.0} % strain",
                self.now,
                STRAIN_LIMIT * 100.0
            )));
        }
        if (x - lo0).abs() <= xtol && g > 0.0 {
            return Err(Error::Run(format!(
                "equilibrium lost at t = {:.6} s: even at its shortest length the actuator pulls harder than the load holds it (the load pushes, or disks touch)",
                self.now
            )));
        }
        if dg < 0.0 {
            return Err(Error::Run(format!(
                "equilibrium lost at t = {:.6} s: the load is stiffer than the actuator (tangent stiffness {:.3e} N/m < 0, snap-through)",
                self.now, dg
            )));
        }
        self.guess = x;
        let m1 = mech[0].expect("unit 0");
        let (dg_dxi, dg_dxi_reverse) = match (&self.load, mech[1]) {
            (Load::Antagonist, Some(m2)) => (
                [m1.dforce_dxi, -m2.dforce_dxi],
                [m1.dforce_dxi_reverse, -m2.dforce_dxi_reverse],
            ),
            _ => ([m1.dforce_dxi, 0.0], [m1.dforce_dxi_reverse, 0.0]),
        };
        Ok(Equilibrium {
            length: x,
            stiffness: dg,
            dg_dxi,
            dg_dxi_reverse,
            units: mech,
            residual: g,
        })
    }

    /// The mechanics at a given length (a mass on the output: no balance is solved); the
    /// admissible interval is still enforced [PHYSICS §5].
    pub(crate) fn mechanics_at(&self, length: f64, xi1: f64, xi2: f64) -> Result<Equilibrium> {
        let (lo, hi) = self.bracket_limits();
        if !(length > lo && length < hi) {
            return Err(Error::Run(format!(
                "the moving output left the admissible lengths at t = {:.6} s (L = {:.4} mm, range {:.4}–{:.4} mm)",
                self.now,
                length * 1e3,
                lo * 1e3,
                hi * 1e3
            )));
        }
        let (g, _, mech) = self.residual(length, xi1, xi2);
        Ok(Equilibrium {
            length,
            // no constraint: dL/dt is the state's velocity, not implied by the fractions
            stiffness: 0.0,
            dg_dxi: [0.0, 0.0],
            dg_dxi_reverse: [0.0, 0.0],
            units: mech,
            residual: g,
        })
    }

    /// Fails when the balance has more than one solution at the initial fractions (snap-through).
    pub(crate) fn check_unique_equilibrium(&self, xi1: f64, xi2: f64) -> Result<()> {
        if matches!(self.load, Load::Blocked) {
            return Ok(());
        }
        let (lo, hi) = self.bracket_limits();
        if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
            return Err(self.no_admissible_length(lo, hi));
        }
        let n = 400;
        let mut roots = Vec::new();
        let mut prev: Option<(f64, f64)> = None;
        for k in 0..=n {
            let x = lo + (hi - lo) * k as f64 / n as f64;
            let g = self.residual(x, xi1, xi2).0;
            if let Some((xp, gp)) = prev {
                if (gp <= 0.0 && g > 0.0) || (gp > 0.0 && g <= 0.0) {
                    roots.push(0.5 * (xp + x));
                }
            }
            prev = Some((x, g));
        }
        if roots.is_empty() {
            let g_lo = self.residual(lo, xi1, xi2).0;
            return Err(Error::Run(if g_lo > 0.0 {
                "no equilibrium at t = 0: even at its shortest length the actuator pulls harder than the load holds it (the load pushes, or disks touch)".to_string()
            } else {
                format!(
                    "no equilibrium at t = 0: the load stretches the fibres beyond {:.0} % strain",
                    STRAIN_LIMIT * 100.0
                )
            }));
        }
        if roots.len() > 1 {
            let list: Vec<String> = roots.iter().map(|r| format!("{:.4} mm", r * 1e3)).collect();
            return Err(Error::Run(format!(
                "the force balance has {} equilibria at t = 0 (near lengths {}): the load's negative stiffness makes the actuator snap through",
                roots.len(),
                list.join(", ")
            )));
        }
        Ok(())
    }
}
