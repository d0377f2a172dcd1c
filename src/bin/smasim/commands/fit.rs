//! `smasim fit isobaric|thermal|response`: calibrate a configuration against measured data.

use super::common::{merge_fragments, out_dir, print_json, report_written, warn_all, ScenarioArgs};
use clap::{Args, Subcommand};
use smasim::calibrate::{self, Calibration, IsobaricSpec, Request, Settings, TraceData};
use smasim::config::key;
use smasim::config::Config;
use smasim::data::{file_argument, Dataset, Quantity};
use smasim::fit::Options;
use smasim::fit_report;
use smasim::model::thermal::ZERO_CELSIUS;
use smasim::output::write_json;
use smasim::plot::{write_panels, Chart, Style};
use smasim::units::{format_quantity, Dimension};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct FitArgs {
    #[command(subcommand)]
    pub kind: FitKind,
}

#[derive(Debug, Subcommand)]
pub enum FitKind {
    /// Transformation temperatures, stress slopes and the transformation-strain law (H_sat, σ_H; ε_L under the older laws) from isobaric thermal cycles
    Isobaric(IsobaricArgs),
    /// The cooling (h, or the lumped C and a) and the resistivities from a heating trace
    Thermal(ThermalArgs),
    /// Any numeric configuration keys against any measured trace columns
    Response(ResponseArgs),
}

/// Options every fit takes.
#[derive(Debug, Args, Clone)]
pub struct Common {
    /// Output directory for fit.json and the plots (default out/fit/)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the fit as JSON on stdout instead of the table
    #[arg(long)]
    pub json: bool,
    /// Write the fitted keys (with units and their covariance) as a configuration fragment, for `--with`
    #[arg(long, value_name = "FILE")]
    pub write: Option<PathBuf>,
    /// Skip the plots
    #[arg(long)]
    pub no_plots: bool,
    /// Starts of the optimiser: the configured values and seeded draws inside the bounds
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=calibrate::MAX_STARTS as i64))]
    pub starts: u32,
    /// Seed of the extra starts
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

#[derive(Debug, Args)]
pub struct IsobaricArgs {
    /// Data files: strain against temperature at one stress (FILE@150MPa) or with a stress column
    #[arg(value_name = "FILE", required = true)]
    pub files: Vec<String>,
    /// Material preset to start from
    #[arg(
        long,
        value_name = "NAME",
        default_value = "flexinol-lt",
        conflicts_with = "config"
    )]
    pub material: String,
    /// Start from this configuration's material instead of a preset
    #[arg(long, value_name = "CONFIG")]
    pub config: Option<PathBuf>,
    /// Merge a configuration fragment over the start (repeatable, later wins)
    #[arg(long = "with", value_name = "FRAGMENT")]
    pub with: Vec<PathBuf>,
    #[arg(long = "set", value_name = "KEY=VALUE", help = format!(
        "Override a start value (repeatable), e.g. --set {}=60C",
        key::material::austenite_start
    ))]
    pub set: Vec<String>,
    /// Fit the austenite and martensite moduli too
    #[arg(long)]
    pub moduli: bool,
    /// Fit a further material parameter, or bound one: KEY or KEY=LOW..HIGH in the key's units
    #[arg(long = "param", value_name = "KEY[=LOW..HIGH]")]
    pub param: Vec<String>,
    /// Keep a parameter at its start value (repeatable)
    #[arg(long = "fix", value_name = "KEY")]
    pub fix: Vec<String>,
    #[command(flatten)]
    pub common: Common,
}

#[derive(Debug, Args)]
pub struct ThermalArgs {
    /// CONFIG DATA: the configuration (the wire, its surroundings and the start values; or
    /// --example NAME instead) and the measured trace: time_s, current_A or voltage_V, and
    /// temperature_C or resistance_ohm
    #[arg(value_name = "CONFIG DATA", num_args = 1..=2, required = true)]
    pub inputs: Vec<PathBuf>,
    /// Fit these keys instead of the default cooling and resistivity keys: KEY or KEY=LOW..HIGH
    #[arg(long = "param", value_name = "KEY[=LOW..HIGH]")]
    pub param: Vec<String>,
    #[command(flatten)]
    pub source: Sources,
    #[command(flatten)]
    pub common: Common,
}

