//! `smasim reproduce`: the case studies of LGH97 run end to end from the embedded examples, with a
//! table of the paper's figures beside the tool's. The cases and the paper's figures are data
//! (`data/paper/lgh97.toml`, read by [`data`]); each kind of case is one function here.

pub mod data;

use crate::check::check;
use crate::compare::{row as table_row, SmaActuator};
use crate::config::Config;
use crate::curves::{curves, extensions, Family};
use crate::design::{transient, Speed};
use crate::error::{Error, Result};
use crate::examples::example;
use crate::model::actuator::ActuatorSpec;
use crate::model::comparison::{Comparable, McKibben, Solenoid};
use crate::model::geometry::Geometry;
use crate::model::material::Material;
use crate::model::thermal::{Cooling, Fluid, ZERO_CELSIUS};
use crate::plot::force_travel_chart;
use crate::plot::{Chart, Style};
use crate::scenario::Scenario;
use crate::sim::{simulate, Outcome, Sample};
use data::*;
use rayon::prelude::*;
use smasim_config::key;
use std::collections::HashMap;

pub use data::Relation;

/// One line of the paper-against-tool table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    pub figure: &'static str,
    pub case: &'static str,
    pub quantity: &'static str,
    pub unit: &'static str,
    pub relation: Relation,
    pub paper: f64,
    pub tool: f64,
    /// (tool − paper) / paper.
    pub relative_difference: f64,
    /// For bounds, whether the tool meets it; for "about", |difference| ≤ the file's `about_within`.
    pub agrees: bool,
    /// For "about", the largest |relative difference| that agrees (the file's `about_within`);
    /// None for a bound. In table.json a number, the relative difference the row allows: `about`
    /// agrees when |relative_difference| ≤ tolerance, a bound allows none (0: `at_least` agrees
    /// when tool ≥ paper, `at_most` when tool ≤ paper).
    #[serde(serialize_with = "relative_tolerance")]
    pub tolerance: Option<f64>,
}

/// A row's tolerance in table.json: the fraction "about" allows, 0 for a bound.
fn relative_tolerance<S: serde::Serializer>(
    tolerance: &Option<f64>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_f64(tolerance.unwrap_or(0.0))
}

impl Row {
    /// The row the file gives for `figure` and `case`, with the tool's value.
    fn new<T>(
        paper: &Paper,
        figure: &'static str,
        case: &'static str,
        spec: &'static RowSpec<T>,
        tool: f64,
    ) -> Self {
        Row::judged(
            [figure, case, &spec.quantity, &spec.unit],
            spec.relation,
            spec.paper,
            tool,
            paper.about_within,
        )
    }

    /// A row of `[figure, case, quantity, unit]` judged against the paper's value: a bound is met
    /// or not, "about" agrees when |tool − paper|/paper ≤ `about_within`.
    pub fn judged(
        [figure, case, quantity, unit]: [&'static str; 4],
        relation: Relation,
        paper: f64,
        tool: f64,
        about_within: f64,
    ) -> Self {
        let rel = (tool - paper) / paper;
        let agrees = match relation {
            Relation::About => rel.abs() <= about_within,
            Relation::AtLeast => tool >= paper,
            Relation::AtMost => tool <= paper,
        };
        Row {
            figure,
            case,
            quantity,
            unit,
            relation,
            paper,
            tool,
            relative_difference: rel,
            agrees,
            tolerance: (relation == Relation::About).then_some(about_within),
        }
    }

    /// The relation as the paper words it.
    pub fn relation_symbol(&self) -> &'static str {
        match self.relation {
            Relation::About => "≈",
            Relation::AtLeast => ">",
            Relation::AtMost => "<",
        }
    }

    /// What the row is judged against: "±20 %" for "about", "> 5 N" for a bound.
    pub fn tolerance_text(&self) -> String {
        match self.tolerance {
            Some(t) => format!("±{} %", crate::units::fmt_num(t * 100.0)),
            None => format!(
                "{} {}{}",
                self.relation_symbol(),
                crate::units::fmt_num(self.paper),
                unit_suffix(self.unit)
            ),
        }
    }

