//! The paper's open-loop families (LGH97 Figs. 8/9) from the embedded prototype: what they must show.

use smasim::reproduce::example_config;
use smasim::sim::simulate;

fn max_stroke(sets: &[String]) -> f64 {
    let mut cfg = example_config("prototype").unwrap();
    for s in sets {
        cfg.set(s).unwrap();
    }
    simulate(&cfg.build().unwrap().scenario)
        .unwrap()
        .summary
        .max_stroke_m
}

#[test]
fn more_current_or_a_longer_pulse_never_gives_less_stroke() {
    // Fig. 8/9 left: 50 ms pulses from 4.2 A to 7.8 A in 0.3 A steps
    let strokes: Vec<f64> = (0..13)
        .map(|k| max_stroke(&[format!("drive.current={}", 4.2 + 0.3 * k as f64)]))
        .collect();
    assert!(
        strokes.windows(2).all(|w| w[1] >= w[0] - 1e-12),
        "{strokes:?}"
    );
    assert!(
        strokes[0] < 0.5 * strokes[12],
        "the family spreads: {strokes:?}"
    );
    // the largest stroke is bounded by the free stroke (2.5 mm): the antagonist only takes some back
    assert!(strokes[12] < 2.5e-3);
    // Fig. 8/9 right: one amplitude, 20 to 65 ms
    let by_width: Vec<f64> = (0..10)
        .map(|k| max_stroke(&[format!("drive.width={}", 0.020 + 0.005 * k as f64)]))
        .collect();
    assert!(
        by_width.windows(2).all(|w| w[1] >= w[0] - 1e-12),
        "{by_width:?}"
    );
}
