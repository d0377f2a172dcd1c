//! Issue 10: closed-loop control over the stepping simulation. Reference values are closed forms or
//! hand calculations: the proportional temperature loop's steady state, the cut-off's one-tick rise,
//! the relay's band, the saturation ceiling; the pair and the self-sensing loop are held to bounds
//! argued in each test.
use smasim::config::Config;
use smasim::control::{
    run, tick_temperature_rise, Calibration, ControlSpec, Law, Measure, Noise, Output, Pid, Profile,
};
use smasim::scenario::Scenario;

const C0: f64 = 273.15;

fn scenario(text: &str, sets: &[&str]) -> Scenario {
    let mut cfg = Config::from_str("control.toml", text, None).expect("parses");
    for s in sets {
        cfg.set(s).expect("valid --set");
    }
    cfg.build().expect("builds").scenario
}

/// A 250 µm × 100 mm wire with the paper's lumped thermal constants and no latent heat: its
/// temperature obeys dT/dt = C i² − a (T − T∞) exactly, whatever the phase does.
const LUMPED: &str = r#"
[material]
preset = "flexinol-lt"
latent_heat = "0 kJ/kg"
[actuator]
kind = "wire"
diameter = "250 um"
length = "100 mm"
count = 1
prestrain = "3 %"
[environment]
ambient = "20 degC"
thermal_C = "3000 K/A^2/s"
thermal_a = "1.14 1/s"
[load]
kind = "blocked"
[drive]
kind = "off"
[simulation]
duration = "3 s"
output_interval = "10 ms"
"#;
const C: f64 = 3000.0;
const A: f64 = 1.14;

fn temperature_spec(law: Law, setpoint: Profile, max_current: f64) -> ControlSpec {
    let mut spec = ControlSpec::new(law, Measure::Temperature, setpoint, 1000.0, Output::Current);
    spec.max_current = max_current;
    spec
}

fn p_law(kp: f64) -> Law {
    Law::Pid(Pid {
        kp,
        ki: 0.0,
        kd: 0.0,
        anti_windup: true,
    })
}

#[test]
fn a_proportional_temperature_loop_settles_at_its_analytic_steady_state_error() {
    // i = kp e with e = T_set − T: at rest C kp² e² = a (ΔT − e), ΔT = T_set − T∞, so
    // e = (−a + √(a² + 4 C kp² a ΔT)) / (2 C kp²). kp = 0.05 A/K, ΔT = 40 K:
    // 7.5 e² + 1.14 e − 45.6 = 0, e = 2.3909 K (i = 0.1195 A). The sampled loop has the same fixed
    // point (a constant current over every tick); linearised, its pole is a + 2 C kp² e = 37 1/s,
    // 0.037 per 1 ms tick, so it settles within 3 s to far below the integrator's tolerance.
    let (kp, dt_set) = (0.05, 40.0);
    let q = C * kp * kp;
    let e_hand = (-A + (A * A + 4.0 * q * A * dt_set).sqrt()) / (2.0 * q);
    assert!((e_hand - 2.3909).abs() < 1e-4, "hand value {e_hand}");
    let sc = scenario(LUMPED, &[]);
    let setpoint = Profile::Step {
        initial: 20.0 + C0,
        value: 60.0 + C0,
        at: 0.0,
    };
    let out = run(&sc, &temperature_spec(p_law(kp), setpoint, 1.0)).expect("runs");
    let last = out.records.last().unwrap();
    let e = last.setpoint - last.measured;
    assert!(
        (e - e_hand).abs() < 1e-4,
        "steady-state error {e} K, closed form {e_hand} K"
    );
    assert!((out.summary.steady_state_error - e_hand).abs() < 1e-4);
    assert!((last.command - kp * e_hand).abs() < 1e-5);
}

#[test]
fn the_controller_ticks_exactly_at_k_over_rate() {
    // 300 Hz is not a binary fraction: ticks are k/300 s, never an accumulated sum
    let sc = scenario(
        LUMPED,
        &[
            "simulation.duration=0.5 s",
            "simulation.output_interval=7 ms",
        ],
    );
    let mut spec = temperature_spec(
        p_law(0.05),
        Profile::Sine {
            offset: 50.0 + C0,
            amplitude: 5.0,
            frequency: 2.0,
            phase: 0.0,
        },
        1.0,
    );
    spec.rate = 300.0;
    let out = run(&sc, &spec).expect("runs");
    assert_eq!(out.records.len(), 150, "ticks at 0, 1/300, …, 149/300 s");
    for (k, r) in out.records.iter().enumerate() {
        assert!(
            (r.time - k as f64 / 300.0).abs() < 1e-12,
            "tick {k} at {} s",
            r.time
        );
    }
    // the command holds between ticks: a trace row at 0.105 s (rows every 7 ms) lies in tick 31's
    // interval [31/300, 32/300); a row exactly at a tick shows the current up to it (the left limit)
    let cols = out.columns();
    let row = |t: f64| {
        out.outcome
            .samples
            .iter()
            .position(|s| (s.time - t).abs() < 1e-12)
            .expect("a row")
    };
    let inside = row(0.105);
    assert_eq!(cols[inside][2], out.records[31].command);
    assert!((out.outcome.samples[inside].current - out.records[31].command).abs() < 1e-12);
    let at_tick = row(0.07); // 21/300 s
    assert_eq!(cols[at_tick][2], out.records[20].command);
    assert!((out.outcome.samples[at_tick].current - out.records[20].command).abs() < 1e-12);
}