    /// The verdict in words: "within ±20 %" or "outside ±20 %"; "meets > 5 N" or "misses > 5 N".
    pub fn status(&self) -> String {
        let verdict = match (self.tolerance.is_some(), self.agrees) {
            (true, true) => "within",
            (true, false) => "outside",
            (false, true) => "meets",
            (false, false) => "misses",
        };
        format!("{verdict} {}", self.tolerance_text())
    }
}

/// " N" after a value for a unit, nothing for none ("–").
fn unit_suffix(unit: &str) -> String {
    match unit {
        "" | "–" | "-" => String::new(),
        u => format!(" {u}"),
    }
}

pub use crate::output::{percent, significant};

/// Which smasim wrote a report, and when: the version, the git commit it was built from (the
/// build script's, "unknown" outside a git checkout) and the date (UTC, RFC 3339; the
/// `SOURCE_DATE_EPOCH` seconds when that is set, for reproducible builds).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Provenance {
    pub version: String,
    pub commit: String,
    pub date: String,
}

impl Provenance {
    /// This build, now.
    pub fn current() -> Provenance {
        let now = std::env::var("SOURCE_DATE_EPOCH")
            .ok()
            .and_then(|s| s.trim().parse::<u64>().ok())
            .map(|s| std::time::UNIX_EPOCH + std::time::Duration::from_secs(s))
            .unwrap_or_else(std::time::SystemTime::now);
        Provenance {
            version: env!("CARGO_PKG_VERSION").to_string(),
            commit: option_env!("SMASIM_GIT_COMMIT")
                .unwrap_or("unknown")
                .to_string(),
            date: humantime::format_rfc3339_seconds(now).to_string(),
        }
    }
}

/// A figure of the reproduction: file stem, paper figure label and chart.
#[derive(Debug, Clone)]
pub struct Figure {
    pub stem: String,
    pub label: String,
    pub chart: Chart,
    /// Where the figure and the table differ on purpose (Fig. 2: with and without latent heat).
    pub note: Option<String>,
}

/// The current a case needs for the paper's rise time, with what that current implies.
#[allow(non_snake_case)]
#[derive(Debug, Clone, serde::Serialize)]
pub struct SpeedRow {
    pub case: &'static str,
    /// The paper's rise time, s.
    pub paper_rise_time_s: f64,
    /// Current per fibre whose simulated rise (blocked at rest) is the paper's, A.
    pub current_per_fiber_A: f64,
    /// The same at the terminals (all parallel paths), A.
    pub terminal_current_A: f64,
    /// Simulated rise and cooling (in still air) at that current, s.
    pub rise_time_s: Option<f64>,
    pub cooling_time_s: Option<f64>,
    /// Steady temperature rise C i²/a that current would reach if held, K.
    pub steady_rise_K: f64,
}

/// A comparison of SMA actuators with another technology in one envelope (LGH97 §4.3–4.4).
#[derive(Debug, Clone, serde::Serialize)]
pub struct ComparisonTable {
    pub title: String,
    pub rows: Vec<crate::compare::Row>,
    /// Figures the paper quotes without a model here: (what, maximum force in N).
    pub quoted: Vec<(String, f64)>,
}

/// Everything `reproduce` computed.
#[derive(Debug, Clone, Default)]
pub struct Reproduction {
    pub rows: Vec<Row>,
    pub figures: Vec<Figure>,
    /// Integrator steps and simulations run, for the record.
    pub simulations: usize,
    /// What the figures imply that the paper does not say (fibre stresses above the long-life figure).
    pub warnings: Vec<String>,
    pub speeds: Vec<SpeedRow>,
    pub comparisons: Vec<ComparisonTable>,
}

/// The embedded example `name` as a configuration.
pub fn example_config(name: &str) -> Result<Config> {
    let ex = example(name)
        .ok_or_else(|| Error::Input(crate::examples::unknown_example_message(name)))?;
    Ok(Config::from_str(&format!("{name}.toml"), ex.text, None)?)
}

fn build(cfg: &Config) -> Result<Scenario> {
    let mut sc = cfg.build()?.scenario;
    if sc.name.is_empty() {
        sc.name = "scenario".into();
    }
    Ok(sc)
}

