//! Cost of closed-loop control: 10 s of the variable-structure law at a 1 kHz tick on the
//! prototype's antagonistic pair (a 0.3/1.0 mm square set-point, 4 s period, Φ = 20 µm, 6 A either
//! side), against the open-loop run of the same 10 s scenario (its 6 A, 50 ms pulse and cooling).
//! Every tick is an integrator breakpoint, so the difference is the price of 10 000 restarts.
//! The third case goes through the configuration: examples/prototype-vsc.toml (the 0.5 Hz sine)
//! stretched to 10 s, parsed, built and resolved to its spec each iteration, then run.
//! The last group is `simulate --tune` on examples/wire-pwm-pid.toml: the PID gains chosen by the
//! `fit` optimiser from three starts, each evaluation a closed-loop run of the example on the
//! power-averaged PWM plant, then one run on the PWM plant at the chosen gains (the CLI's call),
//! beside one run of the example on either plant.

use criterion::{criterion_group, criterion_main, Criterion};
use smasim::control::{run, run_on, ControlSpec, Law, Measure, Output, Plant, Profile};
use smasim::reproduce::example_config;
use std::hint::black_box;
use std::time::Instant;

fn closed_loop(c: &mut Criterion) {
    let mut cfg = example_config("prototype").expect("embedded");
    cfg.set("simulation.duration=10 s").expect("valid");
    let sc = cfg.build().expect("builds").scenario;
    let mut spec = ControlSpec::new(
        Law::Vsc {
            lambda: 0.0,
            boundary_layer: 20e-6,
        },
        Measure::Stroke,
        Profile::Square {
            low: 0.3e-3,
            high: 1.0e-3,
            period: 4.0,
            duty: 0.5,
        },
        1000.0,
        Output::Current,
    );
    spec.max_current = 6.0;
    spec.max_temperature = 393.15;
    spec.antagonistic = true;
    let t = Instant::now();
    let out = run(&sc, &spec).expect("runs");
    let closed_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let open = smasim::sim::simulate(&sc).expect("simulates");
    let open_s = t.elapsed().as_secs_f64();
    eprintln!(
        "closed loop: {} ticks, {} steps ({} rejected), {:.3} s wall ({:.1} ms per simulated s); open loop: {} steps, {:.3} s wall ({:.1} ms per simulated s)",
        out.records.len(),
        out.outcome.stats.steps,
        out.outcome.stats.rejected,
        closed_s,
        closed_s * 100.0,
        open.stats.steps,
        open_s,
        open_s * 100.0,
    );
    let mut g = c.benchmark_group("control");
    g.sample_size(10);
    g.bench_function("prototype pair, vsc at 1 kHz, 10 s", |b| {
        b.iter(|| run(black_box(&sc), black_box(&spec)).expect("runs"))
    });
    g.bench_function("prototype pair, open loop (6 A 50 ms pulse), 10 s", |b| {
        b.iter(|| smasim::sim::simulate(black_box(&sc)).expect("simulates"))
    });
    let text = include_str!("../examples/prototype-vsc.toml");
    let from_config = || {
        let mut cfg =
            smasim::config::Config::from_str("prototype-vsc.toml", text, None).expect("parses");
        cfg.set("simulation.duration=10 s").expect("valid");
        let built = cfg.build().expect("builds");
        let ctl = built.control.expect("a [control] table");
        let spec = ctl.resolve(&built.scenario).expect("resolves");
        run(&built.scenario, &spec).expect("runs")
    };
    let t = Instant::now();
    let out = from_config();
    let cfg_s = t.elapsed().as_secs_f64();
    eprintln!(
        "from the configuration (sine): {} ticks, {} steps, {:.3} s wall ({:.1} ms per simulated s)",
        out.records.len(),
        out.outcome.stats.steps,
        cfg_s,
        cfg_s * 100.0
    );
    g.bench_function("prototype-vsc.toml (config, 0.5 Hz sine), 10 s", |b| {
        b.iter(|| black_box(from_config()))
    });
    g.finish();
}

fn tune(c: &mut Criterion) {
    let built = example_config("wire-pwm-pid")
        .expect("embedded")
        .build()
        .expect("builds");
    let ctl = built.control.expect("a [control] table");
    let spec = ctl.resolve(&built.scenario).expect("resolves");
    let t = Instant::now();
    let tuned = smasim::control::tune(&built.scenario, &spec, 3).expect("tunes");
    eprintln!(
        "--tune on wire-pwm-pid: {} closed-loop runs on the {} plant ({}), {:.3} s wall; IAE {:.4e} m·s on the PWM plant, {:.4e} m·s on the searched one",
        tuned.evaluations,
        tuned.searched_on.name(),
        if tuned.converged { "converged" } else { "not converged" },
        t.elapsed().as_secs_f64(),
        tuned.iae,
        tuned.search_iae,
    );
    for plant in [Plant::Full, Plant::PowerAveraged] {
        let out = run_on(&built.scenario, &spec, plant).expect("runs");
        eprintln!(
            "wire-pwm-pid, one run on the {} plant: {} steps",
            plant.name(),
            out.outcome.stats.steps
        );
    }
    let mut g = c.benchmark_group("tune");
    g.sample_size(10);
    for plant in [Plant::Full, Plant::PowerAveraged] {
        g.bench_function(
            format!("wire-pwm-pid.toml, one run on the {} plant", plant.name()),
            |b| {
                b.iter(|| {
                    run_on(black_box(&built.scenario), black_box(&spec), plant).expect("runs")
                })
            },
        );
    }
    g.bench_function("wire-pwm-pid.toml, simulate --tune (3 starts)", |b| {
        b.iter(|| {
            smasim::control::tune(black_box(&built.scenario), black_box(&spec), 3).expect("tunes")
        })
    });
    g.finish();
}

criterion_group!(benches, closed_loop, tune);
criterion_main!(benches);
