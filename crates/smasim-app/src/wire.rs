//! `design --kind wire`: straight wires and bundles against a dead weight, a bias spring or an
//! antagonist, each simulated over its cycles. The request holds the command line's options as
//! typed (quantities with units) and its defaults; the report is the `designs.json` that
//! `smasim design --kind wire --json` prints, with each design's configuration beside it.

use crate::inputs::{
    fiber_diameters, force_in, limit, material, medium, medium_lines, preset_model, quantity_in,
    temperature_flag,
};
use serde::{Deserialize, Serialize};
use smasim_config::config::ConfigWriter;
use smasim_config::key;
use smasim_core::design::wire::{
    self, search_wires, Bias, DriveSource, WireDesign, WireObjective, WireOutcome, WireRequirement,
    WireSpace,
};
use smasim_core::units::Dimension;
use smasim_core::Error;

/// What returns the wire when no bias is asked for.
pub const DEFAULT_BIAS: &str = "spring";
/// The drive when none is asked for.
pub const DEFAULT_SOURCE: &str = "current";
/// The surrounding medium when none is asked for.
pub const DEFAULT_MEDIUM: &str = "air";
/// The material preset when none is asked for.
pub const DEFAULT_MATERIAL: &str = "flexinol-lt";
/// How many designs are reported when no number is asked for.
pub const DEFAULT_TOP: usize = 10;

/// A wire design request: every quantity as typed, with its unit ("2 N", "300 g", "4 mm",
/// "1 Hz"); a limit may also be `none` (lifted). Absent options take the command line's defaults.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct WireRequest {
    /// The working load lifted over the whole stroke: a force or a hanging mass.
    pub force: Option<String>,
    pub stroke: Option<String>,
    /// weight, spring or antagonist.
    pub bias: String,
    pub frequency: Option<String>,
    pub max_length: Option<String>,
    pub max_rise_time: Option<String>,
    pub max_fall_time: Option<String>,
    pub max_voltage: Option<String>,
    pub max_current: Option<String>,
    /// current or voltage.
    pub source: String,
    pub current: Option<String>,
    pub ambient: Option<String>,
    /// air, water or oil.
    pub medium: String,
    /// Speed of a cross-flow of the medium over the wires ("2 m/s"; default still).
    pub flow_speed: Option<String>,
    /// Hot stress limit (default the 172 MPa long-life limit).
    pub max_stress: Option<String>,
    /// Working strain limit (default the 4 % long-life limit).
    pub max_strain: Option<String>,
    pub max_total_strain: Option<String>,
    pub material: String,
    /// Wire diameters to try (default the catalogue).
    pub fiber: Vec<String>,
    /// Wires in the bundle, N or A..B.
    pub count: Option<String>,
    pub margin: Option<String>,
    /// energy, mass, cycle-time or length.
    pub objective: Option<String>,
    pub top: usize,
}

impl Default for WireRequest {
    fn default() -> Self {
        WireRequest {
            force: None,
            stroke: None,
            bias: DEFAULT_BIAS.into(),
            frequency: None,
            max_length: None,
            max_rise_time: None,
            max_fall_time: None,
            max_voltage: None,
            max_current: None,
            source: DEFAULT_SOURCE.into(),
            current: None,
            ambient: None,
            medium: DEFAULT_MEDIUM.into(),
            flow_speed: None,
            max_stress: None,
            max_strain: None,
            max_total_strain: None,
            material: DEFAULT_MATERIAL.into(),
            fiber: Vec::new(),
            count: None,
            margin: None,
            objective: None,
            top: DEFAULT_TOP,
        }
    }
}

fn count_range(text: &str) -> Result<(u32, u32), Error> {
    let bad = || {
        Error::Input(format!(
            "--count `{text}`: expected N or A..B, whole numbers ≥ 1"
        ))
    };
    match text.split_once("..") {
        Some((a, b)) => Ok((
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
        )),
        None => {
            let n: u32 = text.trim().parse().map_err(|_| bad())?;
            Ok((n, n))
        }
    }
}

