//! `smasim check CONFIG`: validate a configuration and print its derived quantities; with
//! `--max-frequency`, also the highest cycling frequency of its heating pulse (PHYSICS §5.6).

use super::common::{eng, print_json, warn_all, ScenarioArgs};
use clap::Args;
use smasim::config::key;

#[derive(Debug, Args)]
pub struct CheckArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Print one JSON document on stdout
    #[arg(long)]
    pub json: bool,
    #[arg(long, help = format!(
        "Also find the highest frequency at which a train of the configured pulse ({} = \"pulse\" \
         or \"pwm\": its amplitude and on-time kept, the off-time shortened) makes every cycle reach \
         90 % of the full stroke and return to within 10 % of it (by simulation; JSON: \
         \"max_frequency\")",
        key::drive::kind
    ))]
    pub max_frequency: bool,
}

pub fn exec(args: CheckArgs) -> anyhow::Result<u8> {
    let loaded = args.scenario.load()?;
    let control = super::control::of(&loaded)?;
    let req = smasim_app::check::CheckRequest {
        max_frequency: args.max_frequency,
    };
    // a refusal of the cycle rate's search names a field: located at its key's file and line
    let report = req
        .run(&loaded.scenario, control.as_ref(), &loaded.warnings)
        .map_err(|e| super::control::at_key(&loaded, e))?;
    if args.json {
        print_json(&report.json()?)?;
        return Ok(0);
    }
    print_human(&report);
    Ok(0)
}

/// The report in human units, its warnings on stderr.
fn print_human(report: &smasim_app::check::CheckReport) {
    let rep = &report.report;
    let cycle_rate = &report.max_frequency;
    if let Some(c) = &report.control {
        eprintln!(
            "note: with [control], the drive figures and warnings below are those of [drive] ({}); the loop's heat is bounded by its limits and cut-off",
            c.drive
        );
    }
    warn_all(&rep.warnings);
    if let Some(cr) = cycle_rate {
        warn_all(&cr.warnings);
    }
    println!("{} ({} actuator): valid", rep.name, rep.kind);
    for (k, v) in derived_lines(rep) {
        println!("  {k:<36} {v}");
    }
    for (k, v) in report
        .control
        .as_ref()
        .map(control_lines)
        .unwrap_or_default()
    {
        println!("  {k:<36} {v}");
    }
    let n_warnings = rep.warnings.len() + cycle_rate.as_ref().map_or(0, |c| c.warnings.len());
    if let Some(cr) = &cycle_rate {
        println!("cycle rate, {}:", cr.rule);
        for (k, v) in cycle_rate_lines(cr) {
            println!("  {k:<36} {v}");
        }
    }
    if n_warnings == 0 {
        println!("  no warnings");
    } else {
        println!("  {n_warnings} warning(s): see stderr");
    }
}

/// The derived quantities in human units: (label, value) lines.
fn derived_lines(r: &smasim::check::CheckReport) -> Vec<(&'static str, String)> {
    let mut rows = geometry_lines(r);
    rows.extend(thermal_lines(r));
    rows.extend(drive_and_load_lines(r));
    rows
}

/// The fibres, lengths and mass.
fn geometry_lines(r: &smasim::check::CheckReport) -> Vec<(&'static str, String)> {
    vec![
        (
            "fibres (segments)",
            format!(
                "{} in {} parallel paths of {}",
                r.fiber_count, r.paths, r.fibers_per_path
            ),
        ),
        (
            "fibre length (one cell, at rest)",
            eng(r.fiber_length_m, "m"),
        ),
        (
            "memorized fibre length",
            eng(r.memorized_fiber_length_m, "m"),
        ),
        ("total fibre length", eng(r.total_fiber_length_m, "m")),
        (
            "sin α / displacement gain",
            format!("{:.4} / {:.4}", r.sin_alpha, r.gain),
        ),
        (
            "length at rest / memorized",
            format!(
                "{} / {}",
                eng(r.length_m, "m"),
                eng(r.memorized_length_m, "m")
            ),
        ),
        ("free stroke", eng(r.free_stroke_m, "m")),
        (
            "fibre strain at rest (prestrain)",
            format!("{:.3} %", r.prestrain * 100.0),
        ),
        ("fibre mass", eng(r.fiber_mass_kg * 1e3, "g")),
    ]
}

