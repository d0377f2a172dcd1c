//! `smasim simulate CONFIG`: time-domain response to the drive; trace.csv, summary.json and plots.

use super::common::{out_dir, print_json, report_written, warn_all, ScenarioArgs};
use super::figures::{figure, fmt_figure, FIGURES};
use super::response::response_plots;
use clap::Args;
use smasim::model::thermal::ZERO_CELSIUS;
use smasim::output::{write_csv_stream, write_json};
use smasim::scenario::Scenario;
use smasim::sim::{Outcome, Summary};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output directory (default out/simulate/)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print summary.json on stdout instead of the human summary
    #[arg(long)]
    pub json: bool,
    /// Skip the plots (trace.csv and summary.json only)
    #[arg(long)]
    pub no_plots: bool,
    /// With a [control] table: choose the PID gains that minimise the integral of |error| over
    /// the set-point profile (the `fit` optimiser), print them, write gains.toml, and run with them
    #[arg(long)]
    pub tune: bool,
    /// Prediction bands: draw N parameter sets from the covariance of a fitted fragment (--with
    /// fitted.toml), simulate each, and report the 5–95 % band of every trace column (bands.csv)
    /// and summary figure (summary.json "band"); at most as many as the traces fit in 1 GB (every
    /// sample's trace is held for the quantiles: 1000 rows of an 18-column trace take 144 kB)
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(2..=smasim_app::bands::MAX_SAMPLES as i64))]
    pub samples: Option<u32>,
    /// Seed of the --samples draws
    #[arg(long, default_value_t = 1, requires = "samples")]
    pub seed: u64,
}

pub fn exec(args: SimulateArgs) -> anyhow::Result<u8> {
    let loaded = args.scenario.load()?;
    // a [control] table: the closed loop (commands/control.rs)
    match super::control::of(&loaded)? {
        Some(ctl) => {
            let dir = out_dir(&args.out, "simulate");
            return super::control::simulate(
                &loaded,
                &ctl,
                args.tune,
                &dir,
                args.json,
                args.no_plots,
            );
        }
        None if args.tune => {
            return Err(smasim::Error::Input(
                "--tune chooses the gains of a [control] table, and the configuration has none"
                    .into(),
            )
            .into())
        }
        None => {}
    }
    warn_all(&loaded.warnings);
    let sc = &loaded.scenario;
    let out = smasim::sim::simulate(sc).map_err(|e| loaded.config.locate_stop(e))?;
    let bands = match args.samples {
        Some(n) => {
            let cells = out.samples.len() * smasim::trace::header(sc.antagonist.is_some()).len();
            Some(super::bands::run(&loaded, n as usize, args.seed, cells)?)
        }
        None => None,
    };
    // the files are written as one set: into a staging directory, then moved into place
    let set = smasim::output::OutputSet::begin(&out_dir(&args.out, "simulate"))?;
    let dir = set.dir().to_path_buf();
    let antagonist = sc.antagonist.is_some();
    let header = smasim::trace::header(antagonist);
    let mut written = Vec::new();
    let trace = dir.join("trace.csv");
    write_csv_stream(
        &trace,
        &header,
        out.samples
            .iter()
            .map(|s| smasim::trace::row(s, antagonist)),
    )?;
    written.push(trace);
    if let Some(b) = &bands {
        let p = dir.join("bands.csv");
        super::bands::write_csv(b, &p, &header)?;
        written.push(p);
    }
    warn_all(&smasim_app::simulate::run_warnings(&out));
    // the report the browser shows too (the application layer's), with the bands beside it
    let mut summary =
        smasim_app::simulate::SimulateReport::new(&sc.name, &out, &loaded.warnings).json()?;
    if let (serde_json::Value::Object(m), Some(b)) = (&mut summary, &bands) {
        m.insert("band".into(), b.summary_json());
    }
    let sp = dir.join("summary.json");
    write_json(&sp, &summary)?;
    written.push(sp);
    if !args.no_plots {
        written.extend(response_plots(sc, &out, &dir, bands.as_ref())?);
    }
    if args.json {
        print_json(&summary)?;
    } else {
        print_summary(sc, &out);
        if let Some(b) = &bands {
            super::bands::print(b);
        }
    }
    let written = set.commit(&written)?;
    report_written(&written);
    Ok(0)
}

/// The human summary of a run: its work, the first figures, the rise and fall times and the
/// electrical energy.
fn print_summary(sc: &Scenario, out: &Outcome) {
    let s = &out.summary;
    outln!(
        "{}: {} samples, {} steps ({} rejected), {:.3} ms wall",
        sc.name,
        out.samples.len(),
        s.steps,
        s.rejected_steps,
        s.wall_time_s * 1e3
    );
    for (key, label) in &FIGURES[..3] {
        let v = figure(s, key).unwrap_or(f64::NAN);
        outln!("  {label:<18} {}", fmt_figure(key, &[v]));
    }
    let (rise_from, fall_from) = smasim::sim::drive_onsets(sc, sc.simulation.duration);
    for (key, t, from) in [
        ("rise_time_s", s.rise_time_s, rise_from),
        ("fall_time_s", s.fall_time_s, fall_from),
    ] {
        outln!(
            "  {:<18} {}",
            FIGURES.iter().find(|f| f.0 == key).map_or("", |f| f.1),
            response_time(sc, s, key, t, from)
        );
    }
    outln!(
        "  electrical energy  {:.4} J (heat balance {:.1e}, written V·I {:.1e})",
        s.energy_J,
        s.energy_balance_error,
        s.electrical_energy_error
    );
}

/// A rise or fall time `t` (figure `key`) counted from the drive's onset `from`: a dash without
/// a stroke or a crossing; under a prescribed temperature (never off), where it counts from and
/// the temperature at the crossing.
fn response_time(
    sc: &Scenario,
    s: &Summary,
    key: &str,
    t: Option<f64>,
    from: Option<f64>,
) -> String {
    let oven = matches!(sc.supply.source, smasim::model::drive::Source::Temperature);
    match (t, from) {
        _ if !smasim::sim::has_stroke(sc, s.max_stroke_m) => format!(
            "— (no stroke: the largest is under {} % of the free stroke)",
            smasim::units::fmt_num(smasim::sim::MIN_RISE_STROKE * 100.0)
        ),
        (None, _) => "—".into(),
        (Some(t), Some(t0)) if oven => format!(
            "{} (from {} at t = {} s, to {:.2} °C)",
            fmt_figure(key, &[t]),
            if key == "rise_time_s" {
                "the start of heating"
            } else {
                "the start of cooling"
            },
            smasim::units::fmt_num(t0),
            sc.drive.current(t0 + t) - ZERO_CELSIUS
        ),
        (Some(t), _) => fmt_figure(key, &[t]),
    }
}
