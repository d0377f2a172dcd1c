//! Arguments and helpers shared by the subcommands.

use clap::Args;
use smasim::config::key;
use smasim::config::Config;
use smasim::scenario::Scenario;
use std::path::{Path, PathBuf};

/// Where the scenario comes from: a file or an embedded example, with overrides.
#[derive(Debug, Args, Clone)]
pub struct ScenarioArgs {
    /// Configuration file (TOML); see docs/CONFIG.md
    #[arg(value_name = "CONFIG", required_unless_present = "example", value_hint = clap::ValueHint::FilePath)]
    pub config: Option<PathBuf>,
    /// Use an embedded example instead of a file (list them with `smasim examples`)
    #[arg(long, value_name = "NAME", conflicts_with = "config")]
    pub example: Option<String>,
    #[arg(long = "set", value_name = "KEY=VALUE", help = format!(
        "Override a configuration value by its dotted key (repeatable), e.g. --set {}=12",
        key::actuator::disks
    ))]
    pub set: Vec<String>,
    /// Merge a configuration fragment over CONFIG, e.g. the fitted.toml of `smasim fit --write`
    /// (repeatable: later files override earlier ones; --set overrides them all)
    #[arg(long = "with", value_name = "FRAGMENT")]
    pub with: Vec<PathBuf>,
}

/// A loaded configuration with its built scenario and warnings.
pub struct Loaded {
    pub config: Config,
    pub scenario: Scenario,
    pub warnings: Vec<String>,
    /// The covariance of fitted keys carried by the last `--with` fragment that has one.
    pub covariance: Option<smasim::calibrate::FitCovariance>,
}

impl ScenarioArgs {
    /// Reads, overrides and validates the configuration.
    pub fn load(&self) -> anyhow::Result<Loaded> {
        let (mut config, name) = match (&self.config, &self.example) {
            (_, Some(ex)) => (smasim::reproduce::example_config(ex)?, ex.clone()),
            (Some(path), None) => (
                Config::from_file(path).map_err(smasim::Error::from)?,
                path.file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "scenario".into()),
            ),
            (None, None) => {
                return Err(
                    smasim::Error::Input("give a CONFIG file or --example NAME".into()).into(),
                )
            }
        };
        let covariance = merge_fragments(&mut config, &self.with)?;
        for s in &self.set {
            config.set(s).map_err(smasim::Error::from)?;
        }
        for note in config.notes() {
            eprintln!("note: {note}");
        }
        let built = config.build().map_err(smasim::Error::from)?;
        let mut scenario = built.scenario;
        scenario.name = name;
        Ok(Loaded {
            config,
            scenario,
            warnings: built.warnings,
            covariance,
        })
    }
}

/// Merges `--with` fragments in order (later override earlier); the last covariance they carry.
pub fn merge_fragments(
    config: &mut Config,
    with: &[PathBuf],
) -> Result<Option<smasim::calibrate::FitCovariance>, smasim::Error> {
    let mut covariance = None;
    for w in with {
        let (frag, cov) = Config::fragment_from_file(w).map_err(smasim::Error::from)?;
        config.merge(&frag);
        if cov.is_some() {
            covariance = cov;
        }
    }
    Ok(covariance)
}

/// Output directory: `--out DIR` or `out/<command>/`.
pub fn out_dir(out: &Option<PathBuf>, command: &str) -> PathBuf {
    out.clone()
        .unwrap_or_else(|| Path::new("out").join(command))
}

