//! smasim-paper: LGH97's cases end to end (the reproduction table against the paper's quoted values,
//! the figures as charts, the HTML report as a string; the command line writes them).
#[allow(unused_imports)]
use smasim_config::{config, examples, sweep};
#[allow(unused_imports)]
use smasim_core::{check, compare, constants, curves, design, error, model, scenario, sim, units};
#[allow(unused_imports)]
use smasim_core::{Error, Result};
#[allow(unused_imports)]
use smasim_plot::{output, plot};

pub mod reproduce;
pub mod validate;
