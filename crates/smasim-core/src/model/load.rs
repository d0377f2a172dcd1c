//! External loads on the actuator's output. Sign convention: a load force is the tension it applies
//! to the actuator (positive pulls it longer); the quasi-static balance is F_actuator(L) = F_load(L).

use crate::error::{check, Invalid};
use crate::units::Dimension;

/// What the actuator pulls against.
#[derive(Debug, Clone, PartialEq)]
pub enum Load {
    /// Nothing: the actuator rests where its net pull is zero.
    None,
    /// A dead weight: F_load = W, N.
    Force { force: f64 },
    /// A bias spring: F_load = P + k (L_rest − L), N (P at the rest length, k in N/m; k < 0 is a
    /// negative-stiffness mechanism and may give several equilibria).
    Spring { stiffness: f64, preload: f64 },
    /// A second actuator pulling the other way with L₁ + L₂ fixed (LGH97 §4.2).
    Antagonist,
    /// The output is held at the rest length; the force is the result.
    Blocked,
}

impl Load {
    /// Tension the load applies at actuator length L and its derivative dF/dL (not for antagonist/blocked).
    #[inline]
    pub fn tension(&self, length: f64, rest_length: f64) -> (f64, f64) {
        match self {
            Load::None | Load::Antagonist | Load::Blocked => (0.0, 0.0),
            Load::Force { force } => (*force, 0.0),
            Load::Spring { stiffness, preload } => {
                (preload + stiffness * (rest_length - length), -stiffness)
            }
        }
    }
}

/// Preload springs between the disks, inside every cell: they push the disks apart with
/// F_p = P + k (d_rest − d) ≥ 0 per cell (identical cells in series carry the same force) [PHYSICS §4].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellSprings {
    /// Stiffness of the springs of one cell, N/m (of gap).
    pub stiffness: f64,
    /// Push of the springs of one cell at the rest gap, N.
    pub preload: f64,
}

/// A moving mass and a viscous damper on the output: M dV/dt = F_load − F_actuator − c V with V = dL/dt
/// (positive lengthens the actuator) [PHYSICS §5, beyond LGH97: the second-order dynamics it left out].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Moving mass M, kg (> 0).
    pub mass: f64,
    /// Damping coefficient c, N·s/m (≥ 0).
    pub damping: f64,
}

impl Load {
    /// Checks the load (fields named as in the `[load]` table): finite forces and stiffness (a
    /// negative stiffness is a negative-stiffness mechanism, allowed).
    pub fn validate(&self) -> Result<(), Invalid> {
        match self {
            Load::Force { force } => check::finite("load", "force", *force, Dimension::Force),
            Load::Spring { stiffness, preload } => {
                check::finite("load", "stiffness", *stiffness, Dimension::Stiffness)?;
                check::finite("load", "preload", *preload, Dimension::Force)
            }
            Load::None | Load::Antagonist | Load::Blocked => Ok(()),
        }
    }
}

impl Inertia {
    /// Checks the output's dynamics (`[load] mass` > 0, `[load] damping` ≥ 0, both finite).
    pub fn validate(&self) -> Result<(), Invalid> {
        check::positive("load", "mass", self.mass, Dimension::Mass)?;
        check::finite("load", "mass", self.mass, Dimension::Mass)?;
        check::non_negative("load", "damping", self.damping, Dimension::Damping)?;
        check::finite("load", "damping", self.damping, Dimension::Damping)
    }
}
