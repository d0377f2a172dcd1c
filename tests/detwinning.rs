//! The transformation-strain law's switch to detwinning (PHYSICS §3.6): the exact maximum with its
//! sliding mode against the rounded law's w → 0 limit, and Filippov's condition by hand.
use smasim::model::constitutive::Manifold;
use smasim::reproduce::example_config;
use smasim::sim::{simulate, Sample};

/// The prototype's 6 A, 50 ms pulse on the shipped flexinol-lt preset: the driven wire reverts
/// while its remaining martensite detwins under the rising pull, and the cold antagonist detwins.
fn prototype_on_flexinol(sets: &[&str]) -> Vec<Sample> {
    let mut cfg = example_config("prototype").expect("embedded");
    cfg.set("material.preset=flexinol-lt").expect("valid");
    for s in sets {
        cfg.set(s).expect("valid");
    }
    simulate(&cfg.build().expect("builds").scenario)
        .expect("simulates")
        .samples
}

/// The largest difference of stress, force and stroke between two traces on the same output grid,
/// each relative to the reference's largest value.
fn largest_difference(a: &[Sample], reference: &[Sample]) -> [f64; 3] {
    assert_eq!(a.len(), reference.len());
    let field = |s: &Sample, i: usize| [s.stress, s.force, s.stroke][i];
    let mut out = [0.0; 3];
    for (i, o) in out.iter_mut().enumerate() {
        let scale = reference
            .iter()
            .map(|s| field(s, i).abs())
            .fold(0.0, f64::max);
        let d = a
            .iter()
            .zip(reference)
            .map(|(x, r)| (field(x, i) - field(r, i)).abs())
            .fold(0.0, f64::max);
        *o = d / scale;
    }
    out
}

#[test]
fn the_sliding_mode_integrates_the_rounded_laws_limit_as_its_width_vanishes() {
    // the reference: the maximum rounded over ξ w with w = 1e-8 (its stiff layer resolved at rtol
    // 1e-10): the law the rounding approximates, which w = 1e-7 already gives within 1e-4
    let tight = [
        "simulation.rtol=1e-10",
        "simulation.atol_temperature=1e-8 K",
    ];
    let mut rounded = tight.to_vec();
    rounded.push("simulation.detwinning_width=1e-8");
    let limit = prototype_on_flexinol(&rounded);
    // the exact maximum with its sliding mode, integrated as tightly: the same solution
    let exact_tight = prototype_on_flexinol(&tight);
    for (d, what) in largest_difference(&exact_tight, &limit)
        .iter()
        .zip(["stress", "force", "stroke"])
    {
        assert!(*d < 5e-5, "{what}: {d:.3e} of its largest value");
    }
    // at the default tolerances, within the integrator's own error there (the rounded law at
    // w = 1e-5 was 5.6e-3 off this limit in stress: its layer moved the trace)
    let exact = prototype_on_flexinol(&[]);
    for (d, what) in largest_difference(&exact, &limit)
        .iter()
        .zip(["stress", "force", "stroke"])
    {
        assert!(*d < 5e-4, "{what}: {d:.3e} of its largest value");
    }
}

#[test]
fn filippovs_condition_by_hand() {
    // on the manifold of martensite with D = 2 %, H = 4 %, ξ = 0.5, D′ = 1e-9 /Pa
    let (h, d, xi, dd) = (0.04, 0.02, 0.5, 1e-9);
    let sides = |dxi: f64, dsigma: f64| {
        let below = h * dxi.max(0.0) + d * dxi.min(0.0);
        Manifold {
            gap: 0.0,
            below,
            above: below + xi * dd * dsigma.max(0.0),
            along: d * dxi + xi * dd * dsigma,
            off: f64::NAN,
        }
    };
    // reverting (ξ̇ = −10 /s) under a rising pull (σ̇ = 1 GPa/s): below −0.2 /s, along and above
    // −0.2 + 0.5 = 0.3 /s — the martensite left detwins as it goes: on the manifold
    let reverting = sides(-10.0, 1e9);
    assert!(reverting.attracts() && !reverting.releases());
    // the same unloading (σ̇ = −1 GPa/s): along −0.7 /s < below −0.2 /s, ε_t holds: off it
    let unloading = sides(-10.0, -1e9);
    assert!(unloading.releases() && !unloading.attracts());
    // forming (ξ̇ = 1 /s) with H > D under a rising pull: below 0.04, along 0.02 + 0.5 = 0.52,
    // above 0.54: the manifold carries it
    let forming = sides(1.0, 1e9);
    assert!(forming.attracts());
    // forming at rest (σ̇ = 0) with H > D: along 0.02 < below 0.04, the new martensite carries
    // more strain than detwinning gives: off it, ε_t above ξD
    let at_rest = sides(1.0, 0.0);
    assert!(at_rest.releases());
}
