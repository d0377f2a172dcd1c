//! smasim: simulate and design shape memory alloy (NiTi) tension actuators, after
//! Lu, Grant & Hayward, "Design and comparison of high strain shape memory alloy actuators", ICRA 1997.
//!
//! Data flows one way: configuration file → validated [`scenario::Scenario`] → [`sim`] → trace → outputs.
pub mod error;
pub mod model;
pub mod output;
pub mod plot;
pub mod scenario;

pub use error::{Error, Result};
