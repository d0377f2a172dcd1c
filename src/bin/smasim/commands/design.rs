//! `smasim design --force F --stroke S --diameter D --length L`: woven geometries that meet force,
//! stroke, envelope and speed requirements, ranked (LGH97 §4.1); speeds from transient simulations.

use super::common::{out_dir, print_json, report_written};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use smasim::design::transient::{self, SpeedSettings};
use smasim::design::{Design, Requirement, SearchOutcome};
use smasim::model::material::Material;
use smasim::output::{csv_f64, csv_opt_f64, write_csv_serialized, write_json};
use smasim::plot::{write_chart, Chart};
use smasim::Error;
use smasim_app::woven::{Terminals, WovenReport, WovenRequest};
use std::path::{Path, PathBuf};

pub use super::design_args::{DesignArgs, DesignCommand};

/// One row of `designs.csv`: these columns, in this order (the README's contract notes).
#[allow(non_snake_case)]
#[derive(Debug, Default, serde::Serialize)]
struct DesignRow {
    rank: usize,
    disks: u32,
    notches: u32,
    #[serde(serialize_with = "csv_f64")]
    offset_angle_deg: f64,
    #[serde(serialize_with = "csv_f64")]
    notch_diameter_m: f64,
    #[serde(serialize_with = "csv_f64")]
    fiber_diameter_m: f64,
    #[serde(serialize_with = "csv_f64")]
    gap_m: f64,
    #[serde(serialize_with = "csv_f64")]
    length_m: f64,
    #[serde(serialize_with = "csv_f64")]
    force_N: f64,
    #[serde(serialize_with = "csv_f64")]
    margin: f64,
    #[serde(serialize_with = "csv_f64")]
    fiber_strain: f64,
    #[serde(serialize_with = "csv_f64")]
    fiber_stress_Pa: f64,
    #[serde(serialize_with = "csv_f64")]
    gain: f64,
    #[serde(serialize_with = "csv_f64")]
    fiber_mass_kg: f64,
    short_lived: bool,
    #[serde(serialize_with = "csv_opt_f64")]
    rise_time_s: Option<f64>,
    #[serde(serialize_with = "csv_opt_f64")]
    cooling_time_s: Option<f64>,
    #[serde(serialize_with = "csv_f64")]
    terminal_current_A: f64,
    #[serde(serialize_with = "csv_f64")]
    terminal_voltage_V: f64,
    #[serde(serialize_with = "csv_f64")]
    terminal_resistance_ohm: f64,
    config: String,
}

impl DesignRow {
    fn new(rank: usize, d: &Design, t: &Terminals) -> Self {
        DesignRow {
            terminal_current_A: t.current_A,
            terminal_voltage_V: t.voltage_V,
            terminal_resistance_ohm: t.resistance_ohm,
            config: format!("designs/{rank:02}.toml"),
            rank,
            disks: d.disks,
            notches: d.notches,
            offset_angle_deg: d.offset_angle_deg,
            notch_diameter_m: d.notch_diameter_m,
            fiber_diameter_m: d.fiber_diameter_m,
            gap_m: d.gap_m,
            length_m: d.length_m,
            force_N: d.force_N,
            margin: d.margin,
            fiber_strain: d.fiber_strain,
            fiber_stress_Pa: d.fiber_stress_Pa,
            gain: d.gain,
            fiber_mass_kg: d.fiber_mass_kg,
            short_lived: d.short_lived,
            rise_time_s: d.rise_time_s,
            cooling_time_s: d.cooling_time_s,
        }
    }
}

/// The hot force–extension curves of the (up to six) best designs, with the requirement marked.
fn best_designs_chart(
    material: &Material,
    req: &Requirement,
    designs: &[Design],
    speeds: &SpeedSettings,
) -> Result<Chart, Error> {
    let mut chart = Chart::new(
        "hot force against extension of the best designs",
        "extension from the memorized length (mm)",
        "force (N)",
    );
    let shown = &designs[..designs.len().min(6)];
    let mut curves = Vec::with_capacity(shown.len());
    for d in shown {
        let speed = speeds.for_fiber(material, d.fiber_diameter_m);
        let points = transient::hot_force_curve(material, d, &speed, d.stroke_m)?;
        curves.push(
            points
                .iter()
                .map(|p| (p.displacement_m * 1e3, p.force_N))
                .collect::<Vec<_>>(),
        );
    }
    // designs of one pull (the same class at other disk counts) share one curve, named for all
    let groups = smasim::plot::identical_groups(&curves);
    let kept: Vec<Vec<(f64, f64)>> = groups.iter().map(|g| curves[g[0]].clone()).collect();
    let styles = smasim::plot::distinct_styles(&kept);
    for ((g, c), style) in groups.iter().zip(kept).zip(styles) {
        let d = &shown[g[0]];
        let mut name = format!(
            "#{} {}d {}n {:.0}° {:.0} µm",
            g[0] + 1,
            d.disks,
            d.notches,
            d.offset_angle_deg,
            d.fiber_diameter_m * 1e6
        );
        if g.len() > 1 {
            let others: Vec<String> = g[1..].iter().map(|k| format!("#{}", k + 1)).collect();
            name.push_str(&format!(" = {}", others.join(", ")));
        }
        if groups.len() == 1 {
            // a chart of one curve has no legend: its owners go in the title
            chart.title = format!("{}: {name}", chart.title);
        }
        chart = chart.series(name, c, style);
    }
    // the requirement at the contracted end of #1's stroke (its extended end less the stroke)
    let x = designs
        .first()
        .map_or(req.stroke, |d| d.stroke_m - req.stroke);
    let x = if x > 0.0 { x } else { req.stroke };
    Ok(chart.marker(x * 1e3, req.force, "requirement"))
}

