//! The integrator under the drives people use. PWM edges against the closed-form energy,
//! long holds switched off, runaway heating stopped by the temperature limit, summaries that do not
//! depend on the output interval, and the work budget.
mod common;

use common::{constant_r_ohm, json, scenario_from, smasim, CONSTANT_R_WIRE};
use smasim::scenario::Scenario;
use smasim::sim::simulate;
use std::f64::consts::PI;

fn scenario(text: &str, sets: &[String]) -> Scenario {
    scenario_from(text, sets)
}

const CONSTANT_R: &str = CONSTANT_R_WIRE;

#[test]
fn pwm_energy_is_duty_i2_r_t_at_every_frequency() {
    let r = constant_r_ohm();
    // E = duty · I² R t = 0.5 · 0.04 A² · R · 10 s
    let expected = 0.5 * 0.2 * 0.2 * r * 10.0;
    for period in ["100 ms", "10 ms", "1 ms", "0.1 ms"] {
        let sc = scenario(CONSTANT_R, &[format!("drive.period={period}")]);
        let out = simulate(&sc).expect("runs");
        for s in &out.samples {
            assert!(
                (s.resistance - r).abs() < 1e-9 * r,
                "R = {} Ω at t = {}, hand {r}",
                s.resistance,
                s.time
            );
        }
        let e = out.summary.energy_J;
        assert!(
            (e - expected).abs() < 1e-9 * expected,
            "{period}: E = {e} J, closed form {expected} J ({:+.3e})",
            e / expected - 1.0
        );
        // the check recomputed from the written current and voltage agrees with the closed form too
        let q = out.summary.electrical_energy_J;
        assert!(
            (q - expected).abs() < 1e-9 * expected,
            "{period}: Simpson E = {q} J, closed form {expected} J"
        );
        assert!(out.summary.electrical_energy_error < 1e-9);
    }
}

#[test]
fn fast_pwm_heats_like_its_mean_power() {
    // at 10 kHz the ripple of a 250 µm wire (τ ≈ 1 s) is ≈ P_peak · duty · period / (m c_p) ≈ 2 mK,
    // so the temperature is that of a constant current with the same mean power, I √duty
    let pwm = simulate(&scenario(CONSTANT_R, &["drive.period=0.1 ms".into()])).expect("runs");
    let constant_text = CONSTANT_R.replace(
        "kind = \"pwm\"\ncurrent = \"0.2 A\"\nperiod = \"1 ms\"\nduty = \"50 %\"",
        &format!(
            "kind = \"constant\"\ncurrent = \"{} A\"",
            0.2 * 0.5f64.sqrt()
        ),
    );
    let constant = simulate(&scenario(&constant_text, &[])).expect("runs");
    let (tp, tc) = (
        pwm.samples.last().unwrap().temperature,
        constant.samples.last().unwrap().temperature,
    );
    assert!(tc - 293.15 > 5.0, "the wire heats ({tc} K)");
    assert!(
        (tp - tc).abs() < 0.01,
        "10 kHz PWM ends at {tp} K, the constant-RMS current at {tc} K"
    );
}

