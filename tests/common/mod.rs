//! Helpers of the integration tests: the binary and its JSON, scenarios from configuration text;
//! the scenarios built directly from the model types are `smasim_core::test_models`'.
#![allow(dead_code)]

use smasim::scenario::Scenario;

#[allow(unused_imports)]
pub use smasim_core::test_models::{env_air, material, prototype, scenario, wire};

/// Runs the `smasim` binary with these arguments.
pub fn smasim(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_smasim"))
        .args(args)
        .output()
        .expect("runs the binary")
}

/// The one JSON document a successful run printed on stdout.
pub fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "status {:?}\nstderr: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is one JSON document ({e}):\n{}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// A scenario from configuration text with `--set` overrides (through the configuration layer).
pub fn scenario_from(text: &str, sets: &[impl AsRef<str>]) -> Scenario {
    let mut cfg = smasim::config::Config::from_str("test.toml", text, None).expect("parses");
    for s in sets {
        cfg.set(s.as_ref()).expect("valid --set");
    }
    cfg.build().expect("builds").scenario
}

/// A 250 µm × 100 mm wire at 3 % prestrain, blocked, with one resistivity for both phases and no
/// temperature coefficient: its resistance is constant whatever the phase or the temperature,
/// R = ρ L (1 + ε)/s = 2.0983 Ω ([`constant_r_ohm`]). Driven by 0.2 A PWM at 1 ms, 50 %, for 10 s.
pub const CONSTANT_R_WIRE: &str = r#"
[material]
preset = "flexinol-datasheet"
resistivity_martensite = "100 uohm cm"
resistivity_austenite = "100 uohm cm"
[actuator]
kind = "wire"
diameter = "250 um"
length = "100 mm"
count = 1
prestrain = "3 %"
[load]
kind = "blocked"
[drive]
kind = "pwm"
current = "0.2 A"
period = "1 ms"
duty = "50 %"
[simulation]
duration = "10 s"
output_interval = "10 ms"
"#;

/// The resistance of [`CONSTANT_R_WIRE`] by hand: R = ρ l_A (1 + ε)² / s with l_A = L/(1 + ε)
/// (PHYSICS §1, §4), Ω.
pub fn constant_r_ohm() -> f64 {
    let (rho, length, strain, d) = (100e-8, 0.1, 0.03, 250e-6);
    rho * length / (1.0 + strain) * (1.0 + strain) * (1.0 + strain)
        / (std::f64::consts::PI * d * d / 4.0)
}

/// The strain `rig` gives by time integration (`calibrate::isobaric_model_integrated`, independent
/// of the fits' own evaluation) over a −10 → 130 → −10 °C cycle of `n`
/// points at the stress `s` (Pa): (temperatures K, strains).
pub fn isobaric_cycle(rig: &Scenario, s: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..n)
        .map(|i| {
            let f = 1.0 - (2.0 * i as f64 / (n - 1) as f64 - 1.0).abs();
            263.15 + 140.0 * f
        })
        .collect();
    let c = smasim::calibrate::Curve {
        file: 0,
        stress: s,
        temperature: t.clone(),
        strain: vec![0.0; n],
    };
    let e = smasim::calibrate::isobaric_model_integrated(rig, &c).unwrap();
    (t, e)
}

/// Configuration text of one 150 µm × 100 mm wire of the flexinol-datasheet preset (the numbers these tests' closed forms use), then `rest` (more
/// `[actuator]` keys, from the prestrain, and the other tables): a `&'static str`, for a `const`.
#[allow(unused_macros)]
macro_rules! flexinol_wire {
    ($($rest:literal),* $(,)?) => {
        concat!(
            "\n[material]\npreset = \"flexinol-datasheet\"\n[actuator]\nkind = \"wire\"\n",
            "diameter = \"150 um\"\nlength = \"100 mm\"\n",
            $($rest),*
        )
    };
}
#[allow(unused_imports)]
pub(crate) use flexinol_wire;

/// [`flexinol_wire`] at 3 % prestrain under a 2 N dead weight, cooled at h = 60 W/(m²·K), then
/// `rest` (the `[drive]` and `[simulation]` tables).
#[allow(unused_macros)]
macro_rules! heated_wire {
    ($($rest:literal),* $(,)?) => {
        $crate::common::flexinol_wire!(
            "prestrain = \"3 %\"\n[load]\nkind = \"force\"\nforce = \"2 N\"\n",
            "[environment]\nheat_transfer = \"60 W/m^2/K\"\n",
            $($rest),*
        )
    };
}
#[allow(unused_imports)]
pub(crate) use heated_wire;

/// Configuration text of a blocked 250 µm × 100 mm wire of the flexinol-datasheet preset at 3 % with no
/// latent heat and the paper's lumped cooling (C = 3000 K/(A² s), a = 1.14 1/s, T∞ = 20 °C): its
/// temperature obeys dT/dt = C i² − a (T − T∞) exactly. Then `rest` (the `[drive]`, `[simulation]`…).
#[allow(unused_macros)]
macro_rules! lumped_wire {
    ($($rest:literal),* $(,)?) => {
        concat!(
            "\n[material]\npreset = \"flexinol-datasheet\"\nlatent_heat = \"0 kJ/kg\"\n",
            "[actuator]\nkind = \"wire\"\ndiameter = \"250 um\"\nlength = \"100 mm\"\n",
            "count = 1\nprestrain = \"3 %\"\n",
            "[environment]\nambient = \"20 degC\"\nthermal_C = \"3000 K/A^2/s\"\n",
            "thermal_a = \"1.14 1/s\"\n[load]\nkind = \"blocked\"\n",
            $($rest),*
        )
    };
}
#[allow(unused_imports)]
pub(crate) use lumped_wire;
