//! `design` (woven): woven geometries that meet force, stroke, envelope and speed requirements,
//! ranked (LGH97 §4.1), their speeds from transient simulations. The request holds the command
//! line's options as typed and its defaults; the report is the `designs.json` that
//! `smasim design --json` prints, with each design's drive at its terminals and configuration.

use crate::inputs::{
    fiber_diameters, force_in, material, medium, medium_lines, preset_model, quantity_in,
    temperature_flag,
};
use serde::{Deserialize, Serialize};
use smasim_config::config::ConfigWriter;
use smasim_config::key;
use smasim_core::design::transient::{self, SpeedSettings};
use smasim_core::design::{
    search, Angles, Design, Objective, Requirement, SearchOutcome, SearchSpace, LONG_LIFE_STRESS,
};
use smasim_core::model::material::Material;
use smasim_core::units::Dimension;
use smasim_core::Error;

/// Where the force must be reached when no place is asked for: over the whole stroke.
pub const DEFAULT_FORCE_AT: &str = "stroke";

/// A woven design request: every quantity as typed, with its unit; a limit may also be `none`
/// (lifted). Absent options take the command line's defaults.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct WovenRequest {
    pub force: Option<String>,
    pub stroke: Option<String>,
    /// Envelope diameter and length.
    pub diameter: Option<String>,
    pub length: Option<String>,
    /// stroke (the least pull over the whole stroke) or extended (at its extended end).
    pub force_at: String,
    pub clearance: Option<String>,
    pub max_strain: Option<String>,
    pub max_stress: Option<String>,
    pub min_notch_pitch: Option<String>,
    pub fiber: Vec<String>,
    pub min_fiber: Option<String>,
    pub material: String,
    pub disk_thickness: Option<String>,
    pub max_contraction: Option<String>,
    /// A..B.
    pub notches: Option<String>,
    pub disks: Option<String>,
    /// 60,90,108 or 10..170:161 (degrees), or A..B continuous.
    pub angles: Option<String>,
    pub current: Option<String>,
    pub max_rise_time: Option<String>,
    pub medium: String,
    /// Speed of a cross-flow of the medium over the fibres ("2 m/s"; default still).
    pub flow_speed: Option<String>,
    pub ambient: Option<String>,
    /// mass, margin, strain or rise-time.
    pub objective: Option<String>,
    pub top: usize,
}

impl Default for WovenRequest {
    fn default() -> Self {
        WovenRequest {
            force: None,
            stroke: None,
            diameter: None,
            length: None,
            force_at: DEFAULT_FORCE_AT.into(),
            clearance: None,
            max_strain: None,
            max_stress: None,
            min_notch_pitch: None,
            fiber: Vec::new(),
            min_fiber: None,
            material: crate::wire::DEFAULT_MATERIAL.into(),
            disk_thickness: None,
            max_contraction: None,
            notches: None,
            disks: None,
            angles: None,
            current: None,
            max_rise_time: None,
            medium: crate::wire::DEFAULT_MEDIUM.into(),
            flow_speed: None,
            ambient: None,
            objective: None,
            top: crate::wire::DEFAULT_TOP,
        }
    }
}

/// A prepared search: the requirement, the space and the speed settings, checked.
#[derive(Debug, Clone)]
pub struct WovenSearch {
    pub request: WovenRequest,
    pub material: Material,
    pub requirement: Requirement,
    pub space: SearchSpace,
    pub objective: Objective,
    pub speeds: SpeedSettings,
    /// The least pull over the whole stroke (true) or at its extended end.
    pub whole_stroke: bool,
}