#[test]
fn table_drive_with_knots_on_the_output_grid() {
    // a ramp 0 → 0.3 A over 1 s, held 1 s, down to 0 over 0.5 s; the knots fall on the 0.5 s grid
    let text = CONSTANT_R.replace(
        "kind = \"pwm\"\ncurrent = \"0.2 A\"\nperiod = \"1 ms\"\nduty = \"50 %\"",
        "kind = \"table\"\npoints = [[0, 0], [1, 0.3], [2, 0.3], [2.5, 0], [3, 0]]",
    );
    let text = text.replace("output_interval = \"10 ms\"", "output_interval = \"0.5 s\"");
    let out = simulate(&scenario(&text, &[])).expect("runs");
    let r = constant_r_ohm();
    // ∫ i² dt over a linear piece = Δt (i0² + i0 i1 + i1²)/3
    let piece = |dt: f64, i0: f64, i1: f64| dt * (i0 * i0 + i0 * i1 + i1 * i1) / 3.0;
    let expected = r * (piece(1.0, 0.0, 0.3) + piece(1.0, 0.3, 0.3) + piece(0.5, 0.3, 0.0));
    let e = out.summary.energy_J;
    assert!(
        (e - expected).abs() < 1e-9 * expected,
        "E = {e} J, closed form {expected} J"
    );
    for (t, i) in [(0.5, 0.15), (1.0, 0.3), (1.5, 0.3), (2.0, 0.3), (2.5, 0.0)] {
        let s = out
            .samples
            .iter()
            .find(|s| (s.time - t).abs() < 1e-12)
            .expect("row on the grid");
        assert!(
            (s.current - i).abs() < 1e-12,
            "current {} A at {t} s, table {i} A",
            s.current
        );
        assert!((s.voltage - i * r).abs() < 1e-9, "voltage at {t} s");
    }
}

/// Flexinol LT wire under its 172 MPa dead weight, a current held for `hold` seconds, then off.
fn hold_then_off(diameter_um: f64, current: f64, hold: f64, extra: &[&str]) -> Scenario {
    let d = diameter_um * 1e-6;
    let weight = 172e6 * PI * d * d / 4.0;
    let load = if extra.contains(&"spring") {
        format!("kind = \"spring\"\nstiffness = \"200 N/m\"\npreload = \"{weight} N\"")
    } else {
        format!("kind = \"force\"\nforce = \"{weight} N\"")
    };
    // "pwm": on for `hold`, off for `hold`, three times
    let drive = if extra.contains(&"pwm") {
        format!("kind = \"pwm\"\ncurrent = \"{current} A\"\nperiod = \"{} s\"\nduty = \"50 %\"\ncount = 3", 2.0 * hold)
    } else {
        format!("kind = \"pulse\"\ncurrent = \"{current} A\"\nwidth = \"{hold} s\"")
    };
    let duration = if extra.contains(&"pwm") {
        6.0 * hold + 20.0
    } else {
        hold + 20.0
    };
    let text = format!(
        r#"
[material]
preset = "flexinol-datasheet"
[actuator]
kind = "wire"
diameter = "{diameter_um} um"
length = "100 mm"
count = 1
prestrain = "0 %"
[load]
{load}
[drive]
{drive}
[simulation]
duration = "{duration} s"
output_interval = "100 ms"
"#
    );
    let sets: Vec<String> = extra
        .iter()
        .filter(|s| **s != "spring" && **s != "pwm")
        .map(|s| s.to_string())
        .collect();
    scenario(&text, &sets)
}

#[test]
fn long_holds_switch_off_cleanly_for_every_hold_duration() {
    // before: about a third of these stopped at switch-off with "non-finite state"
    for (d, i) in [(250.0, 0.508), (100.0, 0.3), (100.0, 0.5)] {
        for k in 0..=80 {
            let hold = 90.0 + 0.5 * k as f64;
            let sc = hold_then_off(d, i, hold, &[]);
            let out = simulate(&sc).unwrap_or_else(|e| panic!("{d} µm, {i} A, {hold} s: {e}"));
            let last = out.samples.last().unwrap();
            assert!(
                last.martensite_fraction > 0.5 && last.temperature < 330.0,
                "{d} µm, {hold} s: cooled back ({} K, ξ = {})",
                last.temperature,
                last.martensite_fraction
            );
        }
    }
}

#[test]
fn long_holds_switch_off_with_other_laws_and_drives() {
    let variants: &[&[&str]] = &[
        &["simulation.sublayers=series"],
        &["simulation.kinetics=tanaka"],
        &["spring"],
        &["pwm"],
    ];
    for extra in variants {
        for k in 0..=8 {
            let hold = 90.0 + 5.0 * k as f64;
            let sc = hold_then_off(250.0, 0.508, hold, extra);
            simulate(&sc).unwrap_or_else(|e| panic!("{extra:?}, {hold} s: {e}"));
        }
    }
}