#[derive(Debug, Args)]
pub struct ResponseArgs {
    /// CONFIG DATA: the configuration (the actuator, its load and the start values; or --example
    /// NAME instead) and the measured trace: time_s, the drive (current_A, voltage_V or a
    /// temperature) and the measured columns
    #[arg(value_name = "CONFIG DATA", num_args = 1..=2, required = true)]
    pub inputs: Vec<PathBuf>,
    /// A numeric configuration key to fit: KEY or KEY=LOW..HIGH in the key's units (repeatable)
    #[arg(long = "param", value_name = "KEY[=LOW..HIGH]", required = true)]
    pub param: Vec<String>,
    /// Fit only these measured columns (stroke, force, temperature, resistance, strain); default all
    #[arg(long = "target", value_name = "COLUMN")]
    pub target: Vec<String>,
    #[command(flatten)]
    pub source: Sources,
    #[command(flatten)]
    pub common: Common,
}

/// Fragments and overrides over CONFIG.
#[derive(Debug, Args, Clone)]
pub struct Sources {
    /// Use an embedded example as CONFIG (then the only file given is DATA)
    #[arg(long, value_name = "NAME")]
    pub example: Option<String>,
    /// Merge a configuration fragment over CONFIG (repeatable, later wins; --set wins over all)
    #[arg(long = "with", value_name = "FRAGMENT")]
    pub with: Vec<PathBuf>,
    /// Override a configuration value by its dotted key (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// The scenario arguments and the data file of `CONFIG DATA` or `--example NAME DATA`.
fn scenario_args(
    inputs: &[PathBuf],
    s: &Sources,
) -> Result<(ScenarioArgs, PathBuf), smasim::Error> {
    let (config, data) = match (inputs, &s.example) {
        ([c, d], None) => (Some(c.clone()), d.clone()),
        ([d], Some(_)) => (None, d.clone()),
        ([_], None) => {
            return Err(smasim::Error::Input(
                "expected CONFIG DATA (or --example NAME DATA)".into(),
            ))
        }
        _ => {
            return Err(smasim::Error::Input(
                "with --example NAME give only the DATA file".into(),
            ))
        }
    };
    Ok((
        ScenarioArgs {
            config,
            example: s.example.clone(),
            set: s.set.clone(),
            with: s.with.clone(),
        },
        data,
    ))
}

pub fn exec(args: FitArgs) -> anyhow::Result<u8> {
    match args.kind {
        FitKind::Isobaric(a) => isobaric(a),
        FitKind::Thermal(a) => thermal(a),
        FitKind::Response(a) => response(a),
    }
}

fn settings_options(c: &Common) -> Options {
    let mut o = Settings::default().options;
    o.starts = c.starts as usize;
    o.seed = c.seed;
    o
}

/// Runs a fit with a progress bar on a terminal.
fn with_progress<T>(
    c: &Common,
    run: impl FnOnce(&Settings) -> Result<T, calibrate::CalibrationError>,
) -> Result<T, smasim::Error> {
    let options = settings_options(c);
    let bar = if std::io::stderr().is_terminal() {
        let total = (options.max_evaluations * options.starts) as u64;
        let b = indicatif::ProgressBar::new(total);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "fitting [{bar:30}] {pos} evaluations ({elapsed})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        Some(b)
    } else {
        None
    };
    let observe = |n: usize| {
        if let Some(b) = &bar {
            b.set_position(n as u64);
        }
    };
    let settings = Settings {
        options,
        observe: &observe,
    };
    let r = run(&settings);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    r.map_err(smasim::Error::from)
}

fn requests(texts: &[String]) -> Result<Vec<Request>, smasim::Error> {
    texts
        .iter()
        .map(|t| Request::parse(t).map_err(smasim::Error::from))
        .collect()
}

fn isobaric(a: IsobaricArgs) -> anyhow::Result<u8> {
    let given = match &a.config {
        Some(p) => Some(Config::from_file(p).map_err(smasim::Error::from)?),
        None => None,
    };
    let mut config = fit_report::isobaric_start(given.as_ref(), &a.material)?;
    merge_fragments(&mut config, &a.with)?;
    for s in &a.set {
        config.set(s).map_err(smasim::Error::from)?;
    }
    let built = config.build().map_err(smasim::Error::from)?;
    warn_all(&built.warnings);
    let mut files = Vec::new();
    for f in &a.files {
        let (path, stress) = file_argument(f).map_err(smasim::Error::from)?;
        let d = Dataset::from_file(&path).map_err(smasim::Error::from)?;
        files.push((d, stress));
    }
    let spec = IsobaricSpec {
        moduli: a.moduli,
        extra: requests(&a.param)?,
        fixed: a.fix.clone(),
    };
    let cal = with_progress(&a.common, |s| {
        calibrate::isobaric(&built.scenario, &files, &spec, s)
    })?;
    finish("isobaric", &a.common, &cal)
}

fn thermal(a: ThermalArgs) -> anyhow::Result<u8> {
    let (sargs, data_path) = scenario_args(&a.inputs, &a.source)?;
    let loaded = sargs.load()?;
    warn_all(&loaded.warnings);
    let data = Dataset::from_file(&data_path).map_err(smasim::Error::from)?;
    let (config, trace, reqs, note) =
        fit_report::thermal_setup(&loaded.config, data, &requests(&a.param)?)?;
    if let Some(n) = note {
        eprintln!("note: {n}");
    }
    run_trace("thermal", &a.common, &config, &trace, &reqs)
}

fn response(a: ResponseArgs) -> anyhow::Result<u8> {
    let (sargs, data_path) = scenario_args(&a.inputs, &a.source)?;
    let loaded = sargs.load()?;
    warn_all(&loaded.warnings);
    let data = Dataset::from_file(&data_path).map_err(smasim::Error::from)?;
    let reqs = requests(&a.param)?;
    let targets = a
        .target
        .iter()
        .map(|t| fit_report::target(t))
        .collect::<Result<Vec<_>, _>>()?;
    let (config, trace) = fit_report::response_setup(&loaded.config, data, &reqs, &targets)?;
    run_trace("response", &a.common, &config, &trace, &reqs)
}

/// Fits `reqs` to a measured trace and writes the outputs (`thermal` and `response`).
fn run_trace(
    command: &str,
    c: &Common,
    config: &Config,
    trace: &TraceData,
    reqs: &[Request],
) -> anyhow::Result<u8> {
    let cal = with_progress(c, |s| calibrate::trace(config, trace, reqs, s))?;
    finish(command, c, &cal)
}

/// A value for the table: in the key's readable unit (a temperature in °C, its error in K).
fn show(v: f64, dim: Dimension, difference: bool) -> String {
    let d = if difference && dim == Dimension::Temperature {
        Dimension::TemperatureDifference
    } else {
        dim
    };
    format_quantity(v, d)
}

/// The quantity's SI unit and a readable scale for tables and plots.
fn readable(q: Quantity) -> (f64, f64, &'static str) {
    match q {
        Quantity::Temperature => (1.0, -ZERO_CELSIUS, "°C"),
        Quantity::Strain => (100.0, 0.0, "%"),
        Quantity::Stroke => (1e3, 0.0, "mm"),
        Quantity::Time => (1.0, 0.0, "s"),
        Quantity::Stress => (1e-6, 0.0, "MPa"),
        other => (1.0, 0.0, other.unit()),
    }
}

fn finish(command: &str, c: &Common, cal: &Calibration) -> anyhow::Result<u8> {
    let warnings = fit_report::warnings(command, cal);
    warn_all(&warnings);
    let json = fit_report::json(command, cal, &warnings);
    let set = smasim::output::OutputSet::begin(&out_dir(&c.out, "fit"))?;
    let dir = set.dir().to_path_buf();
    let mut written = Vec::new();
    let jp = dir.join("fit.json");
    write_json(&jp, &json)?;
    written.push(jp);
    if !c.no_plots {
        written.extend(plots(command, cal, &dir)?);
    }
    if let Some(w) = &c.write {
        write_atomically(w, &calibrate::fragment_toml(command, cal))?;
    }
    if c.json {
        print_json(&json)?;
    } else {
        print_table(command, cal);
    }
    let mut written = set.commit(&written)?;
    if let Some(w) = &c.write {
        written.push(w.clone());
    }
    report_written(&written);
    Ok(0)
}

fn write_atomically(path: &Path, text: &str) -> Result<(), smasim::Error> {
    let tmp = path.with_extension("toml.partial");
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|source| {
            let _ = std::fs::remove_file(&tmp);
            smasim::Error::Io {
                path: path.display().to_string(),
                source,
            }
        })
}

