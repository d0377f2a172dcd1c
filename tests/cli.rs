//! End-to-end tests of the `smasim` binary: every example, the JSON contracts, exit statuses.

mod common;
use common::{json, smasim};

use std::path::{Path, PathBuf};

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples")
}

#[test]
fn every_example_checks_simulates_and_draws_curves() {
    let tmp = tempfile::tempdir().unwrap();
    let mut n = 0;
    for entry in std::fs::read_dir(examples_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        n += 1;
        let p = path.to_str().unwrap();
        let stem = path.file_stem().unwrap().to_str().unwrap();
        let c = json(&smasim(&["check", p, "--json"]));
        assert!(c["fiber_count"].as_u64().unwrap() > 0, "{stem}");
        let out = tmp.path().join(stem);
        let o = out.to_str().unwrap();
        let s = json(&smasim(&["simulate", p, "--json", "--out", o]));
        for key in [
            "peak_temperature_C",
            "max_stroke_m",
            "rise_time_s",
            "fall_time_s",
            "peak_force_N",
            "energy_J",
            "steps",
            "wall_time_s",
        ] {
            assert!(s.get(key).is_some(), "{stem}: summary lacks {key}");
        }
        // an oven (a prescribed temperature) puts no electrical energy in
        let oven = std::fs::read_to_string(&path)
            .unwrap()
            .contains("kind = \"temperature\"");
        if oven {
            assert_eq!(
                s["energy_J"].as_f64(),
                Some(0.0),
                "{stem}: energy in an oven"
            );
        } else {
            assert!(
                s["energy_J"].as_f64().unwrap() > 0.0,
                "{stem}: no energy in"
            );
            assert!(
                s["energy_balance_error"].as_f64().unwrap() < 1e-3,
                "{stem}: energy balance"
            );
        }
        let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
        let header = trace.lines().next().unwrap();
        assert!(header.starts_with("time_s,current_A,voltage_V,power_W,temperature_C,martensite_fraction,stress_Pa,strain,force_N,length_m,stroke_m,resistance_ohm"), "{stem}: {header}");
        assert!(
            !trace.contains("NaN") && !trace.contains("inf"),
            "{stem}: non-finite value in the trace"
        );
        for f in [
            "summary.json",
            "response.svg",
            "response.png",
            "hysteresis.svg",
            "hysteresis.png",
            "force-displacement.svg",
            "force-displacement.png",
        ] {
            assert!(out.join(f).is_file(), "{stem}: {f} not written");
        }
        let cv = json(&smasim(&[
            "curves",
            p,
            "--json",
            "--fractions",
            "0,1",
            "--out",
            o,
        ]));
        let curves = cv["curves"].as_array().unwrap();
        assert_eq!(curves.len(), 2);
        let hot = &curves[0]["points"];
        assert!(hot
            .as_array()
            .unwrap()
            .iter()
            .all(|pt| pt["force_N"].as_f64().unwrap() >= 0.0 || stem.contains("spring")));
    }
    assert!(n >= 6, "only {n} examples");
}

