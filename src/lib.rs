//! smasim: simulate and design shape memory alloy (NiTi) tension actuators, after
//! Lu, Grant & Hayward, "Design and comparison of high strain shape memory alloy actuators", ICRA 1997.
//!
//! Data flows one way: configuration file → validated [`scenario::Scenario`] → [`sim`] → trace → outputs.
pub mod check;
pub mod curves;
pub mod error;
pub mod examples;
pub mod model;
pub mod scenario;
pub mod sim;
pub mod trace;

pub use error::{Error, Result};
