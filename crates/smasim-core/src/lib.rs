//! smasim-core: the physics of smasim. Simulate and design shape memory alloy (NiTi) tension
//! actuators, after Lu, Grant & Hayward, "Design and comparison of high strain shape memory alloy
//! actuators", ICRA 1997. No file, plot or command-line dependency: the configuration layer
//! (smasim-config) builds the [`scenario::Scenario`] this crate consumes, and builds for
//! wasm32-unknown-unknown.
//!
//! Data flows one way: [`scenario::Scenario`] → [`sim`] (or [`check`], [`curves`], [`design`],
//! [`compare`], [`cycle_rate`]) → [`sim::Outcome`] and reports.
pub mod check;
pub mod compare;
pub mod constants;
pub mod control;
pub mod curves;
pub mod cycle_rate;
pub mod design;
pub mod error;
pub mod finite;
pub mod fit;
pub mod isobaric;
pub mod model;
pub mod random;
pub mod scenario;
pub mod sim;
#[cfg(any(test, feature = "test-models"))]
pub mod test_models;
pub mod trace;
pub mod units;

pub use error::{Error, Result};