impl WireRequest {
    /// The requirement and the search space.
    pub fn inputs(&self) -> Result<(WireRequirement, WireSpace), Error> {
        let req = self.requirement()?;
        let space = self.space()?;
        Ok((req, space))
    }

    /// What a design must do: the load and stroke, and the limits on its size, speed, supply,
    /// surroundings and working stress and strain.
    fn requirement(&self) -> Result<WireRequirement, Error> {
        let force = self
            .force
            .as_deref()
            .ok_or_else(|| Error::Input("design needs --force".into()))?;
        let stroke = self
            .stroke
            .as_deref()
            .ok_or_else(|| Error::Input("design needs --stroke".into()))?;
        let bias: Bias = self.bias.parse()?;
        let mut req = WireRequirement::new(
            force_in("force", force, 0.0, 1e5)?,
            quantity_in("stroke", stroke, Dimension::Length, 1e-7, 10.0)?,
            bias,
        );
        req.max_length = limit(
            "max-length",
            &self.max_length,
            Dimension::Length,
            1e-4,
            100.0,
            None,
        )?;
        req.frequency = limit(
            "frequency",
            &self.frequency,
            Dimension::Rate,
            1e-4,
            1e4,
            None,
        )?;
        req.max_rise_time = limit(
            "max-rise-time",
            &self.max_rise_time,
            Dimension::Time,
            1e-6,
            1e5,
            None,
        )?;
        req.max_fall_time = limit(
            "max-fall-time",
            &self.max_fall_time,
            Dimension::Time,
            1e-6,
            1e5,
            None,
        )?;
        self.supply_limits(&mut req)?;
        if let Some(a) = &self.ambient {
            req.ambient = temperature_flag("ambient", a)?;
        }
        req.cooling = medium(&self.medium, self.flow_speed.as_deref())?;
        self.stress_strain_limits(&mut req)?;
        // sized and simulated with the law and kinetics the written configurations build to
        req.model = preset_model(&self.material)?;
        Ok(req)
    }

    /// The supply's voltage and current limits (none: unlimited).
    fn supply_limits(&self, req: &mut WireRequirement) -> Result<(), Error> {
        req.max_voltage = limit(
            "max-voltage",
            &self.max_voltage,
            Dimension::Voltage,
            1e-3,
            1e5,
            None,
        )?
        .unwrap_or(f64::INFINITY);
        req.max_current = limit(
            "max-current",
            &self.max_current,
            Dimension::Current,
            1e-4,
            1e4,
            None,
        )?
        .unwrap_or(f64::INFINITY);
        Ok(())
    }

    /// The working stress (the long-life stress unless given) and strain limits.
    fn stress_strain_limits(&self, req: &mut WireRequirement) -> Result<(), Error> {
        req.max_stress = limit(
            "max-stress",
            &self.max_stress,
            Dimension::Pressure,
            1e3,
            1e10,
            Some(smasim_core::constants::LONG_LIFE_STRESS),
        )?;
        if let Some(s) = &self.max_strain {
            req.max_strain = quantity_in("max-strain", s, Dimension::Dimensionless, 1e-4, 0.15)?;
        }
        req.max_total_strain = limit(
            "max-total-strain",
            &self.max_total_strain,
            Dimension::Dimensionless,
            1e-4,
            0.15,
            None,
        )?;
        Ok(())
    }