#[test]
fn summary_does_not_depend_on_the_output_interval() {
    // a 150 µm wire, one 0.4 A pulse of 1.5 s: a peak read from the trace would be 80.7 °C at a 1 ms interval and 34.3 °C at 4 s
    let text = r#"
[material]
preset = "flexinol-datasheet"
[actuator]
kind = "wire"
diameter = "150 um"
length = "100 mm"
count = 1
prestrain = "3 %"
[load]
kind = "force"
force = "2 N"
[drive]
kind = "pulse"
current = "0.4 A"
width = "1.5 s"
start = "0.3 s"
[simulation]
duration = "8 s"
output_interval = "1 ms"
"#;
    let fine = simulate(&scenario(text, &[])).expect("runs").summary;
    let coarse = simulate(&scenario(text, &["simulation.output_interval=4 s".into()]))
        .expect("runs")
        .summary;
    let close = |a: f64, b: f64, tol: f64, what: &str| {
        assert!((a - b).abs() <= tol, "{what}: {a} at 1 ms, {b} at 4 s");
    };
    assert!(fine.peak_temperature_C > 60.0);
    close(
        fine.peak_temperature_C,
        coarse.peak_temperature_C,
        1e-6,
        "peak T (°C)",
    );
    close(
        fine.max_stroke_m,
        coarse.max_stroke_m,
        1e-9,
        "max stroke (m)",
    );
    close(
        fine.peak_force_N,
        coarse.peak_force_N,
        1e-9,
        "peak force (N)",
    );
    close(
        fine.min_martensite_fraction,
        coarse.min_martensite_fraction,
        1e-6,
        "least ξ",
    );
    let (rf, rc) = (fine.rise_time_s.unwrap(), coarse.rise_time_s.unwrap());
    close(rf, rc, 1e-5 * rf, "rise time (s)");
    let (ff, fc) = (fine.fall_time_s.unwrap(), coarse.fall_time_s.unwrap());
    close(ff, fc, 1e-5 * ff, "fall time (s)");
}