impl WovenRequest {
    /// Checks the request and prepares the search.
    pub fn prepare(&self) -> Result<WovenSearch, Error> {
        let req = requirement(self)?;
        let material = material(&self.material)?;
        let cooling = medium(&self.medium, self.flow_speed.as_deref())?;
        let ambient = match &self.ambient {
            Some(a) => temperature_flag("ambient", a)?,
            None => 293.15,
        };
        if self.top > MAX_TOP {
            return Err(Error::Input(format!(
                "--top {}: at most {MAX_TOP} designs are reported (each is simulated for its speed)",
                self.top
            )));
        }
        let mut space = search_space(self)?;
        let objective: Objective = self
            .objective
            .as_deref()
            .unwrap_or("mass")
            .parse()
            .map_err(Error::from)?;
        // the per-fibre current: given, or the one whose steady rise C i²/a is 200 K for each fibre
        let speeds = SpeedSettings {
            current_per_fiber: match &self.current {
                Some(c) => Some(quantity_in("current", c, Dimension::Current, 1e-6, 1e4)?),
                None => None,
            },
            ambient,
            cooling,
            // the speeds simulated on the law and kinetics the written configurations build to
            model: preset_model(&self.material)?,
        };
        if speeds.current_per_fiber.is_some() {
            space.speed = Some(speeds.for_fiber(&material, space.fiber_diameters[0]));
        }
        let whole_stroke = match self.force_at.as_str() {
            "stroke" => true,
            "extended" => false,
            f => {
                return Err(Error::Input(format!(
                    "--force-at `{f}`: expected stroke (the least pull over the whole stroke) or extended"
                )))
            }
        };
        Ok(WovenSearch {
            request: self.clone(),
            material,
            requirement: req,
            space,
            objective,
            speeds,
            whole_stroke,
        })
    }

    /// Searches the designs and simulates their speeds.
    pub fn run(&self, progress: Option<&(dyn Fn(u64) + Sync)>) -> Result<WovenReport, Error> {
        let s = self.prepare()?;
        let outcome = s.search(progress)?;
        s.finish(outcome)
    }
}

impl WovenSearch {
    /// How many candidates the search weighs (for a progress display).
    pub fn candidates(&self) -> Result<u64, Error> {
        let n = if self.whole_stroke {
            smasim_core::design::stroke::whole_stroke_candidate_count(
                &self.requirement,
                &self.space,
            )
        } else {
            smasim_core::design::candidate_count(&self.requirement, &self.space)
        };
        n.map_err(Error::from)
    }

    /// The candidate search; `progress` is told of each batch of candidates weighed.
    pub fn search(&self, progress: Option<&(dyn Fn(u64) + Sync)>) -> Result<SearchOutcome, Error> {
        let (m, req, space) = (&self.material, &self.requirement, &self.space);
        if self.whole_stroke {
            smasim_core::design::stroke::search_whole_stroke(
                m,
                req,
                space,
                self.objective,
                progress,
            )
        } else {
            search(m, req, space, self.objective, progress)
        }
        .map_err(Error::from)
    }

    /// The designs found, with their speeds simulated, their terminals and configurations.
    pub fn finish(self, outcome: SearchOutcome) -> Result<WovenReport, Error> {
        let outcome =
            transient::with_speeds(&self.material, &self.requirement, outcome, &self.speeds);
        let terminals: Vec<Terminals> = outcome
            .designs
            .iter()
            .map(|d| terminals(&self.material, d, &self.speeds))
            .collect::<Result<_, _>>()?;
        let n = outcome.designs.len();
        let configs = outcome
            .designs
            .iter()
            .zip(&terminals)
            .enumerate()
            .map(|(k, (d, t))| {
                woven_config(
                    &self.material,
                    &self.request.material,
                    &self.request.medium,
                    &self.speeds,
                    d,
                    t,
                    (k + 1, n),
                )
            })
            .collect();
        Ok(WovenReport {
            search: self,
            outcome,
            terminals,
            configs,
        })
    }
}

/// The designs found, ranked, each with its terminals and the configuration that simulates it.
#[derive(Debug, Clone)]
pub struct WovenReport {
    pub search: WovenSearch,
    pub outcome: SearchOutcome,
    pub terminals: Vec<Terminals>,
    /// The TOML text of each design, in the order of `outcome.designs`.
    pub configs: Vec<String>,
}

impl WovenReport {
    /// `designs.json`: the outcome, each design with its terminals and configuration file,
    /// refusing a non-finite figure.
    pub fn json(&self) -> Result<serde_json::Value, Error> {
        let mut json = crate::to_json_finite("design", &self.outcome)?;
        if let Some(list) = json["designs"].as_array_mut() {
            for (k, (v, t)) in list.iter_mut().zip(&self.terminals).enumerate() {
                v["terminal_current_A"] = t.current_A.into();
                v["terminal_voltage_V"] = t.voltage_V.into();
                v["terminal_resistance_ohm"] = t.resistance_ohm.into();
                v["config"] = format!("designs/{:02}.toml", k + 1).into();
            }
        }
        Ok(json)
    }