fn with(cfg: &Config, sets: &[String]) -> Result<Scenario> {
    let mut c = cfg.clone();
    for s in sets {
        c.set(s)?;
    }
    build(&c)
}

/// A series of (time in s, value) from a run.
fn series_of(out: &Outcome, f: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    out.samples.iter().map(|s| (s.time, f(s))).collect()
}

/// Runs every case of the paper and gathers the table and the figures.
pub fn reproduce(progress: &(dyn Fn(&str) + Sync)) -> Result<Reproduction> {
    let paper = data::paper()?;
    let mut rep = Reproduction::default();
    progress(&paper.thermal.progress);
    for case in &paper.thermal.cases {
        thermal(paper, case, &mut rep)?;
    }
    let fd = &paper.force_displacement;
    progress(&fd.progress);
    for case in &fd.cases {
        force_displacement(paper, fd, case, &mut rep)?;
    }
    progress(&paper.open_loop.progress);
    for case in &paper.open_loop.cases {
        open_loop(case, &mut rep)?;
    }
    progress(&paper.comparisons.progress);
    comparisons(paper, &mut rep)?;
    for case in &paper.design_curves {
        design_curves(paper, case, &mut rep)?;
    }
    Ok(rep)
}

impl Pulses {
    /// The runs of the family: each one's series label and `--set` settings (the varied one first).
    fn members(&self) -> Result<Vec<(String, Vec<String>)>> {
        let current = |i: f64| format!("{current}={i}", current = key::drive::current);
        let width = |w: f64| format!("{width}={w}", width = key::drive::width);
        let fixed = |v: Vec<String>, other: Option<String>| v.into_iter().chain(other).collect();
        match (&self.current, &self.width) {
            (Some(Values::Steps(is)), None | Some(Values::One(_))) => {
                let w = match &self.width {
                    Some(Values::One(w)) => Some(width(w.0)),
                    _ => None,
                };
                Ok((is.values().into_iter())
                    .map(|i| (format!("{i:.1} A"), fixed(vec![current(i)], w.clone())))
                    .collect())
            }
            (None | Some(Values::One(_)), Some(Values::Steps(ws))) => {
                let i = match &self.current {
                    Some(Values::One(i)) => Some(current(i.0)),
                    _ => None,
                };
                Ok((ws.values().into_iter())
                    .map(|w| {
                        (
                            format!("{:.0} ms", w * 1e3),
                            fixed(vec![width(w)], i.clone()),
                        )
                    })
                    .collect())
            }
            _ => Err(Error::Input(format!(
                "pulses of `{}`: exactly one of current and width must be a family",
                self.example
            ))),
        }
    }

    /// Every run of the family: its label, the outcome, and `also(settings)` of the same settings.
    fn run<T: Send>(
        &self,
        also: impl Fn(&Config, &[String]) -> Result<T> + Sync,
    ) -> Result<Vec<(String, Outcome, T)>> {
        let cfg = example_config(&self.example)?;
        let runs: Vec<Result<(String, Outcome, T)>> = (self.members()?.into_par_iter())
            .map(|(label, sets)| Ok((label, simulate(&with(&cfg, &sets)?)?, also(&cfg, &sets)?)))
            .collect();
        runs.into_iter().collect()
    }
}

/// A figure from a chart the file names.
fn figure(label: &str, stem: &str, chart: Chart) -> Figure {
    Figure {
        stem: stem.into(),
        label: label.into(),
        chart,
        note: None,
    }
}

/// Fig. 2: a pulse family on one fibre; the temperatures, and each run's peak rise without latent
/// heat (PHYSICS §8.1) for the rows.
fn thermal(paper: &Paper, case: &'static Thermal, rep: &mut Reproduction) -> Result<()> {
    let runs = case.pulses.run(|cfg, sets| {
        let dry = with(
            cfg,
            &[sets, &[format!("{}=0", key::material::latent_heat)]].concat(),
        )?;
        Ok(simulate(&dry)?.summary.peak_temperature_C - (dry.environment.ambient - ZERO_CELSIUS))
    })?;
    let mut chart = Chart::new(&case.chart.title, "time (s)", "temperature (°C)");
    for (label, out, _) in &runs {
        rep.simulations += 2;
        let temperature = series_of(out, |s| s.temperature - ZERO_CELSIUS);
        chart = chart.series(label, temperature, Style::Line);
    }
    rep.figures.push(Figure {
        note: case.note.clone(),
        ..figure(&case.figure, &case.chart.stem, chart)
    });
    for r in &case.rows {
        let run = match r.tool {
            ThermalTool::RiseAtFirst => runs.first(),
            ThermalTool::RiseAtLast => runs.last(),
        };
        let rise = run
            .ok_or_else(|| Error::Input(format!("{}: no runs", case.figure)))?
            .2;
        rep.rows
            .push(Row::new(paper, &case.figure, &case.case, r, rise));
    }
    Ok(())
}