#[test]
fn runaway_heating_stops_at_the_temperature_limit() {
    // the prototype wired as one path of 84 fibres in series: its 50 ms pulse in every fibre
    for current in ["6 A", "1000 A"] {
        let out = smasim(&[
            "simulate",
            "--example",
            "prototype",
            "--set",
            "electrical.paths=1",
            "--set",
            &format!("drive.current={current}"),
            "--out",
            &std::env::temp_dir()
                .join(format!("smasim-runaway-{}", std::process::id()))
                .to_string_lossy(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{current}: {err}");
        for part in [
            "simulation.max_temperature",
            "500 °C",
            "per fibre",
            "1 parallel path of 84 fibres",
            "t = ",
        ] {
            assert!(err.contains(part), "{current}: `{part}` in {err}");
        }
    }
    // a lower limit is honoured, and a limit below the ambient is refused
    let out = smasim(&[
        "simulate",
        "--example",
        "fig2-fibre",
        "--set",
        "simulation.max_temperature=60 degC",
        "--json",
        "--out",
        &std::env::temp_dir()
            .join(format!("smasim-limit-{}", std::process::id()))
            .to_string_lossy(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let out = smasim(&[
        "check",
        "--example",
        "fig2-fibre",
        "--set",
        "simulation.max_temperature=10 degC",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("simulation.max_temperature"));
}

#[test]
fn work_budget_stops_a_run_with_its_reason() {
    let out = smasim(&[
        "simulate",
        "--example",
        "flexinol-weight",
        "--set",
        "simulation.max_steps=50",
        "--json",
        "--out",
        &std::env::temp_dir()
            .join(format!("smasim-budget-{}", std::process::id()))
            .to_string_lossy(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("simulation.max_steps") && err.contains("50"),
        "{err}"
    );
    // the default budget does not get in the way of the examples
    let ok = smasim(&[
        "simulate",
        "--example",
        "flexinol-weight",
        "--json",
        "--out",
        &std::env::temp_dir()
            .join(format!("smasim-budget-ok-{}", std::process::id()))
            .to_string_lossy(),
    ]);
    assert_eq!(ok.status.code(), Some(0));
    let s = json(&ok);
    assert!(s["steps"].as_u64().unwrap() + s["rejected_steps"].as_u64().unwrap() > 50);
}

#[test]
fn a_resting_wire_takes_long_steps() {
    // 1e6 s with nothing happening after the first pulse: the step grows once nothing changes
    let text = CONSTANT_R.replace(
        "kind = \"pwm\"\ncurrent = \"0.2 A\"\nperiod = \"1 ms\"\nduty = \"50 %\"",
        "kind = \"pulse\"\ncurrent = \"0.2 A\"\nwidth = \"1 s\"",
    );
    let sc = scenario(
        &text,
        &[
            "simulation.duration=1e6 s".into(),
            "simulation.output_interval=100 s".into(),
        ],
    );
    let out = simulate(&sc).expect("runs");
    assert!(
        out.stats.steps < 2_000,
        "{} steps for a wire at rest",
        out.stats.steps
    );
}

/// The prototype's example, with its own drive or with the drive replaced.
/// (tight tolerances, so that two runs with different steps agree to 1e-6)
fn prototype_scenario() -> Scenario {
    let mut sc = smasim::reproduce::example_config("prototype")
        .expect("embedded")
        .build()
        .expect("builds")
        .scenario;
    sc.simulation.rtol = 1e-10;
    sc.simulation.atol_temperature = 1e-8;
    sc
}

fn assert_traces_agree(a: &smasim::sim::Outcome, b: &smasim::sim::Outcome, tol: f64) {
    assert_eq!(a.samples.len(), b.samples.len());
    let stroke_scale = a.summary.max_stroke_m.max(1e-6);
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert!((x.time - y.time).abs() < 1e-12);
        assert!(
            (x.temperature - y.temperature).abs() < tol * 100.0,
            "T at {}: {} vs {}",
            x.time,
            x.temperature,
            y.temperature
        );
        assert!(
            (x.stroke - y.stroke).abs() < tol * stroke_scale,
            "stroke at {}: {} vs {}",
            x.time,
            x.stroke,
            y.stroke
        );
        assert!(
            (x.current - y.current).abs() < 1e-12,
            "current at {}",
            x.time
        );
    }
    let (sa, sb) = (&a.summary, &b.summary);
    assert!((sa.energy_J - sb.energy_J).abs() < tol * sa.energy_J);
    assert!((sa.peak_temperature_C - sb.peak_temperature_C).abs() < tol * 100.0);
}

#[test]
fn stepping_in_chunks_is_the_same_run() {
    let sc = prototype_scenario();
    let whole = simulate(&sc).expect("runs");
    let mut run = smasim::sim::Simulation::new(&sc).expect("starts");
    let mut t = 0.0;
    while t < sc.simulation.duration {
        t = run.advance_to(t + 0.0137).expect("advances");
    }
    assert_eq!(run.time(), sc.simulation.duration);
    let stepped = run.finish().expect("finishes");
    assert_traces_agree(&whole, &stepped, 1e-6);
}

#[test]
fn input_changed_at_ticks_is_the_prescribed_pulse() {
    // the prototype's 6 A, 50 ms pulse from 0, as a controller would apply it: off, then on at 0,
    // off at its 50 ms tick
    let sc = prototype_scenario();
    let smasim::model::drive::Drive::Pulse {
        current,
        width,
        start,
    } = sc.drive
    else {
        panic!("the prototype has a pulse drive")
    };
    assert_eq!(start, 0.0);
    let whole = simulate(&sc).expect("runs");
    let mut off = sc.clone();
    off.drive = smasim::model::drive::Drive::Off;
    let mut run = smasim::sim::Simulation::new(&off).expect("starts");
    run.set_current(0, current).expect("unit 0");
    let mut tick = 0.0;
    while tick < width - 1e-12 {
        tick = run.advance_to(tick + 1e-3).expect("advances");
        assert!(run.sample().expect("sample").temperature > 293.0);
    }
    assert!((tick - width).abs() < 1e-12, "ticks land on 50 ms");
    run.set_current(0, 0.0).expect("unit 0");
    run.advance_to(f64::INFINITY).expect("to the end");
    let stepped = run.finish().expect("finishes");
    assert_traces_agree(&whole, &stepped, 1e-6);
    // a unit that is not there, and a current that is not a number, are refused
    let mut run = smasim::sim::Simulation::new(&off).expect("starts");
    assert!(run.set_current(2, 1.0).is_err());
    assert!(run.set_current(0, f64::NAN).is_err());
    // beyond a configuration's drive.current bound (1e4 A): 1e300 A gave an infinite power
    assert!(matches!(
        run.set_current(0, 1e300),
        Err(smasim::Error::Input(_))
    ));
    assert!(run.set_current(0, -1e4).is_ok());
    // the run does not go back
    run.set_current(0, 0.0).unwrap();
    run.advance_to(0.01).unwrap();
    assert!(matches!(
        run.advance_to(0.005),
        Err(smasim::Error::Input(_))
    ));
    assert_eq!(run.time(), 0.01);
}

#[test]
fn a_run_whose_step_failed_neither_goes_on_nor_summarises() {
    // after the temperature limit stopped it, finish() still returned a summary
    let mut off = prototype_scenario();
    off.drive = smasim::model::drive::Drive::Off;
    let mut run = smasim::sim::Simulation::new(&off).expect("starts");
    run.set_current(0, 1e4).unwrap(); // 1430 A a fibre
    assert!(matches!(
        run.advance_to(1.0),
        Err(smasim::Error::Stopped { .. })
    ));
    assert!(matches!(run.advance_to(1.0), Err(smasim::Error::Run(_))));
    let e = run.finish().unwrap_err().to_string();
    assert!(e.contains("failed earlier"), "{e}");
}

#[test]
fn a_temperature_controller_closes_the_loop_on_the_stepping_api() {
    // on/off control of a 250 µm wire's temperature at a 1 kHz tick, between 60 and 62 °C: the
    // temperature stays within the band widened by the rise over one tick (≈ C i² Δt, < 0.5 K here)
    let text = CONSTANT_R.replace(
        "kind = \"pwm\"\ncurrent = \"0.2 A\"\nperiod = \"1 ms\"\nduty = \"50 %\"",
        "kind = \"off\"",
    );
    let sc = scenario(&text, &["simulation.duration=20 s".into()]);
    let mut run = smasim::sim::Simulation::new(&sc).expect("starts");
    let (lo, hi) = (273.15 + 60.0, 273.15 + 62.0);
    let mut on = false;
    let mut tick = 0.0;
    let mut reached = false;
    while tick < sc.simulation.duration {
        let temp = run.sample().expect("sample").temperature;
        if temp > hi {
            on = false;
        } else if temp < lo {
            on = true;
        }
        run.set_current(0, if on { 1.0 } else { 0.0 }).expect("set");
        tick = run.advance_to(tick + 1e-3).expect("advances");
        let now = run.sample().expect("sample").temperature;
        reached |= now > lo;
        if reached {
            assert!(
                now > lo - 0.5 && now < hi + 0.5,
                "T = {} °C at {tick} s",
                now - 273.15
            );
        }
    }
    assert!(reached, "the wire reaches the band");
}

#[test]
fn a_scenario_built_in_code_is_validated_before_it_runs() {
    // A_f below A_s, set in code past the configuration layer: the run refuses it, naming the field
    let mut sc = prototype_scenario();
    sc.material.austenite_finish = sc.material.austenite_start - 1.0;
    let err = simulate(&sc).expect_err("refused");
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("austenite"), "{err}");
}

#[test]
fn the_energy_balance_leaves_out_a_bath_and_resolves_tiny_energies() {
    let proto = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/good/prototype.toml"
    ))
    .unwrap();
    // the main actuator in a bath from 20 to 80 °C (its heat is the bath's, not E_in), the
    // antagonist heated by 1 A: E_in is the antagonist's stored and lost heat alone. Counting the
    // bath's 60 K gave an "error" of order one.
    let start = proto.find("[drive]").unwrap();
    let end = proto[start..]
        .find("\n[")
        .map_or(proto.len(), |i| start + i);
    let text = format!(
        "{}[drive]\nkind = \"temperature\"\npoints = [[0, \"20 degC\"], [\"0.2 s\", \"80 degC\"]]\n{}\n[antagonist_drive]\nkind = \"constant\"\ncurrent = \"1 A\"\n",
        &proto[..start],
        &proto[end..]
    );
    let out = simulate(&scenario(&text, &[])).expect("runs");
    assert!(out.summary.energy_J > 0.01);
    assert!(
        out.summary.energy_balance_error < 1e-6,
        "{}",
        out.summary.energy_balance_error
    );
    // a current too small to move the temperature by a resolvable amount (1 pA: ΔT ~ 1e-20 K):
    // the balance is measured against the heat the temperature tolerance resolves, not E_in
    let out = simulate(&scenario(&proto, &["drive.current=1e-12 A".to_string()])).expect("runs");
    assert!(
        out.summary.energy_balance_error < 1e-6,
        "{}",
        out.summary.energy_balance_error
    );
}

/// The shipped preset's law on the prototype's pulse (flexinol-lt, transformation strain, antagonist)
/// at the default tolerances (rtol 1e-6, atol 1e-4 K) against the same run at rtol 1e-10 and
/// atol 1e-8 K: every row agrees to 0.05 K in temperature, 1e-3 in ξ and 1 µm in stroke (a 2.5 mm stroke; late in the cooling both wires are nearly slack, at
/// ~0.02 MPa, where the length hangs on ε_t through a vanishing stiffness).
#[test]
fn the_transformation_law_agrees_with_a_tight_tolerance_run() {
    let run = |sets: &[&str]| {
        let mut cfg = smasim::reproduce::example_config("prototype").unwrap();
        cfg.set("material.preset=flexinol-lt").unwrap();
        cfg.set("simulation.sublayers=transformation").unwrap();
        for s in sets {
            cfg.set(s).unwrap();
        }
        simulate(&cfg.build().unwrap().scenario).unwrap()
    };
    let default = run(&[]);
    let tight = run(&[
        "simulation.rtol=1e-10",
        "simulation.atol_temperature=1e-8 K",
    ]);
    assert_eq!(default.samples.len(), tight.samples.len());
    assert!(tight.stats.steps > 2 * default.stats.steps);
    let (mut worst_t, mut worst_xi, mut worst_stroke) = (0.0f64, 0.0f64, 0.0f64);
    for (a, b) in default.samples.iter().zip(&tight.samples) {
        assert_eq!(a.time, b.time);
        worst_t = worst_t.max((a.temperature - b.temperature).abs());
        worst_xi = worst_xi.max((a.martensite_fraction - b.martensite_fraction).abs());
        worst_stroke = worst_stroke.max((a.stroke - b.stroke).abs());
    }
    // the global error of the default run in what a user reads: 0.05 K of a 100 K rise, 0.1 % of the
    // transformation, 1 µm of a 2.5 mm stroke
    assert!(
        worst_t < 0.05 && worst_xi < 1e-3 && worst_stroke < 1e-6,
        "worst deviation: T {worst_t:.3e} K, ξ {worst_xi:.3e}, stroke {worst_stroke:.3e} m"
    );
}