    /// Why no design was found, when none was.
    pub fn infeasible_message(&self) -> Option<String> {
        if !self.outcome.designs.is_empty() {
            return None;
        }
        Some(match &self.outcome.infeasible {
            Some(s) => s.message.clone(),
            None => "no design meets the rise-time requirement at this current".into(),
        })
    }
}

fn int_range(flag: &str, text: &str) -> Result<(u32, u32), Error> {
    let bad = || {
        Error::Input(format!(
            "--{flag} `{text}`: expected A..B with whole numbers, A ≤ B"
        ))
    };
    let (a, b) = text.split_once("..").ok_or_else(bad)?;
    let a: u32 = a.trim().parse().map_err(|_| bad())?;
    let b: u32 = b.trim().parse().map_err(|_| bad())?;
    if a > b {
        return Err(bad());
    }
    Ok((a, b))
}

fn angles(text: &str) -> Result<Angles, Error> {
    let bad = |m: &str| {
        Error::Input(format!(
            "--angles `{text}`: {m} (expected 60,90,108 or 10..170:161, degrees)"
        ))
    };
    if let Some((range, n)) = text.split_once(':') {
        let (a, b) = range.split_once("..").ok_or_else(|| bad("no `..`"))?;
        let a: f64 = a.trim().parse().map_err(|_| bad("bad start"))?;
        let b: f64 = b.trim().parse().map_err(|_| bad("bad end"))?;
        let n: usize = n.trim().parse().map_err(|_| bad("bad count"))?;
        if n < 1 || b < a {
            return Err(bad("empty range"));
        }
        if n == 1 {
            return Ok(Angles::degrees(&[a]));
        }
        let step = (b - a) / (n - 1) as f64;
        return Angles::range(a.to_radians(), b.to_radians(), step.to_radians())
            .map_err(Error::from);
    }
    if let Some((a, b)) = text.split_once("..") {
        let a: f64 = a.trim().parse().map_err(|_| bad("bad start"))?;
        let b: f64 = b.trim().parse().map_err(|_| bad("bad end"))?;
        return Ok(Angles::Continuous {
            min: a.to_radians(),
            max: b.to_radians(),
        });
    }
    let list = text
        .split(',')
        .map(|v| {
            v.trim()
                .trim_end_matches("deg")
                .trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("`{v}` is not a number")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Angles::degrees(&list))
}

/// A woven design's drive at its terminals: one path per helical fibre (2 N_n), the speed
/// simulations' current in each, the cold resistance at rest (as `check` computes it).
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, Default)]
pub struct Terminals {
    pub current_per_fiber_A: f64,
    pub current_A: f64,
    pub voltage_V: f64,
    pub resistance_ohm: f64,
}

pub fn terminals(m: &Material, d: &Design, speeds: &SpeedSettings) -> Result<Terminals, Error> {
    let spec = transient::design_spec(d)?;
    let speed = speeds.for_fiber(m, d.fiber_diameter_m);
    let i = speed.current_per_fiber;
    let r = spec.terminal_resistance(transient::cold_fiber_resistance(m, &spec, &speed));
    let current = i * spec.paths as f64;
    Ok(Terminals {
        current_per_fiber_A: i,
        current_A: current,
        voltage_V: current * r,
        resistance_ohm: r,
    })
}

/// The comment block that heads a woven design's configuration: its geometry and figures, how it
/// is held, and the command that reproduces its timed rise (a constant current for `horizon`, s).
fn woven_comments(w: &mut ConfigWriter, d: &Design, horizon: f64, (rank, total): (usize, usize)) {
    let ms = |v: Option<f64>| v.map_or("—".into(), |r| format!("{:.1} ms", r * 1e3));
    w.comment(&format!(
        "smasim design (woven): design {rank:02} of {total}, {} disks, {} notches, {:.1}°, {:.0} µm fibre.",
        d.disks, d.notches, d.offset_angle_deg, d.fiber_diameter_m * 1e6
    ));
    w.comment(&format!(
        "Hot pull {:.4} N (force_N: the least over the stroke, or at its extended end with --force-at extended); free stroke {:.4} mm; fibre strain {:.3} %, stress {:.1} MPa; rise {}, cooling {}.",
        d.force_N, d.stroke_m * 1e3, d.fiber_strain * 100.0, d.fiber_stress_Pa * 1e-6,
        ms(d.rise_time_s), ms(d.cooling_time_s)
    ));
    w.comment("Held at its rest length (blocked) as its speed was simulated; change [load] to use it against a load.");
    w.comment("The rise is timed under a constant current, to 90 % of the full hot pull; this reproduces it:");
    w.comment(&format!(
        "  smasim simulate {rank:02}.toml --set {kind}=constant --set {duration}={horizon:?}",
        kind = key::drive::kind,
        duration = key::simulation::duration
    ));
    w.comment("As written (one pulse of the rise time, then cooling), `simulate` reports the cooling as the fall");
    w.comment("time, and a shorter rise: to 90 % of the pull that pulse reaches.");
}

