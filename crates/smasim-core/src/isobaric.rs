//! The isobaric response without a clock: a fibre under a constant stress σ whose temperature is
//! prescribed along a path T₀, T₁, …, linear between the points. Without thermal lag the model is
//! rate-independent [PHYSICS §2, §3.6], so the strain at each point follows algebraically:
//!
//! - ξ is the return-point-memory law's fraction for the path so far ([`ReturnMemory`], the operator
//!   the integrator steers its ξ to), starting on the major cooling branch at T₀ as a run does;
//! - along each monotone piece ξ is monotone, so the transformation strain's rate law
//!   ε̇_t = H(σ) ξ̇₊ + (ε_t/ξ) ξ̇₋ (σ̇ = 0) integrates exactly: ε_t += H Δξ while martensite forms,
//!   ε_t ← ε_t ξ₁/ξ₀ while it reverts;
//! - the strain is the law's at (σ, ξ, ε_t) ([`Constitutive::strain_with`]).
//!
//! This is what `simulate` computes for the same rig with `[drive] source = "temperature"` and a dead
//! weight, to its integration tolerance (the tests compare the two), at a small fraction of the cost:
//! an isobaric fit evaluates it hundreds of times.

use crate::model::constitutive::{Constitutive, Sublayers};
use crate::model::material::Material;
use crate::model::phase::{Kinetics, KineticsKind, ReturnMemory};
use crate::{Error, Result};

/// Strain ε_k (–) at each point of a prescribed temperature path `temperatures` (K) under a constant
/// tensile stress `stress` (Pa), for a material, kinetic law and stress–strain law [module doc].
pub fn strain_path(
    material: &Material,
    kinetics: KineticsKind,
    sublayers: Sublayers,
    stress: f64,
    temperatures: &[f64],
) -> Result<Vec<f64>> {
    material.validate()?;
    if !(stress.is_finite() && stress > 0.0) {
        return Err(Error::Input(format!(
            "an isobaric path needs a positive finite stress, not {stress} Pa"
        )));
    }
    if let Some(t) = temperatures.iter().find(|t| !(t.is_finite() && **t > 0.0)) {
        return Err(Error::Input(format!(
            "an isobaric path needs positive finite temperatures, not {t} K"
        )));
    }
    let Some(&t0) = temperatures.first() else {
        return Ok(Vec::new());
    };
    let kin = Kinetics::new(kinetics, material);
    let law = Constitutive::with_sublayers(material, sublayers);
    let (u_a, u_m) = material.effective_temperatures(t0, stress);
    let mut xi = kin.cooling_branch(u_m);
    let mut memory = ReturnMemory::new(&kin, u_a, u_m, xi);
    // the martensite present at the start formed under this stress [PHYSICS §3.6]
    let mut eps_t = law.formed_strain(stress, xi);
    let h = law.orientation(stress).0;
    let mut out = Vec::with_capacity(temperatures.len());
    out.push(law.strain_with(stress, xi, eps_t));
    for &t in &temperatures[1..] {
        let (u_a, u_m) = material.effective_temperatures(t, stress);
        memory.observe(&kin, u_a, u_m, memory.fraction());
        let next = memory.fraction();
        if next > xi {
            eps_t += h * (next - xi);
        } else if next < xi {
            eps_t = if xi > 0.0 { eps_t * next / xi } else { 0.0 };
        }
        xi = next;
        out.push(law.strain_with(stress, xi, eps_t));
    }
    Ok(out)
}