#[test]
fn embedded_examples_match_the_files() {
    for e in smasim::examples::EXAMPLES {
        let text =
            std::fs::read_to_string(examples_dir().join(format!("{}.toml", e.name))).unwrap();
        assert_eq!(text, e.text, "{}", e.name);
        let out = smasim(&["check", "--example", e.name, "--json"]);
        assert!(
            out.status.success(),
            "{}: {}",
            e.name,
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn check_json_has_the_contract_fields_and_hand_values() {
    let v = json(&smasim(&["check", "--example", "muscle-100um", "--json"]));
    for key in [
        "fiber_count",
        "fiber_length_m",
        "total_fiber_length_m",
        "sin_alpha",
        "gain",
        "length_m",
        "prestrain",
        "fiber_mass_kg",
        "resistance_ohm",
        "thermal_C",
        "thermal_a",
        "time_constant_s",
        "warnings",
    ] {
        assert!(v.get(key).is_some(), "check --json lacks {key}");
    }
    // 24 notches × 2 × 34 cells; gain 3.4007 and exact strain 1.7751 % by hand (PHYSICS §8)
    assert_eq!(v["fiber_count"], 24 * 2 * 34);
    assert!((v["gain"].as_f64().unwrap() - 3.400686).abs() < 1e-4);
    assert!((v["prestrain"].as_f64().unwrap() - 0.017751).abs() < 1e-5);
    assert!((v["length_m"].as_f64().unwrap() - 0.147).abs() < 1e-8);
    // 100 µm fibre, ρ_e = 1e-6: C = ρ_e/(ρ c_p s²) = 3003.4 K/(A² s) unstretched (PHYSICS §1), times
    // (1 + ε)² = 1.017751² for the constant-volume stretch at rest: 3110.9; a ≈ 1.1 1/s
    let c = v["thermal_C"].as_f64().unwrap();
    let a = v["thermal_a"].as_f64().unwrap();
    assert!(
        (c / (3003.4 * 1.017751f64.powi(2)) - 1.0).abs() < 1e-3,
        "C = {c}"
    );
    assert!(a > 0.9 && a < 1.4, "a = {a}");
    // the hot stress at rest (17 GPa × 1.775 % ≈ 302 MPa) is above the long-life figure, but the
    // output is not held (a 2 N force): no warning of it; the figure is reported
    let warnings = v["warnings"].as_array().unwrap();
    assert!(
        !warnings
            .iter()
            .any(|w| w.as_str().unwrap().contains("held at its rest length")),
        "{warnings:?}"
    );
    let hot = v["hot_stress_Pa"].as_f64().unwrap();
    assert!((hot / (17e9 * 0.01775) - 1.0).abs() < 0.01, "{hot}");
}

#[test]
fn curves_json_contract_and_rest_extension_point() {
    let tmp = tempfile::tempdir().unwrap();
    let v = json(&smasim(&[
        "curves",
        "--example",
        "microgripper-a",
        "--json",
        "--out",
        tmp.path().to_str().unwrap(),
    ]));
    let curves = v["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 5);
    let hot = curves
        .iter()
        .find(|c| c["martensite_fraction"] == 0.0)
        .unwrap();
    let pts = hot["points"].as_array().unwrap();
    for key in ["displacement_m", "force_N", "strain", "stress_Pa"] {
        assert!(pts[0].get(key).is_some());
    }
    // the rest extension (the 0.3 mm stroke) is among the points, with the hand-computed 5.55 N
    let at = pts
        .iter()
        .find(|p| (p["displacement_m"].as_f64().unwrap() - 0.3e-3).abs() < 1e-12)
        .expect("0.3 mm point");
    assert!((at["force_N"].as_f64().unwrap() - 5.5496).abs() < 5e-3);
    // zero force at zero extension, monotone after
    assert_eq!(pts[0]["force_N"].as_f64().unwrap(), 0.0);
    assert!(pts
        .windows(2)
        .all(|w| w[1]["force_N"].as_f64() >= w[0]["force_N"].as_f64()));
}

#[test]
fn set_overrides_reach_the_simulation() {
    let a = json(&smasim(&["check", "--example", "prototype", "--json"]));
    let b = json(&smasim(&[
        "check",
        "--example",
        "prototype",
        "--json",
        "--set",
        "actuator.disks=12",
        "--set",
        "electrical.paths=11",
    ]));
    assert_eq!(a["fiber_count"], 2 * 6 * 7);
    assert_eq!(b["fiber_count"], 2 * 6 * 11);
}

#[test]
fn materials_lists_the_presets() {
    let v = json(&smasim(&["materials", "--json"]));
    let names: Vec<&str> = v["materials"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    for p in ["flexinol-lt", "flexinol-ht", "lgh97"] {
        assert!(names.contains(&p), "{names:?}");
    }
}

/// Every fixture in tests/data/bad starts with `# expect: SUBSTRING`: check exits 2 and names it.
#[test]
fn malformed_configurations_exit_2_with_a_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let expect = text
            .lines()
            .find_map(|l| l.strip_prefix("# expect:"))
            .map(|s| s.trim().to_string());
        let out = smasim(&["check", path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{}: status {:?}, stderr {stderr}",
            path.display(),
            out.status
        );
        assert!(!stderr.contains("panicked"), "{}: {stderr}", path.display());
        if let Some(e) = expect {
            assert!(
                stderr.contains(&e),
                "{}: stderr lacks `{e}`:\n{stderr}",
                path.display()
            );
        }
        n += 1;
    }
    // an empty file, and a file that is not there
    let tmp = tempfile::tempdir().unwrap();
    let empty = tmp.path().join("empty.toml");
    std::fs::write(&empty, "").unwrap();
    for p in [empty.clone(), tmp.path().join("missing.toml")] {
        let out = smasim(&["check", p.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{}", p.display());
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(p.file_name().unwrap().to_str().unwrap())
        );
        n += 1;
    }
    assert!(n >= 15, "only {n} malformed configurations");
}

#[test]
fn bad_usage_exits_2() {
    for args in [
        vec!["check"],
        vec!["simulate", "--example", "nonesuch"],
        vec![
            "check",
            "--example",
            "prototype",
            "--set",
            "actuator.notches=1",
        ],
        vec!["check", "--example", "prototype", "--set", "nokey"],
        vec!["curves", "--example", "prototype", "--fractions", "2"],
        vec![
            "curves",
            "--example",
            "prototype",
            "--extension",
            "3 mm..1 mm:5",
        ],
        vec!["frobnicate"],
        // 1e10 output rows: refused before anything is allocated
        vec![
            "simulate",
            "--example",
            "prototype",
            "--set",
            "simulation.duration=1e4",
            "--set",
            "simulation.output_interval=1e-6",
        ],
    ] {
        let out = smasim(&args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn a_lost_equilibrium_exits_1() {
    // a dead weight far beyond what the wire can hold below 20 % strain
    let tmp = tempfile::tempdir().unwrap();
    let out = smasim(&[
        "simulate",
        "--example",
        "fig2-fibre",
        "--set",
        "load.force=500",
        "--out",
        tmp.path().to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("equilibrium"), "{stderr}");
    assert!(
        !tmp.path().join("trace.csv").exists(),
        "no half-written output"
    );
}

#[test]
fn temperature_curves_sit_on_the_heating_branch_at_their_own_stress() {
    let tmp = tempfile::tempdir().unwrap();
    let v = json(&smasim(&[
        "curves",
        "--example",
        "prototype",
        "--temperatures",
        "80 degC",
        "--json",
        "--out",
        tmp.path().to_str().unwrap(),
    ]));
    let c = &v["curves"][0];
    assert_eq!(c["temperature_C"], 80.0);
    let mut checked = 0;
    for p in c["points"].as_array().unwrap() {
        let xi = p["martensite_fraction"].as_f64().unwrap();
        let sigma = p["stress_Pa"].as_f64().unwrap();
        // Ikuta's logistic with the lgh97 (LT) temperatures A_s 68, A_f 78 °C, κ = 6.2, C_A = 10.3 MPa/K
        let u = 80.0 - sigma / 10.3e6;
        let expect = smasim_core::test_models::ikuta_heating(6.2, 68.0, 78.0, u);
        assert!(
            (xi - expect).abs() < 1e-9,
            "ξ {xi} vs {expect} at σ = {sigma}"
        );
        checked += 1;
    }
    assert!(checked > 10);
}

/// Runs the binary with its stdout a pipe whose read end is closed before it writes a byte (as
/// `smasim … | head -c 0` does), returning the exit status and stderr.
fn with_closed_stdout(args: &[&str]) -> (Option<i32>, String) {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_smasim"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs the binary");
    // no reader is left: the first write fails with EPIPE (SIGPIPE is ignored by Rust programs)
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn a_closed_stdout_ends_every_command_quietly() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = |name: &str| tmp.path().join(name).to_str().unwrap().to_string();
    let (sim, sweep) = (dir("sim"), dir("sweep"));
    let cases: Vec<Vec<&str>> = vec![
        // the JSON document (`print_json`)
        vec![
            "simulate",
            "--example",
            "prototype",
            "--json",
            "--out",
            &sim,
        ],
        // a table printed line by line
        vec![
            "sweep",
            "--example",
            "microgripper-a",
            "--vary",
            "actuator.length=4 mm..72 mm:4",
            "--metric",
            "fiber_strain",
            "--out",
            &sweep,
        ],
        // a `println!` outside the stdout module (caught by its panic hook)
        vec!["check", "--example", "prototype"],
        vec!["examples"],
        vec!["completions", "bash"],
    ];
    for args in &cases {
        let (code, stderr) = with_closed_stdout(args);
        assert_eq!(code, Some(0), "{args:?}: {stderr}");
        assert!(
            !stderr.contains("panicked") && !stderr.contains("error"),
            "{args:?}: {stderr}"
        );
    }
    // the run's outputs are still committed: only the printed copy was lost
    assert!(tmp.path().join("sim/summary.json").is_file());
    assert!(tmp.path().join("sweep/sweep.csv").is_file());
}

#[test]
fn a_failing_stdout_other_than_a_closed_pipe_is_an_error() {
    // a full disk behind `> file`: reported, exit 1, not a panic
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // not on this system
    };
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_smasim"))
        .args(["examples", "prototype"])
        .stdout(full)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("writing to stdout"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