/// The `[actuator]` lines of a woven design: fibre, disks, notches and offset, at its rest gap.
fn geometry_lines(w: &mut ConfigWriter, d: &Design) {
    w.text(key::actuator::kind, "woven", None);
    let um = format!("m ({:.0} µm)", d.fiber_diameter_m * 1e6);
    w.number(key::actuator::fiber_diameter, d.fiber_diameter_m, Some(&um));
    w.set(key::actuator::disks, d.disks, None);
    w.set(key::actuator::notches, d.notches, None);
    w.text(
        key::actuator::offset_angle,
        &format!("{:?} deg", d.offset_angle_deg),
        None,
    );
    let mm = |v: f64, digits: usize, rest: &str| format!("m ({:.digits$} mm{rest})", v * 1e3);
    w.number(
        key::actuator::notch_diameter,
        d.notch_diameter_m,
        Some(&mm(d.notch_diameter_m, 3, "")),
    );
    w.number(
        key::actuator::disk_thickness,
        d.disk_thickness_m,
        Some(&mm(d.disk_thickness_m, 3, "")),
    );
    let at_rest = mm(d.gap_m, 4, ", at rest: the extended end of the stroke");
    w.number(key::actuator::gap, d.gap_m, Some(&at_rest));
    w.number(
        key::actuator::free_stroke,
        d.stroke_m,
        Some(&mm(d.stroke_m, 4, "")),
    );
}

/// A configuration of a woven design that `simulate`, `check` and `curves` run as they are: the
/// design at its rest gap, held there (blocked, as its speed was simulated), one pulse of the
/// speed current for its rise time, then cooling. SI numbers (exact), engineering values beside.
fn woven_config(
    material: &Material,
    preset: &str,
    medium: &str,
    speeds: &SpeedSettings,
    d: &Design,
    t: &Terminals,
    (rank, total): (usize, usize),
) -> String {
    let (ambient, model) = (speeds.ambient, speeds.model);
    let width = d.rise_time_s.unwrap_or(0.05);
    let duration = width + d.cooling_time_s.map_or(1.0, |c| 1.5 * c);
    let horizon = transient::rise_horizon(
        material,
        d.fiber_diameter_m,
        &speeds.for_fiber(material, d.fiber_diameter_m),
    );
    let mut w = ConfigWriter::new();
    woven_comments(&mut w, d, horizon, (rank, total));
    w.text(key::material::preset, preset, None);
    geometry_lines(&mut w, d);
    w.set(
        key::electrical::paths,
        2 * d.notches,
        Some("one per helical fibre"),
    );
    let celsius = format!(
        "K ({:.1} °C)",
        ambient - smasim_core::constants::ZERO_CELSIUS
    );
    w.number(key::environment::ambient, ambient, Some(&celsius));
    w.line(&medium_lines(medium, &speeds.cooling));
    w.text(key::load::kind, "blocked", None);
    w.text(key::drive::kind, "pulse", None);
    let cold = format!(
        "A terminal ({:.4} A per fibre; {:.3} V across {:.4} Ω cold)",
        t.current_per_fiber_A, t.voltage_V, t.resistance_ohm
    );
    w.number(key::drive::current, t.current_A, Some(&cold));
    w.number(key::drive::width, width, Some("s"));
    w.number(key::simulation::duration, duration, Some("s"));
    w.number(
        key::simulation::output_interval,
        duration / 2000.0,
        Some("s"),
    );
    let mut text = w.finish();
    text.push_str(&model.config_lines());
    text
}

/// The buildable defaults of a woven search: long-life stress, a 30 % contraction limit, disks of
/// 0.5 mm, no fibre under 50 µm.
pub const DEFAULT_MAX_CONTRACTION: f64 = 0.3;
pub const DEFAULT_DISK_THICKNESS: f64 = 0.5e-3;
pub const DEFAULT_MIN_FIBER: f64 = 50e-6;