/// Figs. 7, 10, 11: one design's force–displacement curves at fixed fractions, its rows and a
/// warning when its hot stress exceeds the long-life figure.
fn force_displacement(
    paper: &Paper,
    fd: &ForceDisplacementSection,
    case: &'static ForceDisplacement,
    rep: &mut Reproduction,
) -> Result<()> {
    let sc = build(&example_config(&case.example)?)?;
    let chk = check(&sc)?;
    let rest = chk.free_stroke_m;
    if chk.hot_stress_Pa > crate::check::LONG_LIFE_STRESS {
        rep.warnings.push(format!(
            "{}: the hot force at the stroke means {:.0} MPa in the fibres, above the {:.0} MPa long-life figure",
            case.case,
            chk.hot_stress_Pa / 1e6,
            crate::check::LONG_LIFE_STRESS / 1e6
        ));
    }
    let xs = extensions(fd.extension * rest, fd.points, Some(rest));
    let families: Vec<Family> = fd.fractions.iter().map(|&x| Family::Fraction(x)).collect();
    let mut chart = Chart::new(
        format!(
            "LGH97 {}: {} (stroke {:.2} mm)",
            case.figure,
            case.case,
            rest * 1e3
        ),
        "extension from the memorized length (mm)",
        "force (N)",
    );
    for c in &curves(&sc, &families, &xs) {
        let Family::Fraction(xi) = c.family else {
            continue;
        };
        let points = c.points.iter().map(|p| (p.displacement_m * 1e3, p.force_N));
        chart = chart.series(format!("ξ = {xi:.2}"), points, Style::Line);
    }
    let label = format!("{:.1} N at the stroke", chk.hot_force_N);
    chart = chart.marker(rest * 1e3, chk.hot_force_N, label);
    rep.figures.push(figure(&case.figure, &case.stem, chart));
    for r in &case.rows {
        let tool = match (r.tool, &sc.actuator.geometry) {
            (DesignTool::HotForce, _) => chk.hot_force_N,
            (DesignTool::Strain, _) => chk.prestrain * 100.0,
            (DesignTool::Gain, _) => chk.gain,
            (DesignTool::LinearisedStrain, Geometry::Woven(w)) => w.linearised_strain(rest) * 100.0,
            (DesignTool::LinearisedStrain, _) => continue,
        };
        rep.rows
            .push(Row::new(paper, &case.figure, &case.case, r, tool));
    }
    Ok(())
}

/// Figs. 8/9: a family of open-loop runs; the strokes.
fn open_loop(case: &OpenLoop, rep: &mut Reproduction) -> Result<()> {
    let runs = case.pulses.run(|_, _| Ok(()))?;
    let mut chart = Chart::new(&case.chart.title, "time (s)", "stroke (mm)");
    for (label, out, ()) in &runs {
        rep.simulations += 1;
        chart = chart.series(label, series_of(out, |s| s.stroke * 1e3), Style::Line);
    }
    rep.figures
        .push(figure(&case.figure, &case.chart.stem, chart));
    Ok(())
}

/// The material of the cases not built from an example.
fn material(paper: &Paper) -> Result<Material> {
    crate::config::preset(&paper.material)
        .map(|p| p.material)
        .ok_or_else(|| Error::Input(format!("the {} preset is missing", paper.material)))
}

/// Still air at 20 °C, where the comparisons' speeds are simulated.
fn still_air(current_per_fiber: f64) -> Speed {
    Speed {
        current_per_fiber,
        ambient: crate::constants::ROOM_TEMPERATURE,
        cooling: Cooling::Natural(Fluid::Air),
        // LGH97's model (the lgh97 preset's defaults)
        model: crate::design::Model::default(),
    }
}

