//! One SMA actuator: geometry + material + electrical wiring + internal preload springs.
//! Maps (length, ξ, T) to pull, stress, resistance and heat, all SI.

use crate::model::constitutive::Constitutive;
use crate::model::geometry::{Geometry, Kinematics};
use crate::model::load::CellSprings;
use crate::model::material::Material;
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
    /// ∂σ/∂ξ, Pa.
    pub dstress_dxi: f64,
    /// Net pull on the output F = g σ − F_springs, N.
    pub force: f64,
    /// ∂F/∂L at fixed ξ, N/m.
    pub dforce_dlength: f64,
    /// ∂F/∂ξ at fixed L, N.
    pub dforce_dxi: f64,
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
        let ss = law.stress(kin.strain, xi);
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
            force,
            dforce_dlength: dforce,
            dforce_dxi: kin.force_factor * ss.dstress_dxi,
        }
    }

    /// Resistance of one fibre segment R = ρ_e(ξ, T) l_A (1 + ε)² / s, Ω (constant volume) [PHYSICS §1].
    #[inline]
    pub fn fiber_resistance(&self, m: &Material, xi: f64, temperature: f64, strain: f64) -> f64 {
        let stretch = (1.0 + strain.max(0.0)).powi(2);
        m.resistivity(xi, temperature) * self.geometry.memorized_fiber_length() * stretch
            / self.geometry.fiber_area()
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