    /// Where the search looks: the fibres, counts, drive and per-wire current, the margin and
    /// what ranks the designs.
    fn space(&self) -> Result<WireSpace, Error> {
        let mut space = WireSpace {
            top: self.top.max(1),
            ..WireSpace::default()
        };
        if let Some(d) = fiber_diameters(&self.fiber)? {
            space.diameters = d;
        }
        if let Some(c) = &self.count {
            space.counts = count_range(c)?;
        }
        if let Some(c) = &self.current {
            space.current_per_wire =
                Some(quantity_in("current", c, Dimension::Current, 1e-5, 1e3)?);
        }
        space.source = match self.source.as_str() {
            "current" => DriveSource::Current,
            "voltage" => DriveSource::Voltage,
            s => {
                return Err(Error::Input(format!(
                    "--source `{s}`: expected current or voltage"
                )))
            }
        };
        if let Some(m) = &self.margin {
            space.margin = quantity_in("margin", m, Dimension::Dimensionless, 0.0, 2.0)?;
        }
        space.objective = match self.objective.as_deref() {
            None => WireObjective::Energy,
            Some(o) => o.parse()?,
        };
        Ok(space)
    }

    /// Searches the designs.
    pub fn run(&self) -> Result<WireReport, Error> {
        let (requirement, space) = self.inputs()?;
        let m = material(&self.material)?;
        let outcome = search_wires(&m, &requirement, &space)?;
        let total = outcome.designs.len();
        let configs = outcome
            .designs
            .iter()
            .enumerate()
            .map(|(k, d)| wire_config(&self.material, &self.medium, &requirement, d, k + 1, total))
            .collect();
        Ok(WireReport {
            requirement,
            outcome,
            configs,
        })
    }
}

/// The designs found, ranked, each with the configuration that simulates it.
#[derive(Debug, Clone)]
pub struct WireReport {
    pub requirement: WireRequirement,
    pub outcome: WireOutcome,
    /// The TOML text of each design, in the order of `outcome.designs`.
    pub configs: Vec<String>,
}

impl WireReport {
    /// `designs.json`, refusing a non-finite figure.
    pub fn json(&self) -> Result<serde_json::Value, Error> {
        crate::to_json_finite("design", &self.outcome)
    }

    /// Why no design was found, when none was.
    pub fn infeasible_message(&self) -> Option<String> {
        self.outcome
            .designs
            .is_empty()
            .then(|| wire::infeasible_message(&self.outcome.stats, &self.requirement))
    }
}

/// The comment block that heads a design's configuration: its rank, wire and bias, and the
/// figures it was simulated to.
fn design_comments(w: &mut ConfigWriter, preset: &str, d: &WireDesign, rank: usize, total: usize) {
    w.comment(&format!(
        "smasim design --kind wire: design {rank:02} of {total}, {} × {:.0} µm {} wire{} against a {}.",
        d.count, d.diameter_m * 1e6, preset, if d.count > 1 { "s" } else { "" }, d.bias
    ));
    w.comment(&format!(
        "Requirement: {:.4} N over a {:.4} mm stroke (least net hot pull over the stroke {:.4} N); simulated cycle {:.1} ms,",
        d.force_N, d.stroke_m * 1e3, d.least_pull_N, d.cycle_time_s * 1e3
    ));
    w.comment(&format!(
        "rise {:.1} ms, fall {:.1} ms, least stroke {:.4} mm, {:.4} J per cycle, peak stress {:.1} MPa, working strain {:.3} %.",
        d.rise_time_s * 1e3, d.fall_time_s * 1e3, d.simulated_stroke_m * 1e3, d.energy_per_cycle_J,
        d.peak_stress_Pa * 1e-6, d.recoverable_strain * 100.0
    ));
}