/// The resistance and the thermal constants, with the clamped ends' reach and the cross-flow.
fn thermal_lines(r: &smasim::check::CheckReport) -> Vec<(&'static str, String)> {
    let mut rows = vec![
        (
            "resistance cold / hot",
            format!(
                "{} / {}",
                eng(r.resistance_ohm, "Ω"),
                eng(r.resistance_hot_ohm, "Ω")
            ),
        ),
        (
            "thermal C (per fibre)",
            format!("{:.4e} K/(A²·s)", r.thermal_C),
        ),
        (
            "thermal a (90 °C surface)",
            format!("{:.4} 1/s", r.thermal_a),
        ),
        ("time constant", eng(r.time_constant_s, "s")),
    ];
    if let (Some(lc), Some(loss)) = (r.end_length_m, r.end_stroke_loss) {
        rows.push((
            "clamped ends: L_c / stroke lost",
            format!(
                "{} / ≈ {:.1} % (2 L_c/L; L_c = √(k d/4h) at a 90 °C surface)",
                eng(lc, "m"),
                100.0 * loss
            ),
        ));
    }
    if let (Some(v), Some(re)) = (r.flow_speed_m_per_s, r.flow_reynolds) {
        rows.push((
            "cross-flow / Reynolds number",
            format!(
                "{} / {} (at a 90 °C surface)",
                eng(v, "m/s"),
                if re >= 10.0 {
                    format!("{re:.1}")
                } else {
                    format!("{re:.3}")
                }
            ),
        ));
    }
    rows.push((
        "h at 90 °C (with radiation)",
        r.heat_transfer_W_per_m2K
            .map_or("— (thermal_C and thermal_a given)".into(), |h| {
                format!("{h:.1} W/(m²·K)")
            }),
    ));
    rows
}

/// The drive's current and heating, and the stresses and pulls against the load.
fn drive_and_load_lines(r: &smasim::check::CheckReport) -> Vec<(&'static str, String)> {
    vec![
        (
            "drive peak current / C i²/a",
            format!(
                "{} / {:.1} K",
                eng(r.drive_peak_current_A, "A"),
                r.steady_rise_K
            ),
        ),
        (
            "current per fibre / still-air rating",
            format!(
                "{} / {}",
                eng(r.rating_current_per_fiber_A, "A"),
                r.rated_current_per_fiber_A
                    .map_or("— (outside 25–510 µm)".into(), |i| eng(i, "A"))
            ),
        ),
        (
            "temperature rise the drive reaches",
            format!("{:.1} K (before latent heat)", r.drive_rise_K),
        ),
        (
            "stress at rest cold / hot",
            format!(
                "{} / {}",
                eng(r.cold_stress_Pa, "Pa"),
                eng(r.hot_stress_Pa, "Pa")
            ),
        ),
        (
            "hot stress against the load",
            r.hot_loaded_stress_Pa
                .map_or("no equilibrium".into(), |s| eng(s, "Pa")),
        ),
        (
            "pull at rest cold / hot",
            format!("{} / {}", eng(r.cold_force_N, "N"), eng(r.hot_force_N, "N")),
        ),
        (
            "length / fibre strain at t = 0",
            format!(
                "{} / {:.3} % (against the load)",
                eng(r.initial_length_m, "m"),
                r.initial_strain * 100.0
            ),
        ),
    ]
}

/// The `[control]` loop's (label, value) lines.
fn control_lines(c: &smasim_app::check::ControlDescription) -> Vec<(&'static str, String)> {
    let mut lines = vec![
        (
            "control",
            format!(
                "{} on {}{}, {} output at {} Hz ({} ticks)",
                c.law_name,
                c.measure,
                match c.calibration {
                    Some(_) => " (stroke from a calibration)",
                    None => "",
                },
                c.output,
                c.rate_Hz,
                c.ticks
            ),
        ),
        (
            "cut-off / one tick's worst rise",
            format!(
                "{:.1} °C / {:.3} K",
                c.max_temperature_C, c.tick_temperature_rise_K
            ),
        ),
    ];
    if c.antagonistic {
        lines.push((
            "antagonist",
            "heated by a negative command (the sign of the error picks the side)".to_string(),
        ));
    }
    if c.needs_tuning {
        lines.push((
            "gains",
            "kp = ki = kd = 0: run `simulate --tune` to choose them".to_string(),
        ));
    }
    lines
}

