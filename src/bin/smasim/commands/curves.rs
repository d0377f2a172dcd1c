//! `smasim curves CONFIG`: force–displacement curves at fixed fractions or temperatures (LGH97 Figs. 7, 10, 11).

use super::common::{out_dir, print_json, report_written, warn_all, ScenarioArgs};
use clap::Args;
use smasim::curves::{Curve, Family};
use smasim::model::thermal::ZERO_CELSIUS;
use smasim::output::write_csv_records;
use smasim::plot::{write_chart, Chart, Style};
use smasim_app::curves::CurvesRequest;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct CurvesArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Martensite fractions, comma-separated (default 0,0.25,0.5,0.75,1)
    #[arg(long, value_name = "LIST", conflicts_with = "temperatures")]
    pub fractions: Option<String>,
    /// Temperatures instead of fractions, comma-separated, each with its unit ("20 degC,75 degC,90 degC"); ξ on the heating branch
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub temperatures: Option<String>,
    /// Extension range A..B:N from the memorized length, with units ("0 mm..3 mm:61"); default 0 to 1.5 × the rest extension
    #[arg(long, value_name = "A..B:N")]
    pub extension: Option<String>,
    /// Output directory (default out/curves/)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the curves as JSON on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn exec(args: CurvesArgs) -> anyhow::Result<u8> {
    let loaded = args.scenario.load()?;
    warn_all(&loaded.warnings);
    let sc = &loaded.scenario;
    let req = CurvesRequest {
        fractions: args.fractions.clone(),
        temperatures: args.temperatures.clone(),
        extension: args.extension.clone(),
    };
    let report = req.run(sc)?;
    let cs = &report.curves;
    let rest = report.rest_extension_m;
    // the files are written as one set: into a staging directory, then moved into place
    let set = smasim::output::OutputSet::begin(&out_dir(&args.out, "curves"))?;
    let dir = set.dir().to_path_buf();
    let mut written = Vec::new();
    let csv = dir.join("curves.csv");
    write_csv_records(&csv, &header(), &rows(cs))?;
    written.push(csv);
    written.extend(write_chart(&chart(&sc.name, cs), &dir.join("curves"))?);
    if args.json {
        print_json(&report.json()?)?;
    } else {
        for c in cs {
            let hot = c
                .points
                .iter()
                .find(|p| (p.displacement_m - rest).abs() < 1e-15)
                .map(|p| p.force_N);
            outln!(
                "{}: {} points, force at the rest extension ({:.3} mm): {}",
                label(&c.family),
                c.points.len(),
                rest * 1e3,
                hot.map_or("—".into(), |f| format!("{f:.4} N"))
            );
        }
    }
    let written = set.commit(&written)?;
    report_written(&written);
    Ok(0)
}

/// A curve's name: its fraction or its temperature.
fn label(f: &Family) -> String {
    match f {
        Family::Fraction(x) => format!("ξ = {x:.2}"),
        Family::Temperature(t) => format!("{:.1} °C", t - ZERO_CELSIUS),
    }
}

/// The force against displacement chart, a line per curve.
fn chart(name: &str, cs: &[Curve]) -> Chart {
    let mut chart = Chart::new(
        format!("{name}: force against displacement"),
        "extension from the memorized length (mm)",
        "force (N)",
    );
    for c in cs {
        chart = chart.series(
            label(&c.family),
            c.points.iter().map(|p| (p.displacement_m * 1e3, p.force_N)),
            Style::Line,
        );
    }
    chart
}

/// curves.csv's columns.
fn header() -> Vec<String> {
    [
        "curve",
        "curve_fraction",
        "curve_temperature_C",
        "martensite_fraction",
        "displacement_m",
        "force_N",
        "strain",
        "stress_Pa",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

/// curves.csv's rows: every point of every curve, with the curve's fraction or temperature.
fn rows(cs: &[Curve]) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for c in cs {
        let (xi_s, t_s) = match c.family {
            Family::Fraction(x) => (x.to_string(), String::new()),
            Family::Temperature(t) => (String::new(), (t - ZERO_CELSIUS).to_string()),
        };
        for p in &c.points {
            rows.push(vec![
                label(&c.family),
                xi_s.clone(),
                t_s.clone(),
                p.martensite_fraction.to_string(),
                p.displacement_m.to_string(),
                p.force_N.to_string(),
                p.strain.to_string(),
                p.stress_Pa.to_string(),
            ]);
        }
    }
    rows
}
