//! smasim: simulate and design shape memory alloy (NiTi) tension actuators, after
//! Lu, Grant & Hayward, "Design and comparison of high strain shape memory alloy actuators", ICRA 1997.
//!
//! Data flows one way: configuration file → validated [`scenario::Scenario`] → [`sim`] → trace → outputs.
//!
//! ```
//! let cfg = smasim::reproduce::example_config("prototype").unwrap();
//! let scenario = cfg.build().unwrap().scenario;
//! let out = smasim::sim::simulate(&scenario).unwrap();
//! assert!(out.summary.max_stroke_m > 0.0);
//! ```
pub mod check;
pub mod compare;
pub mod config;
pub mod control;
pub mod curves;
pub mod design;
pub mod error;
pub mod examples;
pub mod model;
pub mod output;
pub mod plot;
pub mod reproduce;
pub mod scenario;
pub mod sim;
pub mod sweep;
pub mod trace;
pub mod units;

pub use error::{Error, Result};