/// `none` lifts a limit.
fn is_none(text: &str) -> bool {
    text.trim().eq_ignore_ascii_case("none")
}

/// Most designs one search reports (10^11 would run without end).
pub const MAX_TOP: usize = 1000;

/// The requirement from the arguments: every figure within what the search and its models accept
/// (as `compare` checks its own).
fn requirement(args: &WovenRequest) -> Result<Requirement, Error> {
    let need = |flag: &str, v: &Option<String>| {
        v.clone().ok_or_else(|| {
            Error::Input(format!(
                "design --kind woven needs --{flag} (the requirement is --force, --stroke, --diameter and --length)"
            ))
        })
    };
    let length = quantity_in(
        "length",
        &need("length", &args.length)?,
        Dimension::Length,
        1e-4,
        10.0,
    )?;
    let mut req = Requirement::new(
        force_in("force", &need("force", &args.force)?, 0.0, 1e6)?,
        quantity_in(
            "stroke",
            &need("stroke", &args.stroke)?,
            Dimension::Length,
            1e-9,
            length,
        )?,
        quantity_in(
            "diameter",
            &need("diameter", &args.diameter)?,
            Dimension::Length,
            1e-4,
            1.0,
        )?,
        length,
    );
    limits(args, &mut req)?;
    Ok(req)
}

/// The limits of the requirement: stress, contraction, clearance, strain, notch pitch and rise
/// time, each from its flag when given.
fn limits(args: &WovenRequest, req: &mut Requirement) -> Result<(), Error> {
    // buildable by default: the long-life stress and a contraction limit, each lifted by `none`
    req.max_stress = Some(LONG_LIFE_STRESS);
    req.max_contraction = Some(DEFAULT_MAX_CONTRACTION);
    if let Some(c) = &args.max_contraction {
        req.max_contraction = if is_none(c) {
            None
        } else {
            Some(quantity_in(
                "max-contraction",
                c,
                Dimension::Dimensionless,
                1e-4,
                1.0,
            )?)
        };
    }
    if let Some(c) = &args.clearance {
        req.clearance = quantity_in("clearance", c, Dimension::Length, 0.0, req.diameter)?;
    }
    if let Some(s) = &args.max_strain {
        req.max_strain = quantity_in("max-strain", s, Dimension::Dimensionless, 1e-6, 0.2)?;
    }
    if let Some(s) = &args.max_stress {
        req.max_stress = if is_none(s) {
            None
        } else {
            Some(quantity_in(
                "max-stress",
                s,
                Dimension::Pressure,
                1e3,
                1e10,
            )?)
        };
    }
    if let Some(p) = &args.min_notch_pitch {
        req.min_notch_pitch = Some(quantity_in(
            "min-notch-pitch",
            p,
            Dimension::Length,
            0.0,
            10.0,
        )?);
    }
    if let Some(t) = &args.max_rise_time {
        req.max_rise_time = Some(quantity_in("max-rise-time", t, Dimension::Time, 1e-9, 1e6)?);
    }
    Ok(())
}

/// The search space from the arguments (the speed is set by the caller).
fn search_space(args: &WovenRequest) -> Result<SearchSpace, Error> {
    let mut space = SearchSpace {
        top: args.top.max(1),
        ..SearchSpace::default()
    };
    if let Some(d) = fiber_diameters(&args.fiber)? {
        space.fiber_diameters = d;
    }
    let min_fiber = match &args.min_fiber {
        Some(f) => quantity_in("min-fiber", f, Dimension::Length, 0.0, 1e-2)?,
        None => DEFAULT_MIN_FIBER,
    };
    space
        .fiber_diameters
        .retain(|&d| d >= min_fiber * (1.0 - 1e-9));
    if space.fiber_diameters.is_empty() {
        return Err(Error::Input(format!(
            "--fiber: every diameter is below --min-fiber {:.0} µm",
            min_fiber * 1e6
        )));
    }
    space.disk_thickness = DEFAULT_DISK_THICKNESS;
    if let Some(t) = &args.disk_thickness {
        space.disk_thickness = quantity_in("disk-thickness", t, Dimension::Length, 0.0, 10.0)?;
    }
    if let Some(n) = &args.notches {
        space.notches = Some(int_range("notches", n)?);
    }
    if let Some(n) = &args.disks {
        space.disks = Some(int_range("disks", n)?);
    }
    if let Some(a) = &args.angles {
        space.angles = angles(a)?;
    }
    Ok(space)
}