fn print_table(command: &str, cal: &Calibration) {
    let sol = &cal.solution;
    let points: usize = cal.series.iter().map(|s| s.measured.len()).sum();
    outln!(
        "fit {command}: {} parameters from {points} points, {} evaluations, {:.2} s",
        cal.parameters.len(),
        sol.evaluations,
        cal.elapsed_s
    );
    outln!(
        "  {:<44} {:>18} {:>18}   95 % interval",
        "parameter",
        "value",
        "std error"
    );
    for p in &cal.parameters {
        let se = p
            .std_error
            .map_or("—".to_string(), |s| show(s, p.dimension, true));
        let ci = p.ci95.map_or("—".to_string(), |c| {
            format!(
                "{} … {}",
                show(c[0], p.dimension, false),
                show(c[1], p.dimension, false)
            )
        });
        let (value, se, ci) = if p.is_config_key {
            (show(p.value, p.dimension, false), se, ci)
        } else {
            // a strain offset, in %
            (
                format!("{:.4} %", p.value * 100.0),
                p.std_error
                    .map_or("—".into(), |s| format!("{:.4} %", s * 100.0)),
                p.ci95.map_or("—".into(), |c| {
                    format!("{:.4} … {:.4} %", c[0] * 100.0, c[1] * 100.0)
                }),
            )
        };
        let flag = if p.unidentified {
            "  (unidentified)"
        } else if p.at_bound {
            "  (at bound)"
        } else {
            ""
        };
        outln!("  {:<44} {:>18} {:>18}   {ci}{flag}", p.key, value, se);
    }
    let n = cal.parameters.len();
    if n > 1 {
        outln!("  correlation (largest |r| off the diagonal):");
        let mut pairs = Vec::new();
        for i in 0..n {
            for j in 0..i {
                pairs.push((sol.correlation[i][j], i, j));
            }
        }
        pairs.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
        for (r, i, j) in pairs.iter().take(3) {
            outln!(
                "    {:+.3}  {} ~ {}",
                r,
                cal.parameters[*i].key,
                cal.parameters[*j].key
            );
        }
    }
    outln!("  residual RMS:");
    for s in &cal.series {
        let (k, _, u) = readable(s.quantity);
        outln!("    {:<52} {:.4} {u}", s.label, s.residual_rms * k);
    }
}