/// The actuator of an embedded example.
fn actuator(example: &str) -> Result<ActuatorSpec> {
    Ok(build(&example_config(example)?)?.actuator)
}

/// The default current per fibre of an actuator in still air, A.
fn default_current(m: &Material, spec: &ActuatorSpec) -> f64 {
    let air = still_air(1.0);
    crate::compare::default_current(m, spec.geometry.fiber_diameter(), air.ambient, &air.cooling)
}

/// §4.3–4.4: the currents per fibre that give the paper's rise times (Brent's method on the
/// simulated rise, bracketed by 1–40 × the default current), then each comparison.
fn comparisons(paper: &'static Paper, rep: &mut Reproduction) -> Result<()> {
    let m = material(paper)?;
    let mut currents = HashMap::new();
    for rt in &paper.comparisons.rise_times {
        let spec = actuator(&rt.example)?;
        let i0 = default_current(&m, &spec);
        let i = transient::current_for_rise(&m, &spec, &still_air(1.0), rt.paper.0, i0, 40.0 * i0)?;
        let sp = still_air(i);
        let res = transient::speed_of(&m, &spec, &sp)?;
        let (c, a) =
            crate::design::speed::heating_constants(&m, spec.geometry.fiber_diameter(), &sp);
        rep.speeds.push(SpeedRow {
            case: &rt.case,
            paper_rise_time_s: rt.paper.0,
            current_per_fiber_A: i,
            terminal_current_A: i * spec.paths as f64,
            rise_time_s: res.rise_time,
            cooling_time_s: res.cooling_time,
            steady_rise_K: c * i * i / a,
        });
        currents.insert(rt.example.as_str(), i);
    }
    for case in &paper.comparisons.cases {
        comparison(paper, &m, &currents, case, rep)?;
    }
    Ok(())
}

/// The other actuator of a comparison, built.
enum OtherActuator {
    Solenoid(Solenoid),
    McKibben(McKibben),
}

impl OtherActuator {
    fn new(kind: OtherKind) -> Self {
        match kind {
            OtherKind::Solenoid => OtherActuator::Solenoid(Solenoid::microgripper()),
            OtherKind::Mckibben => OtherActuator::McKibben(McKibben::bridgestone()),
        }
    }

    fn comparable(&self) -> &dyn Comparable {
        match self {
            OtherActuator::Solenoid(s) => s,
            OtherActuator::McKibben(k) => k,
        }
    }

    fn rated_max_force(&self) -> Option<f64> {
        match self {
            OtherActuator::Solenoid(_) => None,
            OtherActuator::McKibben(k) => Some(k.rated_max_force()),
        }
    }
}

/// A comparison row's value for an actuator at the comparison's stroke, N.
fn compare_tool(
    tool: CompareTool,
    a: &dyn Comparable,
    other: Option<&OtherActuator>,
    stroke: f64,
) -> Result<f64> {
    let r = table_row(a, stroke);
    match tool {
        CompareTool::ForceAtStroke => Ok(r.force_at_stroke_N.unwrap_or(f64::NAN)),
        CompareTool::MaxForce => Ok(r.max_force_N.unwrap_or(f64::NAN)),
        CompareTool::RatedMaxForce => {
            other
                .and_then(OtherActuator::rated_max_force)
                .ok_or_else(|| {
                    Error::Input("rated_max_force applies to the McKibben muscle only".into())
                })
        }
    }
}

