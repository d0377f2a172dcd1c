//! `smasim reproduce`: every case study of LGH97 from the embedded examples; plots, a table of the
//! paper's figures beside the tool's, and `--json` for the same table.

use super::common::{out_dir, print_json, report_written};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use smasim::output::{write_csv_records, write_json};
use smasim::plot::write_chart;
use std::path::PathBuf;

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
    let dir = out_dir(&args.out, "reproduce");
    let mut written = Vec::new();
    for f in &rep.figures {
        written.extend(write_chart(&f.chart, &dir.join(&f.stem))?);
    }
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
            ]
        })
        .collect();
    let csv = dir.join("table.csv");
    write_csv_records(&csv, &header, &rows)?;
    written.push(csv);
    let json = serde_json::json!({ "rows": rep.rows, "warnings": rep.warnings, "simulations": rep.simulations });
    let jp = dir.join("table.json");
    write_json(&jp, &json)?;
    written.push(jp);
    if args.json {
        print_json(&json)?;
    } else {
        println!("LGH97 (Lu, Grant & Hayward, ICRA 1997): the paper's figures beside smasim's");
        println!(
            "{:<10} {:<16} {:<44} {:>10} {:>10} {:>8}  ",
            "figure", "case", "quantity", "paper", "smasim", "diff"
        );
        for r in &rep.rows {
            println!(
                "{:<10} {:<16} {:<44} {:>10} {:>10} {:>7.1}%  {}",
                r.figure,
                r.case,
                format!("{} ({})", r.quantity, r.unit),
                format!("{} {}", r.relation_symbol(), r.paper),
                format!("{:.3}", r.tool),
                r.relative_difference * 100.0,
                if r.agrees { "ok" } else { "differs" }
            );
        }
        for w in &rep.warnings {
            println!("note: {w}");
        }
        println!(
            "{} simulations in {:.2} s",
            rep.simulations,
            started.elapsed().as_secs_f64()
        );
    }
    report_written(&written);
    Ok(0)
}
