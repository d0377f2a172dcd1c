//! One SMA actuator: geometry + material + electrical wiring + internal preload springs.
//! Maps (length, ξ, T) to pull, stress, resistance and heat, all SI.

use crate::error::{check, Invalid};
use crate::model::constitutive::{Constitutive, StressState};
use crate::model::geometry::{Geometry, Kinematics, Wire, Woven};
use crate::model::load::CellSprings;
use crate::model::material::Material;
use crate::units::Dimension;
use std::f64::consts::PI;

/// The physical description of one actuator.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorSpec {
    pub geometry: Geometry,
    /// Parallel electrical paths P: a terminal current I gives I/P in every fibre.
    pub paths: u32,
    /// Preload springs inside the cells (woven only).
    pub springs: Option<CellSprings>,
}

/// Mechanical state of an actuator at one length and fraction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mechanics {
    pub kin: Kinematics,
    /// Fibre stress σ, Pa.
    pub stress: f64,
    /// ∂σ/∂ε, Pa.
    pub dstress_dstrain: f64,
    /// ∂σ/∂ξ as martensite forms, Pa (with the transformation strain it carries, PHYSICS §3.6).
    pub dstress_dxi: f64,
    /// ∂σ/∂ξ as martensite reverts, Pa (equal to `dstress_dxi` for the sublayer laws).
    pub dstress_dxi_reverse: f64,
    /// Net pull on the output F = g σ − F_springs, N.
    pub force: f64,
    /// ∂F/∂L at fixed ξ, N/m.
    pub dforce_dlength: f64,
    /// ∂F/∂ξ at fixed L as martensite forms, N.
    pub dforce_dxi: f64,
    /// ∂F/∂ξ at fixed L as martensite reverts, N.
    pub dforce_dxi_reverse: f64,
}

impl ActuatorSpec {
    /// Fibre segments in series in one electrical path: fibre_count / P.
    pub fn fibers_per_path(&self) -> f64 {
        self.geometry.fiber_count() as f64 / self.paths as f64
    }

    /// Force balance quantities at length L and fraction ξ [PHYSICS §4]:
    /// F = g(L) SS(ε(L), ξ) − F_p(L), with F_p = max(P + k (d_rest − d), 0) for cell springs.
    #[inline]
    pub fn mechanics(&self, law: &Constitutive, length: f64, xi: f64) -> Mechanics {
        let kin = self.geometry.kinematics(length);
        self.mechanics_of(length, kin, law.stress(kin.strain, xi))
    }

    /// [`ActuatorSpec::mechanics`] at a state carrying the transformation strain ε_t (the
    /// transformation-strain law's state, PHYSICS §3.6; the sublayer laws ignore it).
    #[inline]
    pub fn mechanics_with(
        &self,
        law: &Constitutive,
        length: f64,
        xi: f64,
        eps_t: f64,
    ) -> Mechanics {
        self.mechanics_with_chord(law, length, xi, eps_t, self.geometry.chord())
    }

    /// [`ActuatorSpec::mechanics_with`] with the geometry's chord given (`self.geometry.chord()`,
    /// computed once per run by the simulator: the sine was an eighth of a run's cost).
    #[inline]
    pub fn mechanics_with_chord(
        &self,
        law: &Constitutive,
        length: f64,
        xi: f64,
        eps_t: f64,
        chord: f64,
    ) -> Mechanics {
        let kin = self.geometry.kinematics_with_chord(length, chord);
        self.mechanics_of(length, kin, law.stress_with(kin.strain, xi, eps_t))
    }

