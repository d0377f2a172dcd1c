//! `simulate`: a configuration (an embedded example or TOML text, with a material preset and
//! `key=value` overrides) run open loop; the report is the `summary.json` that
//! `smasim simulate --json` prints.

use serde::Serialize;
use smasim_config::config::Config;
use smasim_config::key;
use smasim_core::scenario::Scenario;
use smasim_core::sim::{Outcome, Summary};
use smasim_core::Error;

/// Where a configuration comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// An embedded example, by name (`smasim examples` lists them).
    Example(String),
    /// TOML text; `name` is used in messages (`name:LINE`) and as the scenario's name.
    Toml { name: String, text: String },
}

/// What to simulate.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateRequest {
    pub source: Source,
    /// A material preset in place of the configuration's (`[material] preset`).
    pub preset: Option<String>,
    /// Overrides by dotted key, `key=value` in the configuration's units (`--set`).
    pub set: Vec<String>,
}

impl SimulateRequest {
    pub fn example(name: &str) -> Self {
        SimulateRequest {
            source: Source::Example(name.into()),
            preset: None,
            set: Vec::new(),
        }
    }
}

/// A configuration read, overridden and built.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub config: Config,
    pub scenario: Scenario,
    /// Each names its file, line and key.
    pub warnings: Vec<String>,
    /// What the configuration layer chose for the user (a default filled in, a key renamed).
    pub notes: Vec<String>,
    /// The configuration has a `[control]` table: a closed loop, which this layer does not run.
    pub closed_loop: bool,
}

/// The configuration of an embedded example (the error lists the names).
pub fn example_config(name: &str) -> Result<Config, Error> {
    let ex = smasim_config::examples::example(name)
        .ok_or_else(|| Error::Input(smasim_config::examples::unknown_example_message(name)))?;
    Ok(Config::from_str(&format!("{name}.toml"), ex.text, None)?)
}

/// Reads, overrides and builds the configuration of a request.
pub fn load(req: &SimulateRequest) -> Result<Loaded, Error> {
    let (mut config, name) = match &req.source {
        Source::Example(ex) => (example_config(ex)?, ex.clone()),
        Source::Toml { name, text } => (
            Config::from_str(name, text, None).map_err(Error::from)?,
            name.trim_end_matches(".toml").to_string(),
        ),
    };
    if let Some(p) = &req.preset {
        config
            .set(&format!("{preset}=\"{p}\"", preset = key::material::preset))
            .map_err(Error::from)?;
    }
    for s in &req.set {
        config.set(s).map_err(Error::from)?;
    }
    let built = config.build().map_err(Error::from)?;
    let mut scenario = built.scenario;
    scenario.name = name;
    Ok(Loaded {
        notes: config.notes().to_vec(),
        config,
        scenario,
        warnings: built.warnings,
        closed_loop: built.control.is_some(),
    })
}

/// `summary.json`: the run's figures, its name, the number of trace rows and every warning (the
/// configuration's, then the run's).
#[derive(Debug, Clone, Serialize)]
pub struct SimulateReport {
    #[serde(flatten)]
    pub summary: Summary,
    pub name: String,
    pub samples: usize,
    pub warnings: Vec<String>,
}

impl SimulateReport {
    /// The report of a finished run; `config_warnings` are the configuration's.
    pub fn new(name: &str, out: &Outcome, config_warnings: &[String]) -> Self {
        let mut warnings = config_warnings.to_vec();
        warnings.extend(run_warnings(out));
        SimulateReport {
            summary: out.summary.clone(),
            name: name.into(),
            samples: out.samples.len(),
            warnings,
        }
    }

    /// As JSON, refusing a non-finite figure.
    pub fn json(&self) -> Result<serde_json::Value, Error> {
        crate::to_json_finite("summary.json", self)
    }
}

/// What a finished run shows that is physically doubtful (fibres above 200 °C, stress above the
/// long-life limit).
pub fn run_warnings(out: &Outcome) -> Vec<String> {
    smasim_core::sim::run_warnings(&out.summary)
}

/// A loaded open-loop configuration run: the outcome and its report.
pub fn run(loaded: &Loaded) -> Result<(Outcome, SimulateReport), Error> {
    if loaded.closed_loop {
        return Err(Error::Input(
            "the configuration has a [control] table: run the closed loop with `smasim simulate`"
                .into(),
        ));
    }
    let out =
        smasim_core::sim::simulate(&loaded.scenario).map_err(|e| loaded.config.locate_stop(e))?;
    let report = SimulateReport::new(&loaded.scenario.name, &out, &loaded.warnings);
    Ok((out, report))
}