/// One comparison: the SMA actuators at their currents (the rise-time current where the paper
/// quotes a rise, else the default) against the other actuator; the chart, rows and table.
fn comparison(
    paper: &Paper,
    m: &Material,
    currents: &HashMap<&str, f64>,
    case: &'static Comparison,
    rep: &mut Reproduction,
) -> Result<()> {
    let stroke = case.stroke.0;
    let mut smas = Vec::new();
    for s in &case.sma {
        let spec = actuator(&s.example)?;
        let i = (currents.get(s.example.as_str()).copied())
            .unwrap_or_else(|| default_current(m, &spec));
        let rise = transient::rise_time(m, &spec, &still_air(i))?;
        let name = format!("{} at {:.2} A per fibre", s.name, i);
        smas.push(SmaActuator::new(name, m, spec, s.envelope.0, rise, i));
    }
    let other = OtherActuator::new(case.other.kind);
    let mut list: Vec<&dyn Comparable> = smas.iter().map(|a| a as &dyn Comparable).collect();
    list.push(other.comparable());
    let chart = force_travel_chart(&case.chart.title, &list, None);
    rep.figures
        .push(figure(&case.figure, &case.chart.stem, chart));
    for r in &case.other.rows {
        let tool = compare_tool(r.tool, other.comparable(), Some(&other), stroke)?;
        rep.rows
            .push(Row::new(paper, &case.figure, &case.other.case, r, tool));
    }
    for (s, a) in case.sma.iter().zip(&smas) {
        for r in &s.rows {
            let who = s.case.as_deref().ok_or_else(|| {
                Error::Input(format!(
                    "{}: rows about `{}` need its case",
                    case.figure, s.example
                ))
            })?;
            let tool = compare_tool(r.tool, a, None, stroke)?;
            rep.rows.push(Row::new(paper, &case.figure, who, r, tool));
        }
    }
    rep.comparisons.push(ComparisonTable {
        title: case.title.clone(),
        rows: list.iter().map(|x| table_row(*x, stroke)).collect(),
        quoted: (case.quoted.iter())
            .map(|q| (q.name.clone(), q.max_force.0))
            .collect(),
    });
    Ok(())
}

/// Fig. 6: hot pull at a stroke of a design class against the rest length, with the two roots of
/// the required force, and against the number of disks at one length.
fn design_curves(paper: &Paper, case: &DesignCurves, rep: &mut Reproduction) -> Result<()> {
    use crate::design::{force_vs_disks, force_vs_length, length_roots};
    let m = material(paper)?;
    let choice = case.choice.choice();
    let (stroke, f_req) = (case.stroke.0, case.required_force.0);
    let lengths = case.lengths.values();
    let curve = force_vs_length(&m, &choice, stroke, &lengths)?;
    let roots = length_roots(&m, &choice, stroke, f_req)?;
    let last = lengths.last().copied().unwrap_or(0.0);
    let lc = &case.length_chart;
    let mut left = Chart::new(
        &lc.title,
        "actuator length (mm)",
        "hot force at the stroke (N)",
    )
    .series(
        &lc.series,
        curve.iter().map(|p| (p.length_m * 1e3, p.force_N)),
        Style::Line,
    )
    .series(
        format!("required {f_req} N"),
        [(0.0, f_req), (last * 1e3, f_req)],
        Style::Dashed,
    );
    for (r, side) in [(roots.shorter_m, "shorter"), (roots.longer_m, "longer")] {
        if let Some(l) = r {
            left = left.marker(l * 1e3, f_req, format!("{side} root {:.2} mm", l * 1e3));
        }
    }
    left = left.marker(
        roots.max_force_length_m * 1e3,
        roots.max_force_N,
        format!("peak {:.2} N", roots.max_force_N),
    );
    rep.figures.push(figure(&case.figure, &lc.stem, left));
    let [d0, d1] = case.disks;
    let disks = force_vs_disks(&m, &choice, stroke, case.disks_length.0, d0..=d1)?;
    let dc = &case.disks_chart;
    let right = Chart::new(&dc.title, "disks", "hot force at the stroke (N)").series(
        &dc.series,
        disks.iter().map(|p| (p.disks as f64, p.force_N)),
        Style::LinePoints,
    );
    rep.figures.push(figure(&case.figure, &dc.stem, right));
    Ok(())
}

/// Escapes text for HTML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The self-contained HTML report: every figure inline (the SVG text given per stem), labelled with
/// the paper's figure number and linked to its PNG, the paper-against-tool table, rise times and the
/// comparisons. `svg(stem)` returns the SVG of a written figure. Stamped with this build's
/// [`Provenance`].
pub fn html_report(rep: &Reproduction, svg: &dyn Fn(&str) -> Option<String>) -> String {
    html_report_with(rep, svg, &Provenance::current())
}

