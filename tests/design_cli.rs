//! `smasim design` and `smasim sweep` end to end: reported designs re-evaluated independently
//! through `curves` (the path of `check`), the paper's cases, infeasible requirements, bad syntax.

mod common;
use common::{json, smasim};

/// A configuration file of one reported design (free stroke = the stroke, at its rest gap).
fn design_config(d: &serde_json::Value) -> String {
    format!(
        "[material]\npreset = \"lgh97\"\n[actuator]\nkind = \"woven\"\nfiber_diameter = {}\ndisks = {}\nnotches = {}\n\
         offset_angle = \"{} deg\"\nnotch_diameter = {}\ndisk_thickness = {}\ngap = {}\nfree_stroke = {}\n[electrical]\npaths = {}\n",
        d["fiber_diameter_m"], d["disks"], d["notches"], d["offset_angle_deg"], d["notch_diameter_m"],
        d["disk_thickness_m"], d["gap_m"], d["stroke_m"], 2 * d["notches"].as_u64().unwrap()
    )
}

#[test]
fn microgripper_requirement_lists_configuration_a_and_every_design_meets_it() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let v = json(&smasim(&[
        "design",
        "--force",
        "5 N",
        "--stroke",
        "0.3 mm",
        "--diameter",
        "6 mm",
        "--length",
        "13 mm",
        "--fiber",
        "100 um",
        "--material",
        "lgh97",
        "--angles",
        "90",
        "--objective",
        "margin",
        "--top",
        "1000",
        "--current",
        "1.2 A",
        "--json",
        "--out",
        out,
    ]));
    assert!(v["evaluated"].as_u64().unwrap() > 0);
    let designs = v["designs"].as_array().unwrap();
    for key in [
        "disks",
        "notches",
        "offset_angle_deg",
        "notch_diameter_m",
        "fiber_diameter_m",
        "gap_m",
        "length_m",
        "force_N",
        "fiber_strain",
        "fiber_stress_Pa",
        "gain",
        "fiber_mass_kg",
    ] {
        assert!(designs[0].get(key).is_some(), "design lacks {key}");
    }
    // configuration A: 5 disks, 4 notches, 90°, 13 mm: hand value 5.5496 N (PHYSICS §8)
    let a = designs
        .iter()
        .find(|d| {
            d["disks"] == 5
                && d["notches"] == 4
                && d["offset_angle_deg"] == 90.0
                && (d["length_m"].as_f64().unwrap() - 0.013).abs() < 1e-9
        })
        .expect("configuration A is listed");
    assert!((a["force_N"].as_f64().unwrap() - 5.5496).abs() < 1e-3);
    // designs at least as strong are listed, best (largest margin) first
    assert!(designs[0]["force_N"].as_f64().unwrap() >= a["force_N"].as_f64().unwrap());
    // every reported design (a sample of them), re-evaluated through curves, meets every requirement
    for d in designs.iter().step_by(37).take(8) {
        let path = tmp.path().join("d.toml");
        std::fs::write(&path, design_config(d)).unwrap();
        let p = path.to_str().unwrap();
        let c = json(&smasim(&["check", p, "--json"]));
        assert!(c["length_m"].as_f64().unwrap() <= 0.013 * (1.0 + 1e-12));
        assert!(c["prestrain"].as_f64().unwrap() <= 0.04 * (1.0 + 1e-9));
        let cv = json(&smasim(&[
            "curves",
            p,
            "--json",
            "--fractions",
            "0",
            "--out",
            out,
        ]));
        let pts = cv["curves"][0]["points"].as_array().unwrap();
        let at = pts
            .iter()
            .find(|q| (q["displacement_m"].as_f64().unwrap() - 0.3e-3).abs() < 1e-12)
            .expect("rest point");
        let f = at["force_N"].as_f64().unwrap();
        assert!(f >= 5.0 * (1.0 - 1e-9), "{d}: re-evaluated force {f}");
        assert!((f - d["force_N"].as_f64().unwrap()).abs() < 1e-6 * f);
        let pitch = std::f64::consts::PI * d["notch_diameter_m"].as_f64().unwrap()
            / d["notches"].as_f64().unwrap();
        assert!(pitch >= 0.5e-3 * (1.0 - 1e-12));
        assert!(d["rise_time_s"].as_f64().is_some(), "speed simulated");
    }
}

#[test]
fn muscle_requirement_finds_the_papers_class() {
    let v = json(&smasim(&[
        "design",
        "--force",
        "30 N",
        "--stroke",
        "25 mm",
        "--diameter",
        "15 mm",
        "--length",
        "147 mm",
        "--fiber",
        "100 um",
        "--material",
        "lgh97",
        "--disk-thickness",
        "1.03 mm",
        "--angles",
        "90",
        "--notches",
        "24..24",
        "--disks",
        "35..35",
        "--json",
        "--out",
        tempfile::tempdir().unwrap().path().to_str().unwrap(),
    ]));
    let d = &v["designs"][0];
    assert_eq!(d["disks"], 35);
    assert_eq!(d["notches"], 24);
    // the paper's 147 mm reconstruction pulls 33.45 N (hand value, PHYSICS §8); the feasible interval contains 147 mm
    assert!(d["force_N"].as_f64().unwrap() >= 30.0);
    assert!(d["feasible_length_max_m"].as_f64().unwrap() >= 0.147 - 1e-9);
}