/// The cycle-rate answer in human units (Hz, ms, mm, %).
fn cycle_rate_lines(c: &smasim::cycle_rate::CycleRate) -> Vec<(&'static str, String)> {
    let pct = |x: f64| format!("{:.1} %", x / c.full_stroke_m * 100.0);
    let mut lines = reference_lines(c);
    lines.extend([
        (
            "highest frequency",
            format!(
                "{} (period {}: {} on, {} off, duty {:.1} %)",
                hz(c.max_frequency_Hz),
                eng(c.period_s, "s"),
                eng(c.on_time_s, "s"),
                eng(c.off_time_s, "s"),
                c.duty * 100.0
            ),
        ),
        (
            "every cycle there",
            format!(
                "reaches ≥ {} ({}), returns to ≤ {} ({}); peak {:.1} °C",
                eng(c.stroke_at_max_m, "m"),
                pct(c.stroke_at_max_m),
                eng(c.return_at_max_m, "m"),
                pct(c.return_at_max_m),
                c.peak_temperature_at_max_C
            ),
        ),
        (
            "cycles simulated there",
            format!(
                "{}{}",
                c.cycles_at_max,
                if c.periodic_at_max {
                    ", periodic"
                } else {
                    ", not yet periodic"
                }
            ),
        ),
        (
            "fails at",
            format!(
                "{} ({})",
                hz(c.failing_frequency_Hz),
                match c.limited_by {
                    "reach" => "a cycle falls short of 90 % of the stroke",
                    "return" => "a cycle does not return within 10 % of the stroke",
                    _ => "the first cycle has not returned when the next pulse starts",
                }
            ),
        ),
    ]);
    lines.extend(configured_line(c));
    lines.push((
        "search",
        format!(
            "{} simulations, {} simulated, {} steps",
            c.simulations,
            eng(c.simulated_time_s, "s"),
            c.steps
        ),
    ));
    lines
}

/// The configured PWM's frequency against the limit, where the drive is a PWM.
fn configured_line(c: &smasim::cycle_rate::CycleRate) -> Option<(&'static str, String)> {
    let f = c.configured_frequency_Hz?;
    Some((
        "configured PWM",
        if f <= c.max_frequency_Hz {
            format!(
                "{}: within the limit ({:.2}× below it)",
                hz(f),
                c.max_frequency_Hz / f
            )
        } else {
            format!(
                "{} at duty {:.1} %: {:.2}× too fast for every cycle to return",
                hz(f),
                c.on_time_s * f * 100.0,
                f / c.max_frequency_Hz
            )
        },
    ))
}

/// The pulse kept, and what one pulse from rest does: the full stroke and its return.
fn reference_lines(c: &smasim::cycle_rate::CycleRate) -> Vec<(&'static str, String)> {
    let transformed = (c.start_martensite_fraction - c.pulse_martensite_fraction)
        / c.start_martensite_fraction.max(f64::MIN_POSITIVE);
    vec![
        (
            "pulse (kept)",
            format!(
                "{} for {}",
                eng(c.pulse_amplitude, c.pulse_unit),
                eng(c.on_time_s, "s")
            ),
        ),
        (
            "full stroke (one pulse from rest)",
            format!(
                "{} (ξ {:.3} → {:.3}, {:.0} % transformed; peak {:.1} °C)",
                eng(c.full_stroke_m, "m"),
                c.start_martensite_fraction,
                c.pulse_martensite_fraction,
                transformed * 100.0,
                c.reference_peak_temperature_C
            ),
        ),
        (
            "return after one pulse",
            format!(
                "{} ({:.2} time constants of {}): no train is faster than {}",
                eng(c.return_time_s, "s"),
                c.return_time_s / c.time_constant_s,
                eng(c.time_constant_s, "s"),
                hz(c.single_cycle_frequency_Hz)
            ),
        ),
    ]
}

/// A frequency in Hz with four significant digits.
fn hz(f: f64) -> String {
    if !(f.is_finite() && f > 0.0) {
        return "—".into();
    }
    let digits = (3 - f.log10().floor() as i32).max(0) as usize;
    format!("{f:.digits$} Hz")
}