/// A figure's one caption: its label and its chart's title without the "LGH97 <label>" the title
/// repeats ("Fig. 2: 100 µm fibre, 50 ms pulses", not "Fig. 2: LGH97 Fig. 2: …").
pub fn caption(label: &str, title: &str) -> String {
    let rest = title
        .strip_prefix("LGH97 ")
        .unwrap_or(title)
        .strip_prefix(label)
        .map(|r| r.trim_start_matches(':').trim_start());
    match rest {
        // "Figs. 8/9 (left): …" keeps its qualifier next to the label
        Some(r) if r.starts_with('(') => format!("{label} {r}"),
        Some("") => label.to_string(),
        Some(r) => format!("{label}: {r}"),
        None => format!("{label}: {title}"),
    }
}

/// As [`html_report`], stamped with the given provenance.
pub fn html_report_with(
    rep: &Reproduction,
    svg: &dyn Fn(&str) -> Option<String>,
    provenance: &Provenance,
) -> String {
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>smasim: LGH97 reproduced</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}td:first-child,td:nth-child(2),td:nth-child(3),th{text-align:left}td.status{text-align:left}.differs{background:#fde2e2}.ok{background:#e6f4e6}figure{margin:2em 0}figure svg{width:100%;height:auto}figcaption{font-weight:bold}.note{font-style:italic}.provenance{color:#555}</style></head><body>\n");
    h.push_str("<h1>Lu, Grant &amp; Hayward (ICRA 1997), reproduced by smasim</h1>\n");
    h.push_str(&format!(
        "<p class=\"provenance\">smasim {}, commit {}, written {}</p>\n",
        esc(&provenance.version),
        esc(&provenance.commit),
        esc(&provenance.date)
    ));
    h.push_str("<p>Every case study of the paper run from the embedded examples. The reconstructions the paper leaves open are stated in each example file. Relative difference = (smasim − paper)/paper. A figure the paper gives as about (≈) agrees when the difference is within the tolerance; a bound (&gt;, &lt;) is met or missed. smasim's values are shown to three significant figures (table.json has them in full).</p>\n");
    rows_table(&mut h, rep);
    speeds_table(&mut h, rep);
    comparison_tables(&mut h, rep);
    figures(&mut h, rep, svg);
    h.push_str("</body></html>\n");
    h
}

/// The report's table of the paper's figures beside smasim's, and the reproduction's notes.
fn rows_table(h: &mut String, rep: &Reproduction) {
    h.push_str("<h2>The paper's figures beside smasim's</h2>\n<table><tr><th>figure</th><th>case</th><th>quantity</th><th>paper</th><th>smasim</th><th>difference</th><th>tolerance</th><th>status</th></tr>\n");
    for r in &rep.rows {
        let class = if r.agrees { "ok" } else { "differs" };
        h.push_str(&format!(
            "<tr class=\"{class}\"><td>{}</td><td>{}</td><td>{} ({})</td><td>{} {}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"status\">{}</td></tr>\n",
            esc(r.figure),
            esc(r.case),
            esc(r.quantity),
            esc(r.unit),
            esc(r.relation_symbol()),
            crate::units::fmt_num(r.paper),
            significant(r.tool, 3),
            percent(r.relative_difference),
            esc(&r.tolerance_text()),
            esc(&r.status())
        ));
    }
    h.push_str("</table>\n");
    if !rep.warnings.is_empty() {
        h.push_str("<ul>");
        for w in &rep.warnings {
            h.push_str(&format!("<li>{}</li>", esc(w)));
        }
        h.push_str("</ul>\n");
    }
}

/// The report's table of rise times and the current they need.
fn speeds_table(h: &mut String, rep: &Reproduction) {
    h.push_str("<h2>Rise times and the current they need (still air, output held at its rest length)</h2>\n<table><tr><th>case</th><th>paper rise</th><th>current per fibre</th><th>terminal current</th><th>simulated rise</th><th>cooling</th><th>steady C i²/a if held</th></tr>\n");
    let unit = |x: Option<f64>, k: f64, u: &str| {
        x.map_or("—".into(), |v| format!("{} {u}", significant(v * k, 3)))
    };
    for s in &rep.speeds {
        h.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            esc(s.case),
            unit(Some(s.paper_rise_time_s), 1e3, "ms"),
            unit(Some(s.current_per_fiber_A), 1.0, "A"),
            unit(Some(s.terminal_current_A), 1.0, "A"),
            unit(s.rise_time_s, 1e3, "ms"),
            unit(s.cooling_time_s, 1e3, "ms"),
            unit(Some(s.steady_rise_K), 1.0, "K")
        ));
    }
    h.push_str("</table>\n");
}

