//! `smasim reproduce`: the case studies of LGH97 run end to end from the embedded examples, with a
//! table of the paper's figures beside the tool's.

use crate::check::check;
use crate::config::Config;
use crate::curves::{curves, extensions, Family};
use crate::error::{Error, Result};
use crate::examples::example;
use crate::model::geometry::Geometry;
use crate::plot::{Chart, Style};
use crate::scenario::Scenario;
use crate::sim::simulate;
use rayon::prelude::*;

/// How the paper states a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Relation {
    /// "about", "≈": compared by relative difference.
    About,
    /// "greater than": met when the tool's value is at least the paper's.
    AtLeast,
    /// "less than": met when the tool's value is at most the paper's.
    AtMost,
}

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
    /// For bounds, whether the tool meets it; for "about", |difference| ≤ 20 %.
    pub agrees: bool,
}

impl Row {
    fn new(
        figure: &'static str,
        case: &'static str,
        quantity: &'static str,
        unit: &'static str,
        relation: Relation,
        paper: f64,
        tool: f64,
    ) -> Self {
        let rel = (tool - paper) / paper;
        let agrees = match relation {
            Relation::About => rel.abs() <= 0.2,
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
}

/// A figure of the reproduction: file stem, paper figure label and chart.
#[derive(Debug, Clone)]
pub struct Figure {
    pub stem: String,
    pub label: String,
    pub chart: Chart,
}

/// Everything `reproduce` computed.
#[derive(Debug, Clone)]
pub struct Reproduction {
    pub rows: Vec<Row>,
    pub figures: Vec<Figure>,
    /// Integrator steps and simulations run, for the record.
    pub simulations: usize,
    /// What the figures imply that the paper does not say (fibre stresses above the long-life figure).
    pub warnings: Vec<String>,
}

/// The embedded example `name` as a configuration.
pub fn example_config(name: &str) -> Result<Config> {
    let ex = example(name).ok_or_else(|| Error::Input(format!("no embedded example `{name}`")))?;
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
fn series_of(out: &crate::sim::Outcome, f: impl Fn(&crate::sim::Sample) -> f64) -> Vec<(f64, f64)> {
    out.samples.iter().map(|s| (s.time, f(s))).collect()
}

/// Runs every case of the paper and gathers the table and the figures.
pub fn reproduce(progress: &(dyn Fn(&str) + Sync)) -> Result<Reproduction> {
    let mut rows = Vec::new();
    let mut figures = Vec::new();
    let mut simulations = 0usize;
    let mut warnings = Vec::new();

    // Fig. 2: a 100 µm fibre, 50 ms pulses 0.6 … 1.1 A
    progress("Fig. 2: pulse family on one fibre");
    let fib = example_config("fig2-fibre")?;
    let amps: Vec<f64> = (0..6).map(|k| 0.6 + 0.1 * k as f64).collect();
    let runs: Vec<Result<(f64, crate::sim::Outcome, f64)>> = amps
        .par_iter()
        .map(|&i| {
            let sc = with(&fib, &[format!("drive.current={i}")])?;
            let out = simulate(&sc)?;
            let dry = with(
                &fib,
                &[
                    format!("drive.current={i}"),
                    "material.latent_heat=0".into(),
                ],
            )?;
            let rise =
                simulate(&dry)?.summary.peak_temperature_C - (dry.environment.ambient - 273.15);
            Ok((i, out, rise))
        })
        .collect();
    let mut chart = Chart::new(
        "LGH97 Fig. 2: 100 µm fibre, 50 ms pulses",
        "time (s)",
        "temperature (°C)",
    );
    let mut rises = Vec::new();
    for r in runs {
        let (i, out, rise) = r?;
        simulations += 2;
        chart = chart.series(
            format!("{i:.1} A"),
            series_of(&out, |s| s.temperature - 273.15),
            Style::Line,
        );
        rises.push((i, rise));
    }
    figures.push(Figure {
        stem: "fig2-pulse-family".into(),
        label: "Fig. 2".into(),
        chart,
    });
    let first = rises.first().expect("six amplitudes").1;
    let last = rises.last().expect("six amplitudes").1;
    rows.push(Row::new(
        "Fig. 2",
        "100 µm fibre",
        "ΔT at 0.6 A, 50 ms (no latent heat)",
        "K",
        Relation::About,
        53.0,
        first,
    ));
    rows.push(Row::new(
        "Fig. 2",
        "100 µm fibre",
        "ΔT at 1.1 A, 50 ms (no latent heat)",
        "K",
        Relation::About,
        176.0,
        last,
    ));

    // Figs. 7, 10, 11: force–displacement curves of the four designs
    progress("Figs. 7, 10, 11: force–displacement curves");
    let fractions = [0.0, 0.25, 0.5, 0.75, 1.0];
    let designs: [(&str, &str, &'static str, &'static str); 5] = [
        ("prototype", "fig7-prototype", "Fig. 7", "prototype"),
        (
            "microgripper-a",
            "fig10-microgripper-a",
            "Fig. 10",
            "microgripper A",
        ),
        (
            "microgripper-b",
            "fig10-microgripper-b",
            "Fig. 10",
            "microgripper B",
        ),
        (
            "muscle-100um",
            "fig11-muscle-100um",
            "Fig. 11",
            "muscle, 100 µm",
        ),
        (
            "muscle-200um",
            "fig11-muscle-200um",
            "Fig. 11",
            "muscle, 200 µm",
        ),
    ];
    for (name, stem, fig, case) in designs {
        let sc = build(&example_config(name)?)?;
        let rep = check(&sc)?;
        let rest = rep.free_stroke_m;
        if rep.hot_stress_Pa > crate::check::LONG_LIFE_STRESS {
            warnings.push(format!(
                "{case}: the hot force at the stroke means {:.0} MPa in the fibres, above the {:.0} MPa long-life figure",
                rep.hot_stress_Pa / 1e6,
                crate::check::LONG_LIFE_STRESS / 1e6
            ));
        }
        let xs = extensions(1.5 * rest, 61, Some(rest));
        let cs = curves(&sc, &fractions.map(Family::Fraction), &xs);
        let mut chart = Chart::new(
            format!("LGH97 {fig}: {case} (stroke {:.2} mm)", rest * 1e3),
            "extension from the memorized length (mm)",
            "force (N)",
        );
        for c in &cs {
            let Family::Fraction(xi) = c.family else {
                continue;
            };
            chart = chart.series(
                format!("ξ = {xi:.2}"),
                c.points.iter().map(|p| (p.displacement_m * 1e3, p.force_N)),
                Style::Line,
            );
        }
        chart = chart.marker(
            rest * 1e3,
            rep.hot_force_N,
            format!("{:.1} N at the stroke", rep.hot_force_N),
        );
        figures.push(Figure {
            stem: stem.into(),
            label: fig.into(),
            chart,
        });
        match name {
            "prototype" => {
                rows.push(Row::new(
                    fig,
                    case,
                    "maximum pulling force",
                    "N",
                    Relation::About,
                    4.0,
                    rep.hot_force_N,
                ));
            }
            "microgripper-a" => {
                rows.push(Row::new(
                    fig,
                    case,
                    "force at 0.3 mm stroke",
                    "N",
                    Relation::AtLeast,
                    5.0,
                    rep.hot_force_N,
                ));
                rows.push(Row::new(
                    fig,
                    case,
                    "fibre strain",
                    "%",
                    Relation::AtMost,
                    1.0,
                    rep.prestrain * 100.0,
                ));
            }
            "microgripper-b" => {
                rows.push(Row::new(
                    fig,
                    case,
                    "force at 0.3 mm stroke",
                    "N",
                    Relation::AtLeast,
                    15.0,
                    rep.hot_force_N,
                ));
                rows.push(Row::new(
                    fig,
                    case,
                    "fibre strain",
                    "%",
                    Relation::About,
                    1.7,
                    rep.prestrain * 100.0,
                ));
            }
            "muscle-100um" | "muscle-200um" => {
                let paper_force = if name == "muscle-100um" { 38.0 } else { 150.0 };
                if name == "muscle-100um" {
                    rows.push(Row::new(
                        fig,
                        case,
                        "displacement gain",
                        "–",
                        Relation::About,
                        3.4,
                        rep.gain,
                    ));
                    if let Geometry::Woven(w) = &sc.actuator.geometry {
                        rows.push(Row::new(
                            fig,
                            case,
                            "fibre strain at 25 mm (eq. 8, linearised)",
                            "%",
                            Relation::About,
                            2.0,
                            w.linearised_strain(rest) * 100.0,
                        ));
                    }
                    rows.push(Row::new(
                        fig,
                        case,
                        "fibre strain at 25 mm (exact)",
                        "%",
                        Relation::About,
                        2.0,
                        rep.prestrain * 100.0,
                    ));
                }
                rows.push(Row::new(
                    fig,
                    case,
                    "maximum tension",
                    "N",
                    Relation::About,
                    paper_force,
                    rep.hot_force_N,
                ));
            }
            _ => {}
        }
    }

    // Figs. 8/9: the prototype's open-loop families against a cold antagonist
    progress("Figs. 8/9: open-loop families of the prototype");
    let proto = example_config("prototype")?;
    let amps: Vec<f64> = (0..13).map(|k| 4.2 + 0.3 * k as f64).collect();
    let widths: Vec<f64> = (0..10).map(|k| 0.020 + 0.005 * k as f64).collect();
    let fam_a: Vec<Result<(f64, crate::sim::Outcome)>> = amps
        .par_iter()
        .map(|&i| {
            Ok((
                i,
                simulate(&with(
                    &proto,
                    &[format!("drive.current={i}"), "drive.width=0.05".into()],
                )?)?,
            ))
        })
        .collect();
    let fam_w: Vec<Result<(f64, crate::sim::Outcome)>> = widths
        .par_iter()
        .map(|&w| {
            Ok((
                w,
                simulate(&with(
                    &proto,
                    &[format!("drive.width={w}"), "drive.current=6".into()],
                )?)?,
            ))
        })
        .collect();
    let mut ca = Chart::new(
        "LGH97 Figs. 8/9 (left): 50 ms pulses, 4.2–7.8 A",
        "time (s)",
        "stroke (mm)",
    );
    for r in fam_a {
        let (i, out) = r?;
        simulations += 1;
        ca = ca.series(
            format!("{i:.1} A"),
            series_of(&out, |s| s.stroke * 1e3),
            Style::Line,
        );
    }
    let mut cw = Chart::new(
        "LGH97 Figs. 8/9 (right): 6 A pulses, 20–65 ms",
        "time (s)",
        "stroke (mm)",
    );
    for r in fam_w {
        let (w, out) = r?;
        simulations += 1;
        cw = cw.series(
            format!("{:.0} ms", w * 1e3),
            series_of(&out, |s| s.stroke * 1e3),
            Style::Line,
        );
    }
    figures.push(Figure {
        stem: "fig9-amplitudes".into(),
        label: "Figs. 8/9".into(),
        chart: ca,
    });
    figures.push(Figure {
        stem: "fig9-widths".into(),
        label: "Figs. 8/9".into(),
        chart: cw,
    });

    Ok(Reproduction {
        rows,
        figures,
        simulations,
        warnings,
    })
}