#[test]
fn infeasible_requirement_exits_1_with_its_reason() {
    let out = smasim(&[
        "design",
        "--force",
        "500 N",
        "--stroke",
        "0.3 mm",
        "--diameter",
        "6 mm",
        "--length",
        "13 mm",
        "--fiber",
        "100 um",
        "--material",
        "lgh97",
        "--max-stress",
        "172 MPa",
        "--out",
        tempfile::tempdir().unwrap().path().to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("no feasible design") && stderr.contains("force"),
        "{stderr}"
    );
}

#[test]
fn sweeps_over_integer_and_unit_keys() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    // LGH97 Fig. 6 (right): force against the number of disks at the fixed 13 mm length
    let v = json(&smasim(&[
        "sweep",
        "--example",
        "microgripper-a",
        "--vary",
        "actuator.disks=3..6",
        "--metric",
        "force_at_stroke,fiber_mass,gain",
        "--stroke",
        "0.3 mm",
        "--json",
        "--out",
        out,
    ]));
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 4);
    assert_eq!(pts[0]["actuator.disks"], 3.0);
    assert!(pts.iter().all(|p| p["error"].is_null()));
    // 5 disks is configuration A: 5.5496 N by hand (PHYSICS §8)
    assert!((pts[2]["force_at_stroke"].as_f64().unwrap() - 5.5496).abs() < 1e-3);
    // fibre mass ∝ N_s l_A at gap d = 13 mm / N_s with the 0.3 mm free stroke shared by the cells:
    // d_A = d − 0.3 mm / N_s, l_A = √(d_A² + c²), c = 6 mm · sin 45° (hand formula of PHYSICS §4)
    let m: Vec<f64> = pts
        .iter()
        .map(|p| p["fiber_mass"].as_f64().unwrap())
        .collect();
    let c = 6e-3 * std::f64::consts::FRAC_PI_4.sin();
    let expect = |ns: f64| ns * (13e-3 / ns - 0.3e-3 / ns).hypot(c);
    for (k, ns) in [2.0, 3.0, 4.0, 5.0].iter().enumerate() {
        assert!(
            (m[k] / m[0] - expect(*ns) / expect(2.0)).abs() < 1e-9,
            "{m:?}"
        );
    }
    // a unit-carrying key with a two-key grid
    let v = json(&smasim(&[
        "sweep",
        "--example",
        "microgripper-a",
        "--vary",
        "actuator.length=8 mm..16 mm:3",
        "--vary",
        "actuator.notches=2..3",
        "--metric",
        "force_at_stroke",
        "--stroke",
        "0.3 mm",
        "--json",
        "--out",
        out,
    ]));
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 6);
    assert!((pts[2]["actuator.length"].as_f64().unwrap() - 12e-3).abs() < 1e-15);
    // force is proportional to the number of notches at a fixed length
    let f2 = pts[2]["force_at_stroke"].as_f64().unwrap();
    let f3 = pts[3]["force_at_stroke"].as_f64().unwrap();
    assert!((f3 / f2 - 1.5).abs() < 1e-9);
    assert!(tmp.path().join("sweep-force_at_stroke.svg").is_file());
    // log spacing: 1, 10, 100 µm of free stroke
    let v = json(&smasim(&[
        "sweep",
        "--example",
        "microgripper-a",
        "--vary",
        "actuator.free_stroke=1 um..100 um:3:log",
        "--metric",
        "fiber_strain",
        "--json",
        "--out",
        out,
    ]));
    let xs: Vec<f64> = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["actuator.free_stroke"].as_f64().unwrap())
        .collect();
    assert!(
        (xs[1] - 1e-5).abs() < 1e-18 && (xs[2] - 1e-4).abs() < 1e-17,
        "{xs:?}"
    );
}

#[test]
fn a_failing_sweep_point_records_why_and_exits_1() {
    let out = smasim(&[
        "sweep",
        "--example",
        "microgripper-a",
        "--vary",
        "actuator.free_stroke=0.1 mm..20 mm:3",
        "--metric",
        "gain",
        "--json",
        "--out",
        tempfile::tempdir().unwrap().path().to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let pts = v["points"].as_array().unwrap();
    assert!(pts[0]["error"].is_null());
    assert!(
        pts[2]["error"].as_str().unwrap().contains("free_stroke"),
        "{}",
        pts[2]
    );
    assert!(pts[2]["gain"].is_null());
}

#[test]
fn bad_vary_syntax_exits_2() {
    for vary in [
        "actuator.length",
        "actuator.length=1 mm",
        "actuator.gap=1 A..2 A",
        "nokey=1..2",
        "actuator.disks=2.5..4",
        "actuator.kind=1..2",
        "actuator.gap=3 mm..1 mm",
    ] {
        let out = smasim(&[
            "sweep",
            "--example",
            "microgripper-a",
            "--vary",
            vary,
            "--metric",
            "gain",
        ]);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{vary}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = smasim(&[
        "sweep",
        "--example",
        "microgripper-a",
        "--vary",
        "actuator.gap=1 mm..2 mm",
        "--metric",
        "nonesuch",
    ]);
    assert_eq!(out.status.code(), Some(2));
}
