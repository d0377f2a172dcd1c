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

/// The current a case needs for the paper's rise time, with what that current implies.
#[allow(non_snake_case)]
#[derive(Debug, Clone, serde::Serialize)]
pub struct SpeedRow {
    pub case: &'static str,
    /// The paper's rise time, s.
    pub paper_rise_time_s: f64,
    /// Current per fibre whose simulated rise (blocked at rest) is the paper's, A.
    pub current_per_fiber_A: f64,
    /// The same at the terminals (all parallel paths), A.
    pub terminal_current_A: f64,
    /// Simulated rise and cooling (in still air) at that current, s.
    pub rise_time_s: Option<f64>,
    pub cooling_time_s: Option<f64>,
    /// Steady temperature rise C i²/a that current would reach if held, K.
    pub steady_rise_K: f64,
}

/// A comparison of SMA actuators with another technology in one envelope (LGH97 §4.3–4.4).
#[derive(Debug, Clone, serde::Serialize)]
pub struct ComparisonTable {
    pub title: String,
    pub rows: Vec<crate::compare::Row>,
    /// Figures the paper quotes without a model here: (what, maximum force in N).
    pub quoted: Vec<(String, f64)>,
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
    pub speeds: Vec<SpeedRow>,
    pub comparisons: Vec<ComparisonTable>,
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

    let (speeds, comparisons) = paper_comparisons(&mut rows, &mut figures, progress)?;
    fig6(&mut figures)?;
    Ok(Reproduction {
        rows,
        figures,
        simulations,
        warnings,
        speeds,
        comparisons,
    })
}

/// The LGH97-calibrated material of the reproduction.
fn lgh97() -> Result<crate::model::material::Material> {
    crate::config::preset("lgh97")
        .map(|p| p.material)
        .ok_or_else(|| Error::Input("the lgh97 preset is missing".into()))
}

/// Fig. 6: hot pull at a 0.3 mm stroke of configuration A's class (4 notches, 90°, Ø6 mm, 100 µm)
/// against the rest length (4 cells) with the two roots of F = 5 N, and against the number of
/// disks at 13 mm.
fn fig6(figures: &mut Vec<Figure>) -> Result<()> {
    use crate::design::{force_vs_disks, force_vs_length, length_roots, Choice};
    let m = lgh97()?;
    let choice = Choice {
        fiber_diameter: 100e-6,
        disks: 5,
        notches: 4,
        offset_angle: 90f64.to_radians(),
        notch_diameter: 6e-3,
        disk_thickness: 0.0,
    };
    let stroke = 0.3e-3;
    let lengths: Vec<f64> = (1..=240).map(|k| k as f64 * 0.3e-3).collect();
    let curve = force_vs_length(&m, &choice, stroke, &lengths)?;
    let roots = length_roots(&m, &choice, stroke, 5.0)?;
    let mut left = Chart::new(
        "LGH97 Fig. 6 (left): force against length at a 0.3 mm stroke",
        "actuator length (mm)",
        "hot force at the stroke (N)",
    )
    .series(
        "4 notches, 4 cells, 90°, Ø6 mm, 100 µm",
        curve.iter().map(|p| (p.length_m * 1e3, p.force_N)),
        Style::Line,
    )
    .series("required 5 N", [(0.0, 5.0), (72.0, 5.0)], Style::Dashed);
    for (r, side) in [(roots.shorter_m, "shorter"), (roots.longer_m, "longer")] {
        if let Some(l) = r {
            left = left.marker(l * 1e3, 5.0, format!("{side} root {:.2} mm", l * 1e3));
        }
    }
    left = left.marker(
        roots.max_force_length_m * 1e3,
        roots.max_force_N,
        format!("peak {:.2} N", roots.max_force_N),
    );
    figures.push(Figure {
        stem: "fig6-force-length".into(),
        label: "Fig. 6".into(),
        chart: left,
    });
    let disks = force_vs_disks(&m, &choice, stroke, 13e-3, 2..=16)?;
    let right = Chart::new(
        "LGH97 Fig. 6 (right): force against disks, 13 mm, 0.3 mm stroke",
        "disks",
        "hot force at the stroke (N)",
    )
    .series(
        "100 µm fibres, 4 notches, 90°",
        disks.iter().map(|p| (p.disks as f64, p.force_N)),
        Style::LinePoints,
    );
    figures.push(Figure {
        stem: "fig6-force-disks".into(),
        label: "Fig. 6".into(),
        chart: right,
    });
    Ok(())
}