fn plots(command: &str, cal: &Calibration, dir: &Path) -> Result<Vec<PathBuf>, smasim::Error> {
    let mut written = Vec::new();
    // one figure per measured quantity: data and model, and the residuals below
    let mut quantities: Vec<Quantity> = cal.series.iter().map(|s| s.quantity).collect();
    quantities.dedup();
    for q in quantities {
        written.extend(write_panels(
            &format!("smasim fit {command}: {}", q.name()),
            &quantity_charts(&cal.series, q),
            1,
            &dir.join(format!("fit-{}", q.name())),
        )?);
    }
    Ok(written)
}

/// The data and model of the series that measure `q`, and their residuals: each file's data
/// dots, model line and residuals in one colour, under one legend entry per file.
fn quantity_charts(series: &[calibrate::SeriesFit], q: Quantity) -> [Chart; 2] {
    let (k, off, u) = readable(q);
    let xq = series
        .iter()
        .find(|s| s.quantity == q)
        .map_or(Quantity::Time, |s| s.x_quantity);
    let (kx, offx, ux) = readable(xq);
    let mut fit = Chart::new(
        format!(
            "{} against the fitted model (dots: data, lines: model)",
            q.name()
        ),
        format!("{} ({ux})", xq.name()),
        format!("{} ({u})", q.name()),
    );
    let mut res = Chart::new(
        "residuals (model − data), in the colours above",
        format!("{} ({ux})", xq.name()),
        format!("residual ({u})"),
    );
    let shown: Vec<&calibrate::SeriesFit> = series.iter().filter(|s| s.quantity == q).collect();
    for (c, s) in shown.iter().enumerate() {
        let x: Vec<f64> = s.x.iter().map(|x| x * kx + offx).collect();
        // data and model of one file in one colour, under one legend entry
        fit = fit
            .series(
                "",
                x.iter().zip(&s.measured).map(|(x, y)| (*x, y * k + off)),
                Style::Points,
            )
            .coloured(c)
            .series(
                s.label.clone(),
                x.iter().zip(&s.model).map(|(x, y)| (*x, y * k + off)),
                Style::Line,
            )
            .coloured(c)
            .legend_as(Style::LinePoints);
        res = res
            .series(
                "",
                x.iter()
                    .zip(s.model.iter().zip(&s.measured))
                    .map(|(x, (m, d))| (*x, (m - d) * k)),
                Style::Points,
            )
            .coloured(c);
    }
    // headroom above the data for the legend (about 15 % of the data span per file), so that it
    // stands over no curve
    let ys = shown
        .iter()
        .flat_map(|s| s.measured.iter().chain(&s.model))
        .map(|y| y * k + off)
        .filter(|y| y.is_finite());
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), y| {
        (l.min(y), h.max(y))
    });
    if hi > lo {
        let span = hi - lo;
        let room = 0.2 + 0.15 * shown.len() as f64;
        fit = fit.with_y_range(lo - 0.05 * span, hi + room * span);
    }
    [fit, res]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_and_model_of_one_file_share_a_colour_and_a_legend_entry() {
        let file = |label: &str, shift: f64| calibrate::SeriesFit {
            label: label.into(),
            quantity: Quantity::Strain,
            x: vec![300.0, 320.0, 340.0],
            x_quantity: Quantity::Temperature,
            measured: vec![0.04 + shift, 0.02 + shift, 0.0 + shift],
            model: vec![0.041 + shift, 0.019 + shift, 0.001 + shift],
            residual_rms: 1e-3,
        };
        let series = [file("a.csv: strain", 0.0), file("b.csv: strain", 0.01)];
        let [fit, res] = quantity_charts(&series, Quantity::Strain);
        assert_eq!(fit.series.len(), 4);
        for (f, pair) in fit.series.chunks(2).enumerate() {
            let (data, model) = (&pair[0], &pair[1]);
            assert_eq!(data.style, Style::Points);
            assert_eq!(model.style, Style::Line);
            assert_eq!(data.colour_index(2 * f), model.colour_index(2 * f + 1));
            assert_eq!(res.series[f].colour_index(f), data.colour_index(2 * f));
            assert!(
                res.series[f].name.is_empty(),
                "the residuals need no second legend"
            );
            // one legend entry per file, drawn as line and dot
            assert!(data.name.is_empty());
            assert_eq!(model.name, series[f].label);
            assert_eq!(model.legend_style, Some(Style::LinePoints));
        }
        assert_ne!(
            fit.series[0].colour_index(0),
            fit.series[2].colour_index(2),
            "two files, two colours"
        );
        // room for the two-entry legend above the data (in %: the data span 0 … 5 %)
        let (_, top) = fit.y_range.expect("a fixed range");
        assert!(top >= 5.0 + 0.3 * 5.0, "{top}");
    }
}
