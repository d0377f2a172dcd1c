//! `smasim sweep CONFIG --vary KEY=A..B[:N] --metric NAME,...`: scalar outputs against one or two
//! varied keys (LGH97 Fig. 6), CSV and plots (curves for one key, heat maps for two).

use super::common::{out_dir, print_json, report_written, warn_all, ScenarioArgs};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use smasim::output::write_csv_records;
use smasim::plot::{write_heatmap, write_panels, Chart, HeatMap, Style};
use smasim::sweep::{parse_vary, sweep, Metric};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// A key and its range: KEY=A..B[:N][:log], units allowed ("actuator.gap=1 mm..4 mm:31"); one or two
    #[arg(long, value_name = "KEY=A..B[:N]", required = true)]
    pub vary: Vec<String>,
    /// Metrics, comma-separated: force_at_stroke, max_force, fiber_strain, fiber_stress, gain, length,
    /// fiber_mass, resistance, rise_time, fall_time, peak_temperature, max_stroke
    #[arg(
        long,
        value_name = "NAME[,NAME...]",
        required = true,
        value_delimiter = ','
    )]
    pub metric: Vec<String>,
    /// Stroke for force_at_stroke (extension from the zero-strain length), with units ("0.3 mm")
    #[arg(long, value_name = "LENGTH")]
    pub stroke: Option<String>,
    /// Output directory (default out/sweep/)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the points as JSON on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn exec(args: SweepArgs) -> anyhow::Result<u8> {
    let loaded = args.scenario.load()?;
    warn_all(&loaded.warnings);
    if args.vary.len() > 2 {
        return Err(smasim::Error::Input("--vary at most two keys".into()).into());
    }
    let varies = args
        .vary
        .iter()
        .map(|v| parse_vary(v))
        .collect::<Result<Vec<_>, _>>()?;
    let metrics = args
        .metric
        .iter()
        .map(|m| Metric::parse(m.trim()))
        .collect::<Result<Vec<_>, _>>()?;
    let stroke = args
        .stroke
        .as_deref()
        .map(|s| {
            smasim::units::parse(s, smasim::units::Dimension::Length)
                .map(|p| p.value)
                .map_err(|e| smasim::Error::Input(format!("--stroke `{s}`: {e}")))
        })
        .transpose()?;
    let total: usize = varies.iter().map(|v| v.values.len()).product();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} points {eta}").expect("valid template"),
    );
    let points = sweep(&loaded.config, &varies, &metrics, stroke, &|| bar.inc(1))?;
    bar.finish_and_clear();
    // the files are written as one set: into a staging directory, then moved into place
    let set = smasim::output::OutputSet::begin(&out_dir(&args.out, "sweep"))?;
    let dir = set.dir().to_path_buf();
    let mut header: Vec<String> = varies.iter().map(|v| v.key.clone()).collect();
    header.extend(metrics.iter().map(|m| m.name().to_string()));
    header.push("error".into());
    let rows: Vec<Vec<String>> = points
        .iter()
        .map(|p| {
            let mut r: Vec<String> = p
                .values
                .iter()
                .map(|v| smasim::output::format_f64(*v))
                .collect();
            r.extend(
                p.metrics
                    .iter()
                    .map(|m| m.map(smasim::output::format_f64).unwrap_or_default()),
            );
            r.push(p.error.clone().unwrap_or_default());
            r
        })
        .collect();
    let mut written = Vec::new();
    let csv = dir.join("sweep.csv");
    write_csv_records(&csv, &header, &rows)?;
    written.push(csv);
    let label = |k: &str| {
        let unit = smasim::config::key_doc(k).map(|d| d.unit).unwrap_or("");
        if unit.is_empty() || unit == "–" {
            k.to_string()
        } else {
            format!("{k} ({unit})")
        }
    };
    if varies.len() == 1 {
        let charts: Vec<Chart> = metrics
            .iter()
            .enumerate()
            .map(|(j, m)| {
                Chart::new(
                    m.name(),
                    label(&varies[0].key),
                    format!("{} ({})", m.name(), m.unit()),
                )
                .series(
                    m.name(),
                    points
                        .iter()
                        .map(|p| (p.values[0], p.metrics[j].unwrap_or(f64::NAN))),
                    Style::LinePoints,
                )
            })
            .collect();
        let cols = if charts.len() > 1 { 2 } else { 1 };
        written.extend(write_panels(
            &format!("{}: sweep of {}", loaded.scenario.name, varies[0].key),
            &charts,
            cols,
            &dir.join("sweep"),
        )?);
    } else {
        let (nx, ny) = (varies[1].values.len(), varies[0].values.len());
        for (j, m) in metrics.iter().enumerate() {
            let z: Vec<Vec<Option<f64>>> = (0..ny)
                .map(|iy| (0..nx).map(|ix| points[iy * nx + ix].metrics[j]).collect())
                .collect();
            let map = HeatMap {
                title: format!("{}: {}", loaded.scenario.name, m.name()),
                x_label: label(&varies[1].key),
                y_label: label(&varies[0].key),
                z_label: format!("{} ({})", m.name(), m.unit()),
                x: varies[1].values.clone(),
                y: varies[0].values.clone(),
                z,
                contours: vec![],
            };
            written.extend(write_heatmap(
                &map,
                &dir.join(format!("sweep-{}", m.name())),
            )?);
        }
    }
    let failed = points.iter().filter(|p| p.error.is_some()).count();
    if args.json {
        let list: Vec<serde_json::Value> = points
            .iter()
            .map(|p| {
                let mut o = serde_json::Map::new();
                for (v, x) in varies.iter().zip(&p.values) {
                    o.insert(v.key.clone(), (*x).into());
                }
                for (m, x) in metrics.iter().zip(&p.metrics) {
                    o.insert(
                        m.name().into(),
                        x.map_or(serde_json::Value::Null, Into::into),
                    );
                }
                o.insert(
                    "error".into(),
                    p.error.clone().map_or(serde_json::Value::Null, Into::into),
                );
                serde_json::Value::Object(o)
            })
            .collect();
        print_json(&serde_json::json!({ "points": list }))?;
    } else {
        println!("{} points, {} failed", points.len(), failed);
        println!("  {}", header.join("  "));
        for p in points.iter().take(60) {
            let mut r: Vec<String> = p
                .values
                .iter()
                .map(|v| smasim::units::fmt_num(*v))
                .collect();
            r.extend(
                p.metrics
                    .iter()
                    .map(|m| m.map_or("—".into(), smasim::units::fmt_num)),
            );
            r.push(p.error.clone().unwrap_or_default());
            println!("  {}", r.join("  "));
        }
        if points.len() > 60 {
            println!("  … ({} more in sweep.csv)", points.len() - 60);
        }
    }
    let written = set.commit(&written)?;
    report_written(&written);
    if failed > 0 {
        for p in points.iter().filter(|p| p.error.is_some()).take(5) {
            eprintln!(
                "failed at {:?}: {}",
                p.values,
                p.error.as_deref().unwrap_or("")
            );
        }
        return Ok(1);
    }
    Ok(0)
}
