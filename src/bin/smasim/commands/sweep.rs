//! `smasim sweep CONFIG --vary KEY=A..B[:N] --metric NAME,...`: scalar outputs against one or two
//! varied keys (LGH97 Fig. 6), CSV and plots (curves for one key, heat maps for two).

use super::common::{
    aligned, column_text, out_dir, print_json, report_written, warn_all, ScenarioArgs,
};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use smasim::config::key;
use smasim::output::write_csv_records;
use smasim::plot::{write_chart, write_heatmap, Chart, HeatMap, Style};
use smasim::sweep::{Gap, Metric, Point, Vary};
use smasim_app::sweep::{SweepReport, SweepRequest};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[arg(long, value_name = "KEY=A..B[:N]", required = true, help = format!(
        "A key and its range: KEY=A..B[:N][:log], units allowed (\"{}=1 mm..4 mm:31\"); one or two",
        key::actuator::gap
    ))]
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
    let plan = SweepRequest {
        vary: args.vary.clone(),
        metric: args.metric.clone(),
        stroke: args.stroke.clone(),
    }
    .plan()?;
    let bar = ProgressBar::new(plan.total() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} points {eta}").expect("valid template"),
    );
    let report = plan.run(&loaded.config, &|| bar.inc(1))?;
    bar.finish_and_clear();
    // the files are written as one set: into a staging directory, then moved into place
    let set = smasim::output::OutputSet::begin(&out_dir(&args.out, "sweep"))?;
    let dir = set.dir().to_path_buf();
    let keys = key_labels(&report.plan.varies);
    let mut written = Vec::new();
    let csv = dir.join("sweep.csv");
    write_csv_records(&csv, &report.header(), &csv_rows(&report.points))?;
    written.push(csv);
    written.extend(write_plots(&report, &keys, &loaded.scenario.name, &dir)?);
    if args.json {
        print_json(&report.json())?;
    } else {
        print_table(&report, &keys);
    }
    let written = set.commit(&written)?;
    report_written(&written);
    let failed = report.failed();
    if failed > 0 {
        for p in report.points.iter().filter(|p| p.error.is_some()).take(5) {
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

/// A key's label in words and its display unit.
type KeyLabel = (String, smasim::config::DisplayUnit);

/// The varied keys' labels and units for the plots and the terminal table (the CSV and JSON keep
/// the keys' names and SI).
fn key_labels(varies: &[Vary]) -> Vec<KeyLabel> {
    let key_unit = |k: &str| {
        smasim::config::key_doc(k)
            .map(|d| (d.label(), d.display_unit()))
            .unwrap_or_else(|| (k.to_string(), smasim::config::DisplayUnit::plain("")))
    };
    varies.iter().map(|v| key_unit(&v.key)).collect()
}

/// sweep.csv's rows, SI.
fn csv_rows(points: &[Point]) -> Vec<Vec<String>> {
    points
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
        .collect()
}

/// One plot per metric: a curve against one varied key, a heat map over two.
fn write_plots(
    report: &SweepReport,
    keys: &[KeyLabel],
    name: &str,
    dir: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    let (varies, metrics, points) = (&report.plan.varies, &report.plan.metrics, &report.points);
    let title = |what: &str| format!("{name}: {what}");
    let mut written = Vec::new();
    if varies.len() == 1 {
        for (j, m) in metrics.iter().enumerate() {
            let chart = curve_chart(&title, &keys[0], &varies[0], m, j, points);
            written.extend(write_chart(&chart, &dir.join(plot_stem(m)))?);
        }
        return Ok(written);
    }
    let (nx, ny) = (varies[1].values.len(), varies[0].values.len());
    let ((yl, yu), (xl, xu)) = (&keys[0], &keys[1]);
    for (j, m) in metrics.iter().enumerate() {
        let mu = m.display_unit();
        let z: Vec<Vec<Option<f64>>> = (0..ny)
            .map(|iy| {
                (0..nx)
                    .map(|ix| points[iy * nx + ix].metrics[j].map(|v| mu.show(v)))
                    .collect()
            })
            .collect();
        let map = HeatMap {
            title: title(&format!("{} over {xl} and {yl}", m.label())),
            x_label: xu.label(xl),
            y_label: yu.label(yl),
            z_label: mu.label(m.label()),
            x: varies[1].values.iter().map(|v| xu.show(*v)).collect(),
            y: varies[0].values.iter().map(|v| yu.show(*v)).collect(),
            z,
            contours: vec![],
            missing_label: "no value".into(),
            x_log: log_axis(&varies[1], xu),
            y_log: log_axis(&varies[0], yu),
        };
        written.extend(write_heatmap(&map, &dir.join(plot_stem(m)))?);
    }
    Ok(written)
}

/// Points shown in the terminal table; the rest are in sweep.csv.
const SHOWN_POINTS: usize = 60;

/// The terminal table in engineering units, labelled in words, and what its gaps mean.
fn print_table(report: &SweepReport, keys: &[KeyLabel]) {
    let (varies, metrics, points) = (&report.plan.varies, &report.plan.metrics, &report.points);
    outln!("{} points, {} failed", points.len(), report.failed());
    let mut head: Vec<String> = keys.iter().map(|(l, u)| u.label(l)).collect();
    head.extend(metrics.iter().map(|m| m.display_unit().label(m.label())));
    // each column to the decimals that give its largest value four significant figures,
    // so that the decimal points line up
    let shown_pts = &points[..points.len().min(SHOWN_POINTS)];
    let mut columns: Vec<Vec<String>> = Vec::new();
    for (c, (_, u)) in keys.iter().enumerate() {
        let cells = shown_pts.iter().map(|p| Ok(u.show(p.values[c]))).collect();
        columns.push(key_column(&varies[c], cells));
    }
    for (j, m) in metrics.iter().enumerate() {
        let u = m.display_unit();
        let cells: Vec<Result<f64, String>> = shown_pts
            .iter()
            .map(|p| match (p.metrics[j], p.gaps[j]) {
                (Some(v), _) => Ok(u.show(v)),
                (None, Some(Gap::NotReached)) => Err("not reached".into()),
                (None, Some(Gap::NoStroke)) => Err("no stroke".into()),
                _ => Err("—".into()),
            })
            .collect();
        columns.push(column_text(&cells, 4));
    }
    let table: Vec<Vec<String>> = (0..shown_pts.len())
        .map(|i| columns.iter().map(|c| c[i].clone()).collect())
        .collect();
    out!("{}", aligned(&head, &table, 0));
    if points.len() > SHOWN_POINTS {
        outln!("  … ({} more in sweep.csv)", points.len() - SHOWN_POINTS);
    }
    if points
        .iter()
        .any(|p| p.gaps.contains(&Some(Gap::NotReached)))
    {
        outln!(
            "  not reached: the run ended ({}) before the 90 % or 10 % level; lengthen it",
            key::simulation::duration
        );
    }
    if points.iter().any(|p| p.gaps.contains(&Some(Gap::NoStroke))) {
        outln!(
            "  no stroke: the largest stroke is under {} % of the free stroke, so no rise or fall time",
            smasim::units::fmt_num(smasim::sim::MIN_RISE_STROKE * 100.0)
        );
    }
}

/// The curve of metric `j` against the one varied key (label and unit `key`), its missing points
/// marked; a `:log` sweep of positive values on a logarithmic axis.
fn curve_chart(
    title: &dyn Fn(&str) -> String,
    (xl, xu): &(String, smasim::config::DisplayUnit),
    vary: &smasim::sweep::Vary,
    m: &Metric,
    j: usize,
    points: &[smasim::sweep::Point],
) -> Chart {
    let mu = m.display_unit();
    let mut chart = Chart::new(
        title(&format!("{} against {xl}", m.label())),
        xu.label(xl),
        mu.label(m.label()),
    )
    .series(
        m.label(),
        points.iter().map(|p| {
            (
                xu.show(p.values[0]),
                p.metrics[j].map_or(f64::NAN, |v| mu.show(v)),
            )
        }),
        Style::LinePoints,
    );
    for p in points.iter() {
        if let Some(gap) = p.gaps[j] {
            chart = chart.missing(xu.show(p.values[0]), gap.text());
        }
    }
    if log_axis(vary, xu) {
        chart = chart.with_log_x();
    }
    chart
}

/// Whether a varied key is drawn on a logarithmic axis: a `:log` sweep whose shown values are
/// all positive.
fn log_axis(vary: &smasim::sweep::Vary, unit: &smasim::config::DisplayUnit) -> bool {
    vary.spacing == smasim::sweep::Spacing::Log && vary.values.iter().all(|v| unit.show(*v) > 0.0)
}

/// A varied key's column of the terminal table: whole numbers as such for an integer key, else
/// as [`column_text`] writes them.
fn key_column(vary: &smasim::sweep::Vary, shown: Vec<Result<f64, String>>) -> Vec<String> {
    if vary.integer {
        shown
            .iter()
            .map(|c| match c {
                Ok(v) => format!("{v:.0}").replace('-', "\u{2212}"),
                Err(w) => w.clone(),
            })
            .collect()
    } else {
        column_text(&shown, 4)
    }
}

/// The file stem of a metric's plot, the same for one varied key (a curve) and for two (a heat
/// map): `sweep-force_at_stroke.svg` / `.png`.
fn plot_stem(m: &Metric) -> String {
    format!("sweep-{}", m.name())
}

#[cfg(test)]
mod tests {
    use super::*;
    use smasim::sweep::parse_vary;

    fn points(vary: &smasim::sweep::Vary) -> Vec<smasim::sweep::Point> {
        vary.values
            .iter()
            .map(|v| smasim::sweep::Point {
                values: vec![*v],
                metrics: vec![Some(2.0 * v)],
                error: None,
                gaps: vec![None],
            })
            .collect()
    }

    fn chart_of(spec: &str) -> Chart {
        let vary = parse_vary(spec).unwrap();
        let key = (
            "gap".to_string(),
            smasim::config::key_doc(&vary.key).unwrap().display_unit(),
        );
        let title = |w: &str| w.to_string();
        curve_chart(&title, &key, &vary, &Metric::Gain, 0, &points(&vary))
    }

    #[test]
    fn a_log_sweep_is_drawn_on_a_log_axis_and_a_linear_one_is_not() {
        assert!(chart_of("actuator.gap=0.1 mm..10 mm:5:log").x_log);
        assert!(!chart_of("actuator.gap=0.1 mm..10 mm:5").x_log);
    }

    #[test]
    fn integer_keys_print_as_whole_numbers() {
        let vary = parse_vary("actuator.disks=2..6").unwrap();
        assert!(vary.integer);
        let cells = vary.values.iter().map(|v| Ok(*v)).collect();
        assert_eq!(key_column(&vary, cells), ["2", "3", "4", "5", "6"]);
        // a length keeps its decimals
        let vary = parse_vary("actuator.gap=1 mm..2 mm:3").unwrap();
        let cells = vary.values.iter().map(|v| Ok(v * 1e3)).collect();
        assert_eq!(key_column(&vary, cells), ["1.000", "1.500", "2.000"]);
    }
}
