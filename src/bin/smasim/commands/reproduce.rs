//! `smasim reproduce`: every case study of LGH97 from the embedded examples; plots, a table of the
//! paper's figures beside the tool's, and `--json` for the same table.

use super::common::{out_dir, print_json, report_written};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use smasim::output::{write_csv_records, write_json};
use smasim::plot::write_chart;
use smasim::reproduce::Reproduction;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output directory (default out/reproduce/)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the paper-against-tool table as JSON on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn exec(args: ReproduceArgs) -> anyhow::Result<u8> {
    let started = std::time::Instant::now();
    let bar = ProgressBar::new_spinner();
    bar.set_style(ProgressStyle::with_template("{spinner} {msg}").expect("valid template"));
    let rep = smasim::reproduce::reproduce(&|msg| bar.set_message(msg.to_string()))?;
    bar.finish_and_clear();
    // the files are written as one set: into a staging directory, then moved into place
    let set = smasim::output::OutputSet::begin(&out_dir(&args.out, "reproduce"))?;
    let dir = set.dir().to_path_buf();
    let mut written = Vec::new();
    for f in &rep.figures {
        written.extend(write_chart(&f.chart, &dir.join(&f.stem))?);
    }
    written.push(write_table_csv(&dir, &rep)?);
    use super::common::finite_json;
    let json = serde_json::json!({
        "rows": finite_json("table.json", &rep.rows)?,
        "warnings": rep.warnings,
        "rise_times": finite_json("table.json", &rep.speeds)?,
        "comparisons": finite_json("table.json", &rep.comparisons)?,
        "simulations": finite_json("table.json", &rep.simulations)?,
    });
    let jp = dir.join("table.json");
    write_json(&jp, &json)?;
    written.push(jp);
    let svg = |stem: &str| std::fs::read_to_string(dir.join(format!("{stem}.svg"))).ok();
    let html = smasim::reproduce::html_report(&rep, &svg);
    let hp = dir.join("report.html");
    smasim::output::write_atomic(&hp, html.as_bytes())?;
    written.push(hp);
    if args.json {
        print_json(&json)?;
    } else {
        print_rows(&rep);
        print_speeds(&rep);
        print_comparisons(&rep);
        outln!(
            "{} figure simulations, {:.2} s in all",
            rep.simulations,
            started.elapsed().as_secs_f64()
        );
    }
    let written = set.commit(&written)?;
    report_written(&written);
    Ok(0)
}

/// table.csv: the paper-against-tool rows.
fn write_table_csv(dir: &Path, rep: &Reproduction) -> anyhow::Result<PathBuf> {
    let header: Vec<String> = [
        "figure",
        "case",
        "quantity",
        "unit",
        "relation",
        "paper",
        "tool",
        "relative_difference",
        "agrees",
        "tolerance",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let rows: Vec<Vec<String>> = rep
        .rows
        .iter()
        .map(|r| {
            vec![
                r.figure.into(),
                r.case.into(),
                r.quantity.into(),
                r.unit.into(),
                r.relation_symbol().into(),
                r.paper.to_string(),
                r.tool.to_string(),
                r.relative_difference.to_string(),
                r.agrees.to_string(),
                r.tolerance.unwrap_or(0.0).to_string(),
            ]
        })
        .collect();
    let csv = dir.join("table.csv");
    write_csv_records(&csv, &header, &rows)?;
    Ok(csv)
}

/// The paper-against-tool table and its notes.
fn print_rows(rep: &Reproduction) {
    outln!("LGH97 (Lu, Grant & Hayward, ICRA 1997): the paper's figures beside smasim's");
    outln!(
        "{:<10} {:<16} {:<46} {:>8} {:>8} {:>9}  status",
        "figure",
        "case",
        "quantity",
        "paper",
        "smasim",
        "diff"
    );
    for r in &rep.rows {
        outln!(
            "{:<10} {:<16} {:<46} {:>8} {:>8} {:>9}  {}",
            r.figure,
            r.case,
            format!("{} ({})", r.quantity, r.unit),
            format!("{} {}", r.relation_symbol(), r.paper),
            smasim::reproduce::significant(r.tool, 3),
            smasim::reproduce::percent(r.relative_difference),
            r.status()
        );
    }
    for w in &rep.warnings {
        outln!("note: {w}");
    }
    outln!();
}

/// The rise times in still air and the current they need.
fn print_speeds(rep: &Reproduction) {
    outln!("rise times in still air (output held at its rest length) and the current they need:");
    for sp in &rep.speeds {
        outln!(
            "  {:<16} paper ≈ {:.0} ms: {:.3} A per fibre ({:.1} A at the terminals), simulated rise {}, cooling {}, steady C i²/a {:.0} K if held",
            sp.case,
            sp.paper_rise_time_s * 1e3,
            sp.current_per_fiber_A,
            sp.terminal_current_A,
            sp.rise_time_s.map_or("—".into(), |t| format!("{:.1} ms", t * 1e3)),
            sp.cooling_time_s.map_or("—".into(), |t| format!("{:.0} ms", t * 1e3)),
            sp.steady_rise_K
        );
    }
}

/// The comparisons with the other actuators, and the forces the paper quotes for them.
fn print_comparisons(rep: &Reproduction) {
    for c in &rep.comparisons {
        outln!();
        outln!("{}", c.title);
        for r in &c.rows {
            let f = |x: Option<f64>| {
                x.map_or("—".to_string(), |v| smasim::reproduce::significant(v, 3))
            };
            outln!(
                "  [{:<8}] {:<44} force at the stroke {:>9} N, max {:>9} N, mass {:>8} g, rise {:>8} ms",
                r.kind,
                r.name,
                f(r.force_at_stroke_N),
                f(r.max_force_N),
                f(r.mass_kg.map(|m| m * 1e3)),
                f(r.rise_time_s.map(|t| t * 1e3))
            );
        }
        for (what, force) in &c.quoted {
            outln!("  [quoted  ] {what:<44} max {force:.0} N");
        }
    }
}
