//! smasim-plot: smasim's outputs. Charts drawn with plotters as SVG and PNG with an embedded font,
//! and CSV/JSON written whole, as a set, or not at all.
// the core's modules under their own names, as the output code refers to them
#[allow(unused_imports)]
use smasim_core::{compare, error, model, scenario, sim, trace, units};
#[allow(unused_imports)]
use smasim_core::{Error, Result};

pub mod output;
pub mod plot;