#[test]
fn the_cut_off_bounds_the_temperature_to_one_ticks_rise() {
    // a set-point far above the cut-off: the loop pushes full current until the cut-off, so the
    // fibre rides on max_temperature; while heated dT/dt ≤ C i² (no latent heat, cooling ≥ 0), so
    // T ≤ T_max + C i_max² / rate = 80 °C + 3000 · 1 / 1000 = 83 °C
    let sc = scenario(LUMPED, &[]);
    let mut spec = temperature_spec(
        p_law(1.0),
        Profile::Step {
            initial: 200.0 + C0,
            value: 200.0 + C0,
            at: 0.0,
        },
        1.0,
    );
    spec.max_temperature = 80.0 + C0;
    let rise = tick_temperature_rise(&sc, &spec);
    assert!((rise - 3.0).abs() < 1e-12, "C i²/rate = {rise} K");
    let out = run(&sc, &spec).expect("runs");
    let peak = out.summary.peak_temperature_C;
    assert!(peak > 80.0, "reaches the cut-off: {peak} °C");
    assert!(peak <= 83.0, "peak {peak} °C above 80 °C + 3 K");
    // and no tick at or above the cut-off heats
    for r in &out.records {
        if r.truth >= spec.max_temperature {
            assert_eq!(r.command, 0.0, "heat at {} K, t = {} s", r.truth, r.time);
        }
    }
}

#[test]
fn anti_windup_stops_the_overshoot_after_a_long_saturation() {
    // 0.15 A can hold at most ΔT∞ = C i²/a = 59.2 K; a 50 K step saturates the loop for ≈ 1.6 s
    // (t = −τ ln(1 − 50/59.2), τ = 1/a). PI: kp = 0.05 A/K, ki = 0.5 A/(K s). Without anti-windup
    // the integral grows by ki ∫e dt ≈ 0.5 · 40 K s = 20 A ≫ the 0.14 A the set-point needs, so
    // the current stays saturated long past the set-point and the wire heats towards 59.2 K: the
    // overshoot is then near its ceiling (59.2 − 50)/50 = 18 %. With conditional integration the
    // integral stays 0 while saturated, and the loop leaves saturation as a P loop at e = 3 K, below
    // the set-point: it must not overshoot by more than 1 %.
    let sc = scenario(LUMPED, &["simulation.duration=8 s"]);
    let ceiling = C * 0.15 * 0.15 / A;
    let step = Profile::Step {
        initial: 20.0 + C0,
        value: 70.0 + C0,
        at: 0.0,
    };
    let pi = |anti_windup| {
        Law::Pid(Pid {
            kp: 0.05,
            ki: 0.5,
            kd: 0.0,
            anti_windup,
        })
    };
    let with = run(&sc, &temperature_spec(pi(true), step.clone(), 0.15)).expect("runs");
    let without = run(&sc, &temperature_spec(pi(false), step, 0.15)).expect("runs");
    let (o1, o2) = (with.summary.overshoot, without.summary.overshoot);
    println!(
        "overshoot with anti-windup {o1:.4}, without {o2:.4}; ceiling {:.4}",
        (ceiling - 50.0) / 50.0
    );
    assert!(o1 < 0.01, "with anti-windup: {o1}");
    assert!(o2 > 0.10, "without: {o2}");
    assert!(
        o2 <= (ceiling - 50.0) / 50.0 + 1e-6,
        "the plant's ceiling bounds it: {o2}"
    );
    assert!(
        with.summary.settling_time_s.expect("settles")
            < without.summary.settling_time_s.unwrap_or(f64::INFINITY)
    );
}

#[test]
fn on_off_holds_the_temperature_in_the_band_widened_by_one_tick() {
    // relay at 0.3 A with a 2 K band around 60 °C: after entering the band, T stays in
    // [59 − δ₋, 61 + δ₊] with δ₊ = C i² Δt = 0.27 K (heating, no loss counted) and
    // δ₋ = a (T − T∞) Δt ≤ 1.14 · 41.3 · 1e-3 = 0.047 K (cooling, no heat)
    let sc = scenario(LUMPED, &["simulation.duration=5 s"]);
    let spec = temperature_spec(
        Law::OnOff { hysteresis: 2.0 },
        Profile::Step {
            initial: 60.0 + C0,
            value: 60.0 + C0,
            at: 0.0,
        },
        0.3,
    );
    let out = run(&sc, &spec).expect("runs");
    let (up, down) = (C * 0.09 * 1e-3, A * 41.3 * 1e-3);
    let (lo, hi) = (59.0 + C0 - down, 61.0 + C0 + up);
    let start = out
        .outcome
        .samples
        .iter()
        .position(|s| s.temperature > 59.0 + C0)
        .expect("reaches the band");
    let mut switches = 0;
    for s in &out.outcome.samples[start..] {
        assert!(
            s.temperature >= lo && s.temperature <= hi,
            "T = {} °C at {} s outside [{}, {}]",
            s.temperature - C0,
            s.time,
            lo - C0,
            hi - C0
        );
    }
    for w in out.records.windows(2) {
        switches += (w[0].command != w[1].command) as usize;
    }
    assert!(switches > 10, "the relay cycles: {switches} switches");
    assert!(out.summary.peak_temperature_C <= hi - C0 + 1e-9);
}