/// Prints warnings to stderr.
pub fn warn_all(warnings: &[String]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// Prints one JSON document on stdout.
pub fn print_json(value: &serde_json::Value) -> anyhow::Result<()> {
    outln!("{}", serde_json::to_string_pretty(value)?);
    Ok(())
}

/// Tells stderr which files were written.
pub fn report_written(paths: &[PathBuf]) {
    for p in paths {
        eprintln!("wrote {}", p.display());
    }
}

/// A value as JSON, refusing (exit 1, naming the field) a non-finite number instead of letting
/// serde_json turn it into a silent `null`.
pub fn finite_json<T: serde::Serialize + ?Sized>(
    what: &str,
    value: &T,
) -> Result<serde_json::Value, smasim::Error> {
    smasim_app::to_json_finite(what, value)
}

/// Engineering formatting of a number with a unit (3 significant digits and an SI prefix).
pub fn eng(value: f64, unit: &str) -> String {
    if !value.is_finite() {
        return "—".into();
    }
    if value == 0.0 {
        return format!("0 {unit}");
    }
    let prefixes = [
        (-9, "n"),
        (-6, "µ"),
        (-3, "m"),
        (0, ""),
        (3, "k"),
        (6, "M"),
        (9, "G"),
    ];
    let exp = (value.abs().log10() / 3.0).floor() as i32 * 3;
    let exp = exp.clamp(-9, 9);
    let p = prefixes
        .iter()
        .find(|(e, _)| *e == exp)
        .map(|x| x.1)
        .unwrap_or("");
    let scaled = value / 10f64.powi(exp);
    let digits = if scaled.abs() >= 100.0 {
        1
    } else if scaled.abs() >= 10.0 {
        2
    } else {
        3
    };
    format!("{scaled:.digits$} {p}{unit}")
}

/// A table for the terminal: every column as wide as its widest cell (counted in characters), the
/// first `left` columns left-aligned and the rest right-aligned, two spaces apart, indented by
/// two. A header may take several lines (`"force at\n0.3 mm (N)"`), aligned at the bottom.
pub fn aligned(head: &[String], rows: &[Vec<String>], left: usize) -> String {
    let head_lines: Vec<Vec<&str>> = head.iter().map(|h| h.lines().collect()).collect();
    let depth = head_lines.iter().map(Vec::len).max().unwrap_or(1).max(1);
    let widths: Vec<usize> = (0..head.len())
        .map(|c| {
            head_lines[c]
                .iter()
                .copied()
                .chain(rows.iter().filter_map(|r| r.get(c).map(String::as_str)))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |cells: &[&str]| {
        let parts: Vec<String> = cells
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(c, (s, w))| {
                if c < left {
                    format!("{s:<w$}")
                } else {
                    format!("{s:>w$}")
                }
            })
            .collect();
        format!("  {}\n", parts.join("  ").trim_end())
    };
    let mut out = String::new();
    for k in 0..depth {
        let cells: Vec<&str> = head_lines
            .iter()
            .map(|h| {
                // bottom-aligned: a header of fewer lines starts lower
                let skip = depth - h.len();
                if k >= skip {
                    h[k - skip]
                } else {
                    ""
                }
            })
            .collect();
        out.push_str(&line(&cells));
    }
    for r in rows {
        let cells: Vec<&str> = r.iter().map(String::as_str).collect();
        out.push_str(&line(&cells));
    }
    out
}

/// A column of numbers (or words where there is none) written with one number of decimals: the
/// one that gives its largest magnitude `sig` significant figures; in exponent form when that
/// magnitude is below 10⁻³ or from 10⁶ on.
pub fn column_text(cells: &[Result<f64, String>], sig: i32) -> Vec<String> {
    let max = cells
        .iter()
        .filter_map(|c| c.as_ref().ok())
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let exponent = max > 0.0 && !(1e-3..1e6).contains(&max);
    let decimals = if max > 0.0 {
        (sig - 1 - max.log10().floor() as i32).clamp(0, 9) as usize
    } else {
        0
    };
    cells
        .iter()
        .map(|c| match c {
            Ok(v) if exponent => format!("{:.*e}", (sig - 1) as usize, v),
            Ok(v) => format!("{v:.decimals$}"),
            Err(word) => word.clone(),
        })
        .map(|t| t.replace('-', "\u{2212}"))
        .collect()
}