/// The application layer's request from the arguments (its defaults are the arguments').
fn woven_request(args: &DesignArgs) -> WovenRequest {
    WovenRequest {
        force: args.force.clone(),
        stroke: args.stroke.clone(),
        diameter: args.diameter.clone(),
        length: args.length.clone(),
        force_at: args.force_at.clone(),
        clearance: args.clearance.clone(),
        max_strain: args.max_strain.clone(),
        max_stress: args.max_stress.clone(),
        min_notch_pitch: args.min_notch_pitch.clone(),
        fiber: args.fiber.clone(),
        min_fiber: args.min_fiber.clone(),
        material: args.material.clone(),
        disk_thickness: args.disk_thickness.clone(),
        max_contraction: args.max_contraction.clone(),
        notches: args.notches.clone(),
        disks: args.disks.clone(),
        angles: args.angles.clone(),
        current: args.current.clone(),
        max_rise_time: args.max_rise_time.clone(),
        medium: args.medium.clone(),
        flow_speed: args.flow_speed.clone(),
        ambient: args.ambient.clone(),
        objective: args.objective.clone(),
        top: args.top,
    }
}

/// The table of designs on stdout.
fn print_designs(outcome: &SearchOutcome, terms: &[Terminals], search_time: f64) {
    println!(
        "{} candidates in {:.1} ms ({} feasible); objective {}",
        outcome.evaluated,
        search_time * 1e3,
        outcome.stats.feasible,
        outcome.objective
    );
    if !outcome.designs.is_empty() {
        println!(
            "{:>3} {:>5} {:>7} {:>7} {:>8} {:>7} {:>8} {:>8} {:>9} {:>7} {:>8} {:>6} {:>9} {:>9} {:>9} {:>7} {:>7} {:>7}",
            "#", "disks", "notches", "angle°", "D (mm)", "fibre", "gap(mm)", "L (mm)", "force (N)", "margin", "strain", "gain", "mass (mg)", "rise (ms)", "cool (ms)", "I (A)", "V (V)", "R (Ω)"
        );
        for (k, (d, t)) in outcome.designs.iter().zip(terms).enumerate() {
            let ms = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{:.1}", v * 1e3));
            println!(
                "{:>3} {:>5} {:>7} {:>7.1} {:>8.3} {:>5.0}µm {:>8.3} {:>8.3} {:>9.3} {:>7.3} {:>7.3}% {:>6.3} {:>9.3} {:>9} {:>9} {:>7.3} {:>7.3} {:>7.3}{}",
                k + 1, d.disks, d.notches, d.offset_angle_deg, d.notch_diameter_m * 1e3, d.fiber_diameter_m * 1e6,
                d.gap_m * 1e3, d.length_m * 1e3, d.force_N, (d.margin * 1e3).round() / 1e3 + 0.0, d.fiber_strain * 100.0, d.gain,
                d.fiber_mass_kg * 1e6, ms(d.rise_time_s), ms(d.cooling_time_s),
                t.current_A, t.voltage_V, t.resistance_ohm,
                if d.short_lived { "  short-lived (> 172 MPa)" } else { "" }
            );
        }
        println!(
            "rise: to 90 % of the full hot pull at the constant current; cool: back within 10 % after a pulse of that length, as designs/NN.toml drive it"
        );
    }
}