    #[inline]
    fn mechanics_of(&self, length: f64, kin: Kinematics, ss: StressState) -> Mechanics {
        let mut force = kin.force_factor * ss.stress;
        let mut dforce = kin.dfactor_dlength * ss.stress
            + kin.force_factor * ss.dstress_dstrain * kin.dstrain_dlength;
        if let (Some(sp), Geometry::Woven(w)) = (&self.springs, &self.geometry) {
            let dgap = w.rest_gap - w.gap(length);
            let push = sp.preload + sp.stiffness * dgap;
            if push > 0.0 {
                force -= push;
                // d(push)/dL = −k/N_s
                dforce += sp.stiffness / w.cells() as f64;
            }
        }
        Mechanics {
            kin,
            stress: ss.stress,
            dstress_dstrain: ss.dstress_dstrain,
            dstress_dxi: ss.dstress_dxi,
            dstress_dxi_reverse: ss.dstress_dxi_reverse,
            force,
            dforce_dlength: dforce,
            dforce_dxi: kin.force_factor * ss.dstress_dxi,
            dforce_dxi_reverse: kin.force_factor * ss.dstress_dxi_reverse,
        }
    }

    /// Resistance of one fibre segment R = ρ_e(ξ, T) l_A (1 + ε)² / s, Ω (constant volume) [PHYSICS §1].
    #[inline]
    pub fn fiber_resistance(&self, m: &Material, xi: f64, temperature: f64, strain: f64) -> f64 {
        self.fiber_resistance_oriented(m, xi, temperature, strain, 0.0)
    }

    /// [`ActuatorSpec::fiber_resistance`] with the martensite's detwinned share d ∈ [0, 1]
    /// (ρ_e from [`Material::resistivity_oriented`]), Ω [PHYSICS §1].
    #[inline]
    pub fn fiber_resistance_oriented(
        &self,
        m: &Material,
        xi: f64,
        temperature: f64,
        strain: f64,
        detwinned: f64,
    ) -> f64 {
        let stretch = (1.0 + strain.max(0.0)).powi(2);
        let rho = if detwinned > 0.0 {
            m.resistivity_oriented(xi, temperature, detwinned)
        } else {
            m.resistivity(xi, temperature)
        };
        rho * self.geometry.memorized_fiber_length() * stretch / self.geometry.fiber_area()
    }

    /// Terminal resistance: (fibres per path) R_fibre / P, Ω.
    pub fn terminal_resistance(&self, fiber_resistance: f64) -> f64 {
        fiber_resistance * self.fibers_per_path() / self.paths as f64
    }

    /// Mass of one fibre segment m = ρ s l_A, kg.
    pub fn fiber_segment_mass(&self, m: &Material) -> f64 {
        m.density * self.geometry.fiber_area() * self.geometry.memorized_fiber_length()
    }

    /// Cooling surface of one stretched segment at constant volume, π d_f l_A √(1 + ε), m².
    #[inline]
    pub fn fiber_surface(&self, strain: f64) -> f64 {
        PI * self.geometry.fiber_diameter()
            * self.geometry.memorized_fiber_length()
            * (1.0 + strain.max(0.0)).sqrt()
    }
}

/// The divisors of n, ascending.
pub fn divisors(n: u32) -> Vec<u32> {
    let mut small = Vec::new();
    let mut large = Vec::new();
    let mut d = 1u32;
    while (d as u64) * (d as u64) <= n as u64 {
        if n.is_multiple_of(d) {
            small.push(d);
            if d != n / d {
                large.push(n / d);
            }
        }
        d += 1;
    }
    small.extend(large.into_iter().rev());
    small
}

impl ActuatorSpec {
    /// Checks the actuator (fields named as in the `[actuator]` table; `paths` is
    /// `[electrical] paths`): positive diameters and lengths, at least 2 disks and notches, an
    /// offset angle in (0, 180°], a non-negative disk thickness, a positive memorized length,
    /// non-negative cell springs, and a number of parallel paths that divides the fibres.
    pub fn validate(&self) -> Result<(), Invalid> {
        match &self.geometry {
            Geometry::Woven(w) => validate_woven(w)?,
            Geometry::Wire(w) => validate_wire(w)?,
        }
        if let Some(s) = &self.springs {
            validate_springs(s)?;
        }
        self.validate_paths()
    }

