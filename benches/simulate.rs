//! Speed of the simulator on the reference case: the prototype with one 50 ms, 6 A pulse
//! and then 1 s of cooling against a cold antagonist, output every 1 ms.

use criterion::{criterion_group, criterion_main, Criterion};
use smasim::reproduce::example_config;
use std::hint::black_box;

fn prototype_pulse(c: &mut Criterion) {
    let sc = example_config("prototype")
        .and_then(|cfg| Ok(cfg.build()?.scenario))
        .expect("embedded prototype builds");
    let out = smasim::sim::simulate(&sc).expect("simulates");
    eprintln!(
        "prototype pulse: {} samples, {} steps ({} rejected), {} rhs evaluations",
        out.samples.len(),
        out.stats.steps,
        out.stats.rejected,
        out.stats.evaluations
    );
    c.bench_function(
        "prototype 6 A 50 ms pulse + 1 s cooling, antagonist, 1 ms output",
        |b| b.iter(|| smasim::sim::simulate(black_box(&sc)).expect("simulates")),
    );
    let mut fig2 = example_config("fig2-fibre").expect("embedded");
    fig2.set("drive.current=1.1").expect("valid");
    let sc2 = fig2.build().expect("builds").scenario;
    c.bench_function("one 100 um fibre, 1.1 A 50 ms pulse, 0.5 s", |b| {
        b.iter(|| smasim::sim::simulate(black_box(&sc2)).expect("simulates"))
    });
}

criterion_group!(benches, prototype_pulse);
criterion_main!(benches);