/// The report's tables of the comparisons with the other actuators.
fn comparison_tables(h: &mut String, rep: &Reproduction) {
    for c in &rep.comparisons {
        h.push_str(&format!("<h2>{}</h2>\n<table><tr><th>kind</th><th>actuator</th><th>force at the stroke (N)</th><th>max force (N)</th><th>stroke (mm)</th><th>mass (g)</th><th>rise (ms)</th><th>work (mJ)</th><th>work/mass (J/kg)</th><th>power (W)</th></tr>\n", esc(&c.title)));
        let f = |x: Option<f64>, k: f64| x.map_or("—".into(), |v| significant(v * k, 3));
        for r in &c.rows {
            h.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                r.kind, esc(&r.name), f(r.force_at_stroke_N, 1.0), f(r.max_force_N, 1.0), f(r.stroke_m, 1e3), f(r.mass_kg, 1e3),
                f(r.rise_time_s, 1e3), f(r.work_J, 1e3), f(r.work_per_mass_J_per_kg, 1.0), f(r.power_W, 1.0)
            ));
        }
        for (what, force) in &c.quoted {
            h.push_str(&format!("<tr><td>quoted</td><td>{}</td><td>—</td><td>{}</td><td colspan=\"6\">as quoted by LGH97</td></tr>\n", esc(what), significant(*force, 3)));
        }
        h.push_str("</table>\n");
    }
}

/// The report's figures, each its SVG inline (where it was written), its note and its files.
fn figures(h: &mut String, rep: &Reproduction, svg: &dyn Fn(&str) -> Option<String>) {
    h.push_str("<h2>Figures</h2>\n");
    for f in &rep.figures {
        h.push_str(&format!(
            "<figure id=\"{}\"><figcaption>{}</figcaption>\n",
            esc(&f.stem),
            esc(&caption(&f.label, &f.chart.title))
        ));
        match svg(&f.stem) {
            Some(s) => {
                let body = s.find("<svg").map_or(s.as_str(), |k| &s[k..]);
                h.push_str(body);
            }
            None => h.push_str("<p>(figure not written)</p>"),
        }
        if let Some(note) = &f.note {
            h.push_str(&format!("\n<p class=\"note\">{}</p>", esc(note)));
        }
        h.push_str(&format!(
            "\n<p><a href=\"{0}.png\">{0}.png</a> · <a href=\"{0}.svg\">{0}.svg</a></p></figure>\n",
            esc(&f.stem)
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_rounded_to_three_figures() {
        assert_eq!(significant(52.8841, 3), "52.9");
        assert_eq!(significant(176.9558, 3), "177");
        assert_eq!(significant(0.85436, 3), "0.854");
        assert_eq!(significant(3.4004, 3), "3.40");
        assert_eq!(significant(999.96, 3), "1000");
        assert_eq!(significant(-0.0012345, 2), "\u{2212}0.0012");
        assert_eq!(percent(-0.00002), "0.0 %");
        assert_eq!(percent(0.1331), "+13.3 %");
        assert_eq!(percent(-0.0022), "\u{2212}0.2 %");
    }

    #[test]
    fn captions_say_the_label_once() {
        assert_eq!(
            caption("Fig. 2", "LGH97 Fig. 2: 100 µm fibre, 50 ms pulses"),
            "Fig. 2: 100 µm fibre, 50 ms pulses"
        );
        assert_eq!(
            caption(
                "Figs. 8/9",
                "LGH97 Figs. 8/9 (left): 50 ms pulses, 4.2–7.8 A"
            ),
            "Figs. 8/9 (left): 50 ms pulses, 4.2–7.8 A"
        );
        assert_eq!(
            caption("§4.3", "SMA against a solenoid"),
            "§4.3: SMA against a solenoid"
        );
    }
}