    /// Refuses a number of parallel paths that does not divide the fibres, listing the divisors.
    fn validate_paths(&self) -> Result<(), Invalid> {
        let n = self.geometry.fiber_count();
        let paths = self.paths;
        if paths == 0 || !n.is_multiple_of(paths) {
            let detail = match &self.geometry {
                Geometry::Woven(w) => format!(
                    "2 × {} notches × {} cells = {n} fibres",
                    w.notches,
                    w.cells()
                ),
                Geometry::Wire(w) => format!("{} wires", w.count),
            };
            let divisors = divisors(n);
            let shown: Vec<String> = divisors.iter().take(16).map(|d| d.to_string()).collect();
            let more = if divisors.len() > 16 { ", ..." } else { "" };
            return Err(Invalid::message(
                P,
                "paths",
                None,
                paths as f64,
                format!(
                    "{paths} parallel paths do not divide the fibres evenly ({detail}); choose a divisor of {n}: {}{more}",
                    shown.join(", ")
                ),
            ));
        }
        Ok(())
    }
}

/// The table the actuator's fields are named in.
const P: &str = "actuator";

/// The woven geometry's fields: positive finite diameters, gap and memorized length, at least 2
/// disks and notches, an offset angle in (0, 180°] and a finite non-negative disk thickness.
fn validate_woven(w: &Woven) -> Result<(), Invalid> {
    use Dimension::{Angle, Dimensionless, Length};
    check::positive(P, "fiber_diameter", w.fiber_diameter, Length)?;
    if w.disks < 2 {
        return Err(Invalid::expected(
            P,
            "disks",
            w.disks as f64,
            Dimensionless,
            "an integer >= 2",
        ));
    }
    if w.notches < 2 {
        return Err(Invalid::expected(
            P,
            "notches",
            w.notches as f64,
            Dimensionless,
            "an integer >= 2",
        ));
    }
    if !(w.offset_angle > 0.0 && w.offset_angle <= PI) {
        return Err(Invalid::expected(
            P,
            "offset_angle",
            w.offset_angle,
            Angle,
            "an angle in (0, 180 deg]",
        ));
    }
    check::positive(P, "notch_diameter", w.notch_diameter, Length)?;
    check::non_negative(P, "disk_thickness", w.disk_thickness, Length)?;
    check::finite(P, "disk_thickness", w.disk_thickness, Length)?;
    check::positive(P, "gap", w.rest_gap, Length)?;
    check::positive(P, "prestrain", w.memorized_fiber_length, Length)?;
    for (f, v) in [
        ("fiber_diameter", w.fiber_diameter),
        ("notch_diameter", w.notch_diameter),
        ("gap", w.rest_gap),
        ("prestrain", w.memorized_fiber_length),
    ] {
        check::finite(P, f, v, Length)?;
    }
    Ok(())
}

/// The wire bundle's fields: a positive finite diameter, rest and memorized length, and at least
/// one wire.
fn validate_wire(w: &Wire) -> Result<(), Invalid> {
    use Dimension::{Dimensionless, Length};
    check::positive(P, "diameter", w.diameter, Length)?;
    check::finite(P, "diameter", w.diameter, Length)?;
    if w.count < 1 {
        return Err(Invalid::expected(
            P,
            "count",
            0.0,
            Dimensionless,
            "an integer >= 1",
        ));
    }
    check::positive(P, "length", w.rest_length, Length)?;
    check::finite(P, "length", w.rest_length, Length)?;
    check::positive(P, "prestrain", w.memorized_length, Length)?;
    check::finite(P, "prestrain", w.memorized_length, Length)?;
    Ok(())
}

/// The cell springs: a finite non-negative stiffness and preload.
fn validate_springs(s: &CellSprings) -> Result<(), Invalid> {
    use Dimension::{Force, Stiffness};
    check::non_negative(P, "spring_stiffness", s.stiffness, Stiffness)?;
    check::finite(P, "spring_stiffness", s.stiffness, Stiffness)?;
    check::non_negative(P, "spring_preload", s.preload, Force)?;
    check::finite(P, "spring_preload", s.preload, Force)?;
    Ok(())
}
