//! No input, however malformed, makes the library panic: mutated example files go through the
//! configuration layer and, when they build, through a short simulation; every outcome is Ok or a
//! typed error, and a successful trace holds no NaN.

use proptest::prelude::*;
use smasim::config::Config;

const VALUES: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e-308",
    "nan",
    "inf",
    "\"\"",
    "\"5 A\"",
    "\"100 um\"",
    "\"-3 mm\"",
    "\"20 degC\"",
    "\"1e9 K\"",
    "\"abc\"",
    "true",
    "[1, 2]",
    "[[0, 1], [0, 2]]",
    "{ a = 1 }",
    "\"0 %\"",
    "\"200 %\"",
    "2.5",
    "7",
    "\"90 deg\"",
    "\"1 /s\"",
    "\"air\"",
    "\"woven\"",
    "\"wire\"",
    "\"pulse\"",
    "\"antagonist\"",
    "1970-01-01",
];

fn mutate(text: &str, ops: &[(usize, usize, u8)]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for &(line, pick, op) in ops {
        if lines.is_empty() {
            break;
        }
        let i = line % lines.len();
        match op % 5 {
            0 => {
                lines.remove(i);
            }
            1 => {
                // replace the value of a `key = value` line
                if let Some((k, _)) = lines[i].split_once('=') {
                    lines[i] = format!("{}= {}", k, VALUES[pick % VALUES.len()]);
                }
            }
            2 => {
                let dup = lines[i].clone();
                lines.insert(i, dup);
            }
            3 => {
                let cut = pick % (lines[i].len() + 1);
                let cut = (0..=cut)
                    .rev()
                    .find(|&c| lines[i].is_char_boundary(c))
                    .unwrap_or(0);
                lines[i].truncate(cut);
            }
            _ => lines.insert(
                i,
                format!(
                    "[{}]",
                    ["load", "drive", "antagonist", "x", "actuator.y"][pick % 5]
                ),
            ),
        }
    }
    lines.join("\n")
}

proptest! {
    // SMASIM_FUZZ_CASES=100000 for a longer hunt (the default keeps `cargo test` quick)
    #![proptest_config(ProptestConfig {
        cases: std::env::var("SMASIM_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(2000),
        .. ProptestConfig::default()
    })]
    #[test]
    fn mutated_examples_never_panic(
        example in 0usize..8,
        ops in proptest::collection::vec((0usize..60, 0usize..100, 0u8..5), 0..5),
        sets in proptest::collection::vec((0usize..1000, 0usize..100), 0..4),
    ) {
        let ex = &smasim::examples::EXAMPLES[example % smasim::examples::EXAMPLES.len()];
        let text = mutate(ex.text, &ops);
        let Ok(mut cfg) = Config::from_str("mutated.toml", &text, None) else { return Ok(()) };
        // and any key of the schema set to any value, through the `--set` path
        let keys = smasim::config::schema();
        for (k, v) in &sets {
            let _ = cfg.set(&format!("{}={}", keys[k % keys.len()].key, VALUES[v % VALUES.len()]));
        }
        let Ok(built) = cfg.build() else { return Ok(()) };
        let mut sc = built.scenario;
        sc.simulation.duration = sc.simulation.duration.min(0.2);
        sc.simulation.output_interval = sc.simulation.output_interval.max(sc.simulation.duration / 200.0).min(sc.simulation.duration);
        let _ = smasim::check::check(&sc);
        if let Ok(out) = smasim::sim::simulate(&sc) {
            for s in &out.samples {
                for v in smasim::trace::row(s, sc.antagonist.is_some()) {
                    prop_assert!(v.is_finite(), "non-finite output from\n{text}");
                }
            }
        }
    }
}