pub fn exec(mut args: DesignArgs) -> anyhow::Result<u8> {
    if let Some(DesignCommand::Material(a)) = args.command.take() {
        return super::design_material::exec(a);
    }
    match args.kind.as_str() {
        "woven" => {}
        "wire" => return super::design_wire::exec_wire(&args),
        k => {
            return Err(Error::Input(format!("--kind `{k}`: expected woven or wire")).into());
        }
    }
    if args.max_total_strain.is_some() {
        return Err(Error::Input(
            "--max-total-strain bounds a wire's total strain (--kind wire); a woven fibre's strain at rest is --max-strain".into(),
        )
        .into());
    }
    let search = woven_request(&args).prepare()?;
    let bar =
        ProgressBar::with_draw_target(Some(search.candidates()?), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {human_pos}/{human_len} candidates {eta}")
            .expect("valid template"),
    );
    let started = std::time::Instant::now();
    let inc = |n: u64| bar.inc(n);
    let found = search.search(Some(&inc))?;
    bar.finish_and_clear();
    let search_time = started.elapsed().as_secs_f64();
    let report = search.finish(found)?;
    let (outcome, terms) = (&report.outcome, &report.terminals);
    // the files are written as one set: into a staging directory, then moved into place
    let set = smasim::output::OutputSet::begin(&out_dir(&args.out, "design"))?;
    let json = report.json()?;
    let written = write_designs(set.dir(), &report, &json)?;
    if args.json {
        print_json(&json)?;
    } else {
        print_designs(outcome, terms, search_time);
    }
    if let Some(why) = report.infeasible_message() {
        // a failed search writes nothing: the previous designs in --out stay as they were
        drop(set);
        match &outcome.infeasible {
            Some(_) => eprintln!("no feasible design: {why}"),
            None => eprintln!("{why}"),
        }
        return Ok(1);
    }
    let written = set.commit(&written)?;
    report_written(&written);
    Ok(0)
}

/// The search's files in `dir`: designs.json, a configuration per design (designs/NN.toml),
/// designs.csv and, where there are designs, their chart.
fn write_designs(
    dir: &Path,
    report: &WovenReport,
    json: &serde_json::Value,
) -> anyhow::Result<Vec<PathBuf>> {
    let (outcome, terms) = (&report.outcome, &report.terminals);
    let (material, req, speeds) = (
        &report.search.material,
        &report.search.requirement,
        &report.search.speeds,
    );
    let mut written = Vec::new();
    let jp = dir.join("designs.json");
    write_json(&jp, json)?;
    written.push(jp);
    // the directory is made by the first file written into it
    let sub = dir.join("designs");
    for (k, text) in report.configs.iter().enumerate() {
        let p = sub.join(format!("{:02}.toml", k + 1));
        smasim::output::write_atomic(&p, text.as_bytes())?;
        written.push(p);
    }
    let rows: Vec<DesignRow> = outcome
        .designs
        .iter()
        .zip(terms)
        .enumerate()
        .map(|(k, (d, t))| DesignRow::new(k + 1, d, t))
        .collect();
    let cp = dir.join("designs.csv");
    write_csv_serialized(&cp, &rows)?;
    written.push(cp);
    if !outcome.designs.is_empty() {
        let chart = best_designs_chart(material, req, &outcome.designs, speeds)?;
        written.extend(write_chart(&chart, &dir.join("designs"))?);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use smasim::design::{search, Objective, SearchSpace};
    use smasim_app::woven::DEFAULT_DISK_THICKNESS;

    /// The best designs of the README's search, the first one twice more (the same pull).
    fn designs() -> (Material, Requirement, Vec<Design>, SpeedSettings) {
        let m = smasim::config::preset("lgh97").unwrap();
        let req = Requirement::new(5.0, 0.3e-3, 6e-3, 13e-3);
        let space = SearchSpace {
            fiber_diameters: vec![100e-6],
            disk_thickness: DEFAULT_DISK_THICKNESS,
            top: 3,
            ..SearchSpace::default()
        };
        let out = search(&m.material, &req, &space, Objective::Mass, None).unwrap();
        let speeds = SpeedSettings {
            current_per_fiber: Some(1.2),
            ambient: 293.15,
            cooling: smasim::model::thermal::Cooling::Natural(smasim::model::thermal::Fluid::Air),
            model: m.model(),
        };
        (m.material, req, out.designs, speeds)
    }

    #[test]
    fn designs_of_one_pull_are_drawn_once_and_named_for_all() {
        let (m, req, found, speeds) = designs();
        let d = found[0].clone();
        let mut other = d.clone();
        other.notches += 4;
        let chart =
            best_designs_chart(&m, &req, &[d.clone(), other, d.clone(), d], &speeds).unwrap();
        assert_eq!(
            chart.series.len(),
            2,
            "{:?}",
            chart.series.iter().map(|s| &s.name).collect::<Vec<_>>()
        );
        assert!(
            chart.series[0].name.ends_with(" = #3, #4"),
            "{}",
            chart.series[0].name
        );
        assert!(
            !chart.series[1].name.contains('='),
            "{}",
            chart.series[1].name
        );
        // one curve left: no legend, so its owners are in the title
        let (m, req, found, speeds) = designs();
        let one =
            best_designs_chart(&m, &req, &[found[0].clone(), found[0].clone()], &speeds).unwrap();
        assert_eq!(one.series.len(), 1);
        assert!(one.title.ends_with(" = #2"), "{}", one.title);
    }
}