/// A configuration that `simulate`, `check` and `curves` run as it is: the design's wire, wiring,
/// bias, surroundings and its PWM cycles, every number in SI (exact) with its value in
/// engineering units beside it.
pub fn wire_config(
    preset: &str,
    medium: &str,
    req: &WireRequirement,
    d: &WireDesign,
    rank: usize,
    total: usize,
) -> String {
    let mut w = ConfigWriter::new();
    design_comments(&mut w, preset, d, rank, total);
    w.text(key::material::preset, preset, None);
    w.text(key::actuator::kind, "wire", None);
    let um = format!("m ({:.0} µm)", d.diameter_m * 1e6);
    w.number(key::actuator::diameter, d.diameter_m, Some(&um));
    let mm = format!(
        "m ({:.3} mm, cold at the extended end of the stroke)",
        d.length_m * 1e3
    );
    w.number(key::actuator::length, d.length_m, Some(&mm));
    w.set(key::actuator::count, d.count, None);
    let pct = format!("({:.3} %)", d.prestrain * 100.0);
    w.number(key::actuator::prestrain, d.prestrain, Some(&pct));
    let series = format!("{} wire(s) in series in each", d.count / d.paths);
    w.set(key::electrical::paths, d.paths, Some(&series));
    let celsius = format!(
        "K ({:.1} °C)",
        req.ambient - smasim_core::constants::ZERO_CELSIUS
    );
    w.number(key::environment::ambient, req.ambient, Some(&celsius));
    w.line(&medium_lines(medium, &req.cooling));
    bias_lines(&mut w, d);
    drive_lines(&mut w, req, d);
    let duration = wire::CYCLES as f64 * d.period_s;
    w.number(key::simulation::duration, duration, Some("s"));
    w.number(
        key::simulation::output_interval,
        duration / wire::SAMPLES,
        Some("s"),
    );
    // the law and kinetics the design was sized and simulated with, stated (they are the
    // preset's defaults; stated, the file reproduces the design whatever the defaults become)
    let mut t = w.finish();
    t.push_str(&req.model.config_lines());
    t
}

/// The `[load]` of the design's bias: the dead weight, the preloaded spring or the antagonist.
fn bias_lines(w: &mut ConfigWriter, d: &WireDesign) {
    match d.bias {
        Bias::Weight => {
            w.text(key::load::kind, "force", None);
            w.number(key::load::force, d.force_N, Some("N, the dead weight"));
        }
        Bias::Spring => {
            w.text(key::load::kind, "spring", None);
            let nmm = format!("N/m ({:.4} N/mm)", d.spring_stiffness_N_per_m * 1e-3);
            w.number(key::load::stiffness, d.spring_stiffness_N_per_m, Some(&nmm));
            let total = format!(
                "N: the bias spring's {:.4} N plus the {:.4} N working load",
                d.spring_preload_N, d.force_N
            );
            w.number(
                key::load::preload,
                d.spring_preload_N + d.force_N,
                Some(&total),
            );
        }
        Bias::Antagonist => {
            w.text(
                key::load::kind,
                "antagonist",
                Some("an identical wire, cold, on the other side"),
            );
            w.table("antagonist");
        }
    }
}

/// The `[drive]`: the PWM at the design's current or voltage, the supply's limits and the cycles.
fn drive_lines(w: &mut ConfigWriter, req: &WireRequirement, d: &WireDesign) {
    w.text(key::drive::kind, "pwm", None);
    match d.source {
        DriveSource::Current => {
            let per_wire = format!("A terminal ({:.4} A per wire)", d.current_per_wire_A);
            w.number(key::drive::current, d.terminal_current_A, Some(&per_wire));
        }
        DriveSource::Voltage => {
            let cold = format!("V ({:.4} A into the cold wire)", d.terminal_current_A);
            w.number(key::drive::voltage, d.terminal_voltage_V, Some(&cold));
            w.number(key::drive::source_resistance, 0.0, None);
        }
    }
    if req.max_current.is_finite() {
        w.number(
            key::drive::max_current,
            req.max_current,
            Some("A, the supply's limit"),
        );
    }
    if req.max_voltage.is_finite() {
        w.number(
            key::drive::max_voltage,
            req.max_voltage,
            Some("V, the supply's limit"),
        );
    }
    let ms = format!("s ({:.2} ms)", d.period_s * 1e3);
    w.number(key::drive::period, d.period_s, Some(&ms));
    let on = format!("({:.2} %: {:.2} ms on)", d.duty * 100.0, d.on_time_s * 1e3);
    w.number(key::drive::duty, d.duty, Some(&on));
    w.set(key::drive::count, wire::CYCLES, None);
}