/// §4.3–4.4: the paper's SMA actuators against the solenoid and the McKibben muscle, and the
/// currents their quoted rise times need.
fn paper_comparisons(
    rows: &mut Vec<Row>,
    figures: &mut Vec<Figure>,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<(Vec<SpeedRow>, Vec<ComparisonTable>)> {
    use crate::compare::{row as table_row, SmaActuator};
    use crate::design::{transient, Speed};
    use crate::model::comparison::{Comparable, McKibben, Solenoid};
    use crate::model::thermal::{Cooling, Fluid};
    use crate::plot::force_travel_chart;
    progress("§4.3–4.4: comparisons and rise times");
    let m = lgh97()?;
    let air = Speed {
        current_per_fiber: 1.0,
        ambient: 293.15,
        cooling: Cooling::Natural(Fluid::Air),
    };
    // rise times: microgripper B ≈ 30 ms, muscle with 200 µm fibres ≈ 60 ms, in still air
    let mut speeds = Vec::new();
    let actuator = |name: &str| -> Result<crate::model::actuator::ActuatorSpec> {
        Ok(build(&example_config(name)?)?.actuator)
    };
    let specs = [
        ("microgripper A", "microgripper-a", None),
        ("microgripper B", "microgripper-b", Some(0.030)),
        ("muscle, 100 µm", "muscle-100um", None),
        ("muscle, 200 µm", "muscle-200um", Some(0.060)),
    ];
    let mut currents = std::collections::HashMap::new();
    for (case, name, target) in specs {
        let spec = actuator(name)?;
        let d_f = spec.geometry.fiber_diameter();
        let i0 = crate::compare::default_current(&m, d_f, air.ambient, &air.cooling);
        let i = match target {
            Some(t) => {
                let i = transient::current_for_rise(&m, &spec, &air, t, i0, 40.0 * i0)?;
                let sp = Speed {
                    current_per_fiber: i,
                    ..air.clone()
                };
                let res = transient::speed_of(&m, &spec, &sp)?;
                let (c, a) = crate::design::speed::heating_constants(&m, d_f, &sp);
                speeds.push(SpeedRow {
                    case,
                    paper_rise_time_s: t,
                    current_per_fiber_A: i,
                    terminal_current_A: i * spec.paths as f64,
                    rise_time_s: res.rise_time,
                    cooling_time_s: res.cooling_time,
                    steady_rise_K: c * i * i / a,
                });
                i
            }
            None => i0,
        };
        currents.insert(name, (spec, i));
    }
    let sma = |name: &str, label: &str, envelope: f64| -> Result<SmaActuator> {
        let (spec, i) = currents
            .get(name)
            .cloned()
            .ok_or_else(|| Error::Run(format!("no case {name}")))?;
        let sp = Speed {
            current_per_fiber: i,
            ..air.clone()
        };
        let rise = transient::rise_time(&m, &spec, &sp)?;
        Ok(SmaActuator::new(
            format!("{label} at {:.2} A per fibre", i),
            &m,
            spec,
            envelope,
            rise,
            i,
        ))
    };
    // §4.3 microgripper: A and B against the Ku & Salcudean solenoid
    let a = sma("microgripper-a", "SMA configuration A", 6e-3)?;
    let b = sma("microgripper-b", "SMA configuration B", 6e-3)?;
    let sol = Solenoid::microgripper();
    let list: Vec<&dyn Comparable> = vec![&a, &b, &sol];
    figures.push(Figure {
        stem: "compare-microgripper".into(),
        label: "§4.3".into(),
        chart: force_travel_chart("LGH97 §4.3: microgripper actuators in Ø6 × 13 mm", &list),
    });
    let sol_row = table_row(&sol, 0.3e-3);
    rows.push(Row::new(
        "§4.3",
        "solenoid",
        "force at 0.3 mm (calibrated preset)",
        "N",
        Relation::AtMost,
        1.0,
        sol_row.force_at_stroke_N.unwrap_or(f64::NAN),
    ));
    let mg = ComparisonTable {
        title: "§4.3 microgripper: SMA configurations A and B against the solenoid".into(),
        rows: list.iter().map(|x| table_row(*x, 0.3e-3)).collect(),
        quoted: vec![],
    };
    // §4.4 muscle: 100 and 200 µm against the Bridgestone McKibben muscle
    let m100 = sma("muscle-100um", "SMA muscle, 100 µm", 15e-3)?;
    let m200 = sma("muscle-200um", "SMA muscle, 200 µm", 15e-3)?;
    let bridgestone = McKibben::bridgestone();
    let list: Vec<&dyn Comparable> = vec![&m100, &m200, &bridgestone];
    figures.push(Figure {
        stem: "compare-muscle".into(),
        label: "§4.4".into(),
        chart: force_travel_chart("LGH97 §4.4: muscle-size actuators in Ø15 × 147 mm", &list),
    });
    let b_row = table_row(&bridgestone, 25e-3);
    rows.push(Row::new(
        "§4.4",
        "Bridgestone",
        "pull at 4 bar, 25 mm (calibrated preset)",
        "N",
        Relation::About,
        50.0,
        b_row.force_at_stroke_N.unwrap_or(f64::NAN),
    ));
    rows.push(Row::new(
        "§4.4",
        "Bridgestone",
        "maximum tension (rated pressure, calibrated)",
        "N",
        Relation::About,
        260.0,
        bridgestone.rated_max_force(),
    ));
    let m200_max = table_row(&m200, 25e-3).max_force_N.unwrap_or(f64::NAN);
    rows.push(Row::new(
        "§4.4",
        "muscle, 200 µm",
        "max tension vs nylon-shell McKibben",
        "N",
        Relation::AtLeast,
        110.0,
        m200_max,
    ));
    rows.push(Row::new(
        "§4.4",
        "muscle, 200 µm",
        "max tension vs fibreglass-shell McKibben",
        "N",
        Relation::AtLeast,
        56.0,
        m200_max,
    ));
    let mu = ComparisonTable {
        title: "§4.4 muscle: SMA 100 µm and 200 µm against the Bridgestone McKibben muscle".into(),
        rows: list.iter().map(|x| table_row(*x, 25e-3)).collect(),
        quoted: vec![
            (
                "McKibben, nylon shell (Chou & Hannaford, quoted)".into(),
                110.0,
            ),
            ("McKibben, fibreglass shell (quoted)".into(), 56.0),
        ],
    };
    Ok((speeds, vec![mg, mu]))
}

/// Escapes text for HTML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The self-contained HTML report: every figure inline (the SVG text given per stem), labelled with
/// the paper's figure number and linked to its PNG, the paper-against-tool table, rise times and the
/// comparisons. `svg(stem)` returns the SVG of a written figure.
pub fn html_report(rep: &Reproduction, svg: &dyn Fn(&str) -> Option<String>) -> String {
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>smasim: LGH97 reproduced</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}td:first-child,td:nth-child(2),td:nth-child(3),th{text-align:left}.differs{background:#fde2e2}.ok{background:#e6f4e6}figure{margin:2em 0}figure svg{width:100%;height:auto}figcaption{font-weight:bold}</style></head><body>\n");
    h.push_str("<h1>Lu, Grant &amp; Hayward (ICRA 1997), reproduced by smasim</h1>\n");
    h.push_str("<p>Every case study of the paper run from the embedded examples. The reconstructions the paper leaves open are stated in each example file. Relative difference = (smasim − paper)/paper; bounds (&gt;, &lt;) are met or not.</p>\n");
    h.push_str("<h2>The paper's figures beside smasim's</h2>\n<table><tr><th>figure</th><th>case</th><th>quantity</th><th>paper</th><th>smasim</th><th>difference</th><th></th></tr>\n");
    for r in &rep.rows {
        let class = if r.agrees { "ok" } else { "differs" };
        h.push_str(&format!(
            "<tr class=\"{class}\"><td>{}</td><td>{}</td><td>{} ({})</td><td>{} {}</td><td>{:.4}</td><td>{:+.1} %</td><td>{}</td></tr>\n",
            esc(r.figure), esc(r.case), esc(r.quantity), esc(r.unit), r.relation_symbol(), r.paper, r.tool, r.relative_difference * 100.0,
            if r.agrees { "agrees" } else { "differs" }
        ));
    }
    h.push_str("</table>\n");
    if !rep.warnings.is_empty() {
        h.push_str("<ul>");
        for w in &rep.warnings {
            h.push_str(&format!("<li>{}</li>", esc(w)));
        }
        h.push_str("</ul>\n");
    }
    h.push_str("<h2>Rise times and the current they need (still air, output held at its rest length)</h2>\n<table><tr><th>case</th><th>paper rise</th><th>current per fibre</th><th>terminal current</th><th>simulated rise</th><th>cooling</th><th>steady C i²/a if held</th></tr>\n");
    for s in &rep.speeds {
        let ms = |x: Option<f64>| x.map_or("—".into(), |v| format!("{:.1} ms", v * 1e3));
        h.push_str(&format!(
            "<tr><td>{}</td><td>{:.0} ms</td><td>{:.3} A</td><td>{:.1} A</td><td>{}</td><td>{}</td><td>{:.0} K</td></tr>\n",
            esc(s.case), s.paper_rise_time_s * 1e3, s.current_per_fiber_A, s.terminal_current_A, ms(s.rise_time_s), ms(s.cooling_time_s), s.steady_rise_K
        ));
    }
    h.push_str("</table>\n");
    for c in &rep.comparisons {
        h.push_str(&format!("<h2>{}</h2>\n<table><tr><th>kind</th><th>actuator</th><th>force at the stroke (N)</th><th>max force (N)</th><th>stroke (mm)</th><th>mass (g)</th><th>rise (ms)</th><th>work (mJ)</th><th>work/mass (J/kg)</th><th>power (W)</th></tr>\n", esc(&c.title)));
        let f = |x: Option<f64>, k: f64| x.map_or("—".into(), |v| format!("{:.3}", v * k));
        for r in &c.rows {
            h.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                r.kind, esc(&r.name), f(r.force_at_stroke_N, 1.0), f(r.max_force_N, 1.0), f(r.stroke_m, 1e3), f(r.mass_kg, 1e3),
                f(r.rise_time_s, 1e3), f(r.work_J, 1e3), f(r.work_per_mass_J_per_kg, 1.0), f(r.power_W, 1.0)
            ));
        }
        for (what, force) in &c.quoted {
            h.push_str(&format!("<tr><td>quoted</td><td>{}</td><td>—</td><td>{force:.0}</td><td colspan=\"6\">as quoted by LGH97</td></tr>\n", esc(what)));
        }
        h.push_str("</table>\n");
    }
    h.push_str("<h2>Figures</h2>\n");
    for f in &rep.figures {
        h.push_str(&format!(
            "<figure id=\"{}\"><figcaption>{}: {}</figcaption>\n",
            esc(&f.stem),
            esc(&f.label),
            esc(&f.chart.title)
        ));
        match svg(&f.stem) {
            Some(s) => {
                let body = s.find("<svg").map_or(s.as_str(), |k| &s[k..]);
                h.push_str(body);
            }
            None => h.push_str("<p>(figure not written)</p>"),
        }
        h.push_str(&format!(
            "\n<p><a href=\"{0}.png\">{0}.png</a> · <a href=\"{0}.svg\">{0}.svg</a></p></figure>\n",
            esc(&f.stem)
        ));
    }
    h.push_str("</body></html>\n");
    h
}
