//! The transformation-strain law (PHYSICS §3.6), the reference stress of the transformation
//! temperatures, the resistivity of oriented martensite and the prescribed-temperature drive from
//! the configuration, against closed forms built from the material's numbers by hand.
mod common;

use common::{scenario_from, smasim};
use smasim::model::constitutive::{Constitutive, Sublayers};
use smasim::model::drive::Drive;
use smasim::model::material::Material;
use smasim::sim::{simulate, Sample};
use smasim_core::test_models::orientation_strain as h_cur;

const C0: f64 = 273.15;

/// A 150 µm × 100 mm Flexinol LT wire under a dead weight (1.767 N is 100 MPa on 150 µm), cycled in an
/// oven 20 → 120 → 20 °C over 20 minutes: a slow isobaric cycle.
const ISOBARIC: &str = common::flexinol_wire!(
    r#"prestrain = "0 %"
[load]
kind = "force"
force = "1.767 N"
[drive]
kind = "temperature"
points = [[0, "20 degC"], ["600 s", "120 degC"], ["1200 s", "20 degC"]]
[simulation]
duration = "1200 s"
output_interval = "0.5 s"
rtol = 1e-9
atol_temperature = "1e-7 K"
"#
);

/// The trilinear martensite strain ε_M(σ) of LGH97 by hand (σ_y, E_T over ε_L, then E_D).
fn trilinear(m: &Material, sigma: f64) -> f64 {
    let (em, sy, et, el, ed) = (
        m.martensite_modulus,
        m.detwinning_stress,
        m.plateau_modulus,
        m.transformation_strain,
        m.detwinned_modulus,
    );
    let sd = sy + et * el;
    if sigma <= sy {
        sigma / em
    } else if sigma <= sd {
        sy / em + (sigma - sy) / et
    } else {
        sy / em + el + (sigma - sd) / ed
    }
}

/// The detwinning strain D(σ) = ε_M(σ) − σ/E_M by hand.
fn detwin(m: &Material, sigma: f64) -> f64 {
    (trilinear(m, sigma) - sigma / m.martensite_modulus).max(0.0)
}

/// Reuss compliance (1 − ξ)/E_A + ξ/E_M.
fn compliance(m: &Material, xi: f64) -> f64 {
    (1.0 - xi) / m.austenite_modulus + xi / m.martensite_modulus
}

fn flexinol() -> Material {
    scenario_from(ISOBARIC, &[] as &[&str]).material
}

#[test]
fn the_flexinol_presets_default_to_the_transformation_law_and_lgh97_keeps_the_papers() {
    let sc = scenario_from(ISOBARIC, &[] as &[&str]);
    assert_eq!(sc.simulation.sublayers, Sublayers::Transformation);
    let sc = scenario_from(ISOBARIC, &["material.preset=flexinol-ht"]);
    assert_eq!(sc.simulation.sublayers, Sublayers::Transformation);
    let sc = scenario_from(ISOBARIC, &["material.preset=lgh97"]);
    assert_eq!(sc.simulation.sublayers, Sublayers::Parallel);
    assert_eq!(sc.material.reference_stress, 0.0);
    // an explicit choice wins over the preset's
    let sc = scenario_from(ISOBARIC, &["simulation.sublayers=parallel"]);
    assert_eq!(sc.simulation.sublayers, Sublayers::Parallel);
}

#[test]
fn martensite_formed_under_stress_carries_h_of_sigma() {
    // static law (formed under the load): ε = c(ξ) σ + ξ max(H(σ), D(σ))
    let m = flexinol();
    let law = Constitutive::with_sublayers(&m, Sublayers::Transformation);
    for sigma in [20e6, 50e6, 100e6, 200e6] {
        let h = h_cur(&m, sigma);
        let d = detwin(&m, sigma);
        for xi in [1.0, 0.6, 0.0] {
            let expect = compliance(&m, xi) * sigma + xi * h.max(d);
            let eps = law.strain_at(sigma, xi);
            assert!(
                (eps - expect).abs() < 1e-12,
                "σ = {sigma}, ξ = {xi}: {eps} vs {expect}"
            );
            // and the stress at that strain is σ again
            let back = law.stress(expect, xi).stress;
            assert!((back - sigma).abs() < 1e-6 * sigma, "{back} vs {sigma}");
        }
    }
    // the preset's calibration (data/materials/flexinol-lt.toml): an isobaric cycle recovers
    // H(σ) + σ (1/E_M − 1/E_A) = 4.0 % at 50 MPa and 4.5 % at 172 MPa
    let recovered =
        |s: f64| h_cur(&m, s) + s * (1.0 / m.martensite_modulus - 1.0 / m.austenite_modulus);
    assert!(
        (recovered(50e6) - 0.040).abs() < 5e-4,
        "{}",
        recovered(50e6)
    );
    assert!(
        (recovered(172e6) - 0.045).abs() < 5e-4,
        "{}",
        recovered(172e6)
    );
}

#[test]
fn twinned_martensite_loaded_follows_the_trilinear_curve_and_keeps_its_strain_unloaded() {
    let m = flexinol();
    let law = Constitutive::with_sublayers(&m, Sublayers::Transformation);
    // twinned martensite (ε_t = 0, ξ = 1) loaded to σ: ε = ε_M(σ), LGH97's martensite curve (the
    // exact maximum); rounded over w, within w ln 2 of strain on the plateau's slope
    for sigma in [30e6, 60e6, 80e6, 150e6, 300e6] {
        let eps = trilinear(&m, sigma);
        let s = law.stress_with(eps, 1.0, 0.0).stress;
        assert!((s - sigma).abs() < 1e-6, "σ = {sigma}: {s}");
        let w = 1e-5;
        let rounded = law
            .with_detwinning_width(w)
            .stress_with(eps, 1.0, 0.0)
            .stress;
        let tol = if sigma <= m.detwinning_stress {
            1e-6
        } else {
            m.martensite_modulus * w
        };
        assert!((rounded - sigma).abs() < tol, "σ = {sigma}: {rounded}");
    }
    // loaded to 150 MPa, it carries ε_t = D(150 MPa); unloaded, it keeps that strain (pseudo-
    // plasticity): zero stress at ε = ε_t, elastic E_M above it up to the stress it saw
    let eps_t = detwin(&m, 150e6);
    assert!(eps_t > 0.03, "{eps_t}");
    let at = |eps: f64| law.stress_with(eps, 1.0, eps_t);
    assert_eq!(at(eps_t).stress, 0.0);
    assert_eq!(at(0.5 * eps_t).stress, 0.0, "slack below its kept strain");
    let s = at(eps_t + 1e-3);
    assert!(
        (s.stress - m.martensite_modulus * 1e-3).abs() < 1e-3,
        "{s:?}"
    );
    // the parallel sublayers' martensite is elastic: at ε_t it still carries stress, and at 0 strain none
    let parallel = Constitutive::with_sublayers(&m, Sublayers::Parallel);
    assert!(parallel.stress(eps_t, 1.0).stress > 50e6);
    // reverting half the martensite gives half of it back: zero stress at ε = ξ ε_t/1
    let half = law.stress_with(0.5 * eps_t, 0.5, 0.5 * eps_t);
    assert_eq!(half.stress, 0.0);
    let above = law.stress_with(0.5 * eps_t + 1e-3, 0.5, 0.5 * eps_t).stress;
    assert!((above - 1e-3 / compliance(&m, 0.5)).abs() < 1e-3);
}

#[test]
fn the_law_partials_match_finite_differences() {
    let m = flexinol();
    let law = Constitutive::with_sublayers(&m, Sublayers::Transformation);
    for &(eps, xi, eps_t) in &[
        (0.045, 0.9, 0.040),
        (0.05, 1.0, 0.01),
        (0.02, 0.3, 0.012),
        (0.03, 0.7, 0.0),
    ] {
        let s = law.stress_with(eps, xi, eps_t);
        let h = 1e-7;
        let de = (law.stress_with(eps + h, xi, eps_t).stress
            - law.stress_with(eps - h, xi, eps_t).stress)
            / (2.0 * h);
        assert!(
            (de - s.dstress_dstrain).abs() < 1e-4 * s.dstress_dstrain.abs(),
            "∂σ/∂ε {de} vs {}",
            s.dstress_dstrain
        );
        // ∂σ/∂ξ with ε_t moving as the forming branch says: ε̇_t = H(σ) ξ̇
        let hx = 1e-6;
        let hf = h_cur(&m, s.stress);
        let f = law.stress_with(eps, xi + hx, eps_t + hf * hx).stress;
        let b = law.stress_with(eps, xi - hx, eps_t - hf * hx).stress;
        let detwinning = xi * detwin(&m, s.stress) > eps_t;
        if !detwinning {
            assert!(
                ((f - b) / (2.0 * hx) - s.dstress_dxi).abs() < 1e-4 * s.dstress_dxi.abs(),
                "forming ∂σ/∂ξ {} vs {}",
                (f - b) / (2.0 * hx),
                s.dstress_dxi
            );
            // reverting gives back ε_t/ξ per unit fraction
            let r = eps_t / xi;
            let f = law.stress_with(eps, xi + hx, eps_t + r * hx).stress;
            let b = law.stress_with(eps, xi - hx, eps_t - r * hx).stress;
            assert!(
                ((f - b) / (2.0 * hx) - s.dstress_dxi_reverse).abs()
                    < 1e-4 * s.dstress_dxi_reverse.abs().max(1.0),
                "reverting ∂σ/∂ξ"
            );
        }
    }
}

/// The sample where time is closest to t.
fn at(samples: &[Sample], t: f64) -> Sample {
    *samples
        .iter()
        .min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs()))
        .unwrap()
}

#[test]
fn an_isobaric_cycle_recovers_h_of_sigma_and_the_elastic_difference() {
    for force in [0.8835, 1.767, 3.534] {
        let sc = scenario_from(ISOBARIC, &[format!("load.force={force}")]);
        let m = &sc.material;
        let out = simulate(&sc).expect("runs");
        let cold = out.samples[0];
        let sigma = cold.stress;
        let area = std::f64::consts::PI * 75e-6 * 75e-6;
        assert!((sigma - force / area).abs() < 1e-9 * sigma);
        // cooled under the weight: ε = c(ξ) σ + ξ H(σ) (H > D at these stresses)
        let xi = cold.martensite_fraction;
        assert!(h_cur(m, sigma) > detwin(m, sigma));
        let expect = compliance(m, xi) * sigma + xi * h_cur(m, sigma);
        assert!(
            (cold.strain - expect).abs() < 1e-9,
            "{} vs {expect}",
            cold.strain
        );
        // hot: austenite, ε = σ/E_A (to the fraction left at 120 °C)
        let hot = at(&out.samples, 600.0);
        assert!(hot.martensite_fraction < 1e-4);
        assert!((hot.strain - sigma / m.austenite_modulus).abs() < 1e-5);
        // on the way, the strain follows the fraction in proportion (isobaric: ε_t = ξ H(σ))
        for s in &out.samples {
            let e = compliance(m, s.martensite_fraction) * sigma
                + s.martensite_fraction * h_cur(m, sigma);
            assert!(
                (s.strain - e).abs() < 1e-6,
                "t = {}: ε = {} vs {e}",
                s.time,
                s.strain
            );
        }
        // and back cold at the end: the same strain as at the start (the cycle closes)
        let end = out.samples.last().unwrap();
        let e_end = compliance(m, end.martensite_fraction) * sigma
            + end.martensite_fraction * h_cur(m, sigma);
        assert!((end.strain - e_end).abs() < 1e-6);
    }
}

#[test]
fn at_50_mpa_the_new_law_recovers_about_4_percent_and_the_old_one_a_tenth_of_that() {
    // wire cycled under 50 MPa recovers about 4 %; the parallel sublayers 0.1 %
    let run = |sets: &[&str]| {
        let mut all = vec!["load.force=0.8836"];
        all.extend_from_slice(sets);
        let out = simulate(&scenario_from(ISOBARIC, &all)).expect("runs");
        let strains: Vec<f64> = out.samples.iter().map(|s| s.strain).collect();
        strains.iter().cloned().fold(f64::MIN, f64::max)
            - strains.iter().cloned().fold(f64::MAX, f64::min)
    };
    let new = run(&[]);
    let old = run(&[
        "simulation.sublayers=parallel",
        "material.reference_stress=0",
        "simulation.kappa=6.2",
    ]);
    assert!(new > 0.038 && new < 0.045, "new law: {new}");
    assert!(old < 0.002, "parallel sublayers: {old}");
}

#[test]
fn the_reference_stress_holds_the_quoted_temperatures_at_that_stress() {
    // ξ = ½ on heating where u_A = (A_s + A_f)/2, u_A = T − (σ − σ_ref)/C_A (Ikuta's logistic)
    for (sref, sets) in [
        (172e6, vec![]),
        (100e6, vec!["material.reference_stress=100 MPa"]),
        (0.0, vec!["material.reference_stress=0"]),
    ] {
        let sc = scenario_from(ISOBARIC, &sets);
        let m = &sc.material;
        assert_eq!(m.reference_stress, sref);
        let out = simulate(&sc).expect("runs");
        let sigma = out.samples[0].stress;
        let heating: Vec<&Sample> = out.samples.iter().filter(|s| s.time <= 600.0).collect();
        let w = heating
            .windows(2)
            .find(|w| w[0].martensite_fraction >= 0.5 && w[1].martensite_fraction < 0.5)
            .expect("crosses ½");
        let (a, b) = (w[0], w[1]);
        let t_half = a.temperature
            + (b.temperature - a.temperature) * (a.martensite_fraction - 0.5)
                / (a.martensite_fraction - b.martensite_fraction);
        let expect = 0.5 * (m.austenite_start + m.austenite_finish)
            + (sigma - sref) / m.stress_slope_austenite;
        assert!(
            (t_half - expect).abs() < 0.02,
            "σ_ref = {sref}: ξ = ½ at {} °C, expected {} °C",
            t_half - C0,
            expect - C0
        );
    }
}

#[test]
fn a_loaded_wire_loses_resistance_as_it_contracts_and_the_old_law_gains_it() {
    let sc = scenario_from(ISOBARIC, &[] as &[&str]);
    let m = sc.material.clone();
    let out = simulate(&sc).expect("runs");
    let (cold, hot) = (out.samples[0], at(&out.samples, 600.0));
    assert!(hot.stroke > 0.004, "contracts {} m", hot.stroke);
    assert!(hot.resistance < 0.95 * cold.resistance);
    // by hand: R = ρ_e l_A (1 + ε)²/s; cold martensite mixes twinned and detwinned by d = H(σ)/H_sat
    let sigma = cold.stress;
    let xi = cold.martensite_fraction;
    let d = h_cur(&m, sigma) / m.transformation_strain_max;
    // each phase's resistivity moves with temperature by its own coefficient, ρ_X0 (1 + α_X (T − T0))
    let t0 = m.resistivity_reference_temperature;
    let at_t = |rho0: f64, alpha: f64, t: f64| rho0 * (1.0 + alpha * (t - t0));
    let (alpha_a, alpha_m) = (
        m.resistivity_temperature_coefficient,
        m.resistivity_temperature_coefficient_martensite,
    );
    let rho_m = at_t(
        (1.0 - d) * m.resistivity_martensite + d * m.resistivity_detwinned,
        alpha_m,
        cold.temperature,
    );
    let rho_cold =
        1.0 / ((1.0 - xi) / at_t(m.resistivity_austenite, alpha_a, cold.temperature) + xi / rho_m);
    let ratio = at_t(m.resistivity_austenite, alpha_a, hot.temperature) / rho_cold
        * ((1.0 + hot.strain) / (1.0 + cold.strain)).powi(2);
    assert!(
        (hot.resistance / cold.resistance - ratio).abs() < 1e-9,
        "{} vs {ratio}",
        hot.resistance / cold.resistance
    );
    // the parallel sublayers with the twinned resistivity: R rises as the wire contracts
    let old = simulate(&scenario_from(
        ISOBARIC,
        &["simulation.sublayers=parallel", "load.force=5"],
    ))
    .expect("runs");
    let (c, h) = (old.samples[0], at(&old.samples, 600.0));
    assert!(h.stroke > 0.003 && h.resistance > 1.1 * c.resistance);
}

/// Two 150 µm × 100 mm Flexinol wires against each other at 3 % prestrain, each in its own oven: the
/// driven one is heated and cooled (0–600 s), then the antagonist is heated (600–900 s).
const PAIR: &str = common::flexinol_wire!(
    r#"prestrain = "3 %"
[load]
kind = "antagonist"
[drive]
kind = "temperature"
points = [[0, "20 degC"], ["300 s", "120 degC"], ["600 s", "20 degC"]]
[antagonist_drive]
kind = "temperature"
points = [[0, "20 degC"], ["600 s", "20 degC"], ["900 s", "120 degC"]]
[simulation]
duration = "900 s"
output_interval = "1 s"
rtol = 1e-9
atol_temperature = "1e-7 K"
"#
);

#[test]
fn a_stretched_cold_antagonist_detwins_keeps_its_strain_and_heating_recovers_it() {
    let sc = scenario_from(PAIR, &[] as &[&str]);
    let m = sc.material.clone();
    let out = simulate(&sc).expect("runs");
    let la = 0.1 / 1.03; // memorized length of each wire
    let ant_strain = |s: &Sample| (0.2 - s.length) / la - 1.0;
    // driven wire hot (austenite), antagonist cold and detwinned by the pull: ε = c(ξ) σ + ξ D(σ)
    let peak = at(&out.samples, 300.0);
    let (_, xi_a, sigma_a) = peak.antagonist.unwrap();
    assert!(peak.martensite_fraction < 1e-4);
    assert!(sigma_a > 200e6, "{sigma_a}");
    let expect = compliance(&m, xi_a) * sigma_a + xi_a * detwin(&m, sigma_a);
    assert!(
        (ant_strain(&peak) - expect).abs() < 1e-6,
        "antagonist ε = {} vs {expect}",
        ant_strain(&peak)
    );
    // driven wire cooled again: the pair goes slack and the antagonist keeps its detwinned strain
    let slack = at(&out.samples, 600.0);
    let (_, xi_s, sigma_s) = slack.antagonist.unwrap();
    assert!(sigma_s < 1e6, "{sigma_s}");
    let kept = ant_strain(&slack) - compliance(&m, xi_s) * sigma_s;
    assert!(
        (kept - xi_a * detwin(&m, sigma_a)).abs() < 2e-4,
        "kept {kept} vs ξ D(σ_peak) = {}",
        xi_a * detwin(&m, sigma_a)
    );
    assert!(kept > 0.035);
    // the parallel sublayers' martensite is elastic: after the same cycle the antagonist's strain is
    // that of its stress on the curve, with nothing kept
    let psc = scenario_from(PAIR, &["simulation.sublayers=parallel"]);
    let parallel = Constitutive::with_sublayers(&psc.material, Sublayers::Parallel);
    let old = simulate(&psc).expect("runs");
    let s = at(&old.samples, 600.0);
    let (_, xi_p, sigma_p) = s.antagonist.unwrap();
    assert!(
        (ant_strain(&s) - parallel.strain_at(sigma_p, xi_p)).abs() < 1e-6,
        "parallel: ε = {} at σ = {sigma_p}",
        ant_strain(&s)
    );
    // heating the antagonist recovers its strain: austenite at ε = σ/E_A
    let end = out.samples.last().unwrap();
    let (_, xi_e, sigma_e) = end.antagonist.unwrap();
    assert!(xi_e < 1e-3);
    assert!(
        (ant_strain(end) - compliance(&m, xi_e) * sigma_e - xi_e * 0.05).abs() < 1e-4,
        "antagonist ε = {} at σ = {sigma_e}",
        ant_strain(end)
    );
    assert!(ant_strain(end) < 0.01);
}

#[test]
fn the_temperature_drive_reads_kelvin_units_and_a_csv_file() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("oven.csv");
    std::fs::write(
        &csv,
        "time_s, temperature\n0, 293.15\n600 s, 120 degC\n1200, 20 degC\n",
    )
    .unwrap();
    let text = ISOBARIC.replace(
        "points = [[0, \"20 degC\"], [\"600 s\", \"120 degC\"], [\"1200 s\", \"20 degC\"]]",
        &format!("file = \"{}\"", csv.display()),
    );
    let from_csv = scenario_from(&text, &[] as &[&str]);
    let from_points = scenario_from(ISOBARIC, &[] as &[&str]);
    assert_eq!(from_csv.drive, from_points.drive);
    assert!(matches!(
        from_points.supply.source,
        smasim::model::drive::Source::Temperature
    ));
    // numbers are kelvin, strings carry their unit
    let k = scenario_from(
        ISOBARIC,
        &["drive.points=[[0, 293.15], [\"10 min\", \"248 degF\"], [1200, 293.15]]"],
    );
    let points = |d: &Drive| match d {
        Drive::Table { points } => points.clone(),
        other => panic!("not a table: {other:?}"),
    };
    let (a, b) = (points(&k.drive), points(&from_points.drive));
    assert_eq!(a.len(), 3);
    for (p, q) in a.iter().zip(&b) {
        assert!(
            (p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < 1e-9,
            "{p:?} vs {q:?}"
        );
    }
    assert!((b[1].1 - (120.0 + C0)).abs() < 1e-12);
}

#[test]
fn bad_temperature_drives_exit_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let cases: Vec<(String, &str)> = vec![
        (
            ISOBARIC.replace("[\"600 s\", \"120 degC\"]", "[\"600 s\", \"1 A\"]"),
            "drive.points",
        ),
        (
            ISOBARIC.replace("[\"600 s\", \"120 degC\"]", "[\"600 s\", \"-300 degC\"]"),
            "absolute zero",
        ),
        (
            ISOBARIC.replace(
                "[\"600 s\", \"120 degC\"]",
                "[\"500 s\", \"120 degC\"], [\"400 s\", \"20 degC\"]",
            ),
            "strictly increasing",
        ),
        (
            ISOBARIC.replace(
                "kind = \"temperature\"\n",
                "kind = \"temperature\"\nfile = \"x.csv\"\n",
            ),
            "not both",
        ),
        (
            ISOBARIC.replace(
                "points = [[0, \"20 degC\"], [\"600 s\", \"120 degC\"], [\"1200 s\", \"20 degC\"]]",
                "",
            ),
            "drive.points",
        ),
        (
            ISOBARIC.replace(
                "kind = \"temperature\"\n",
                "kind = \"temperature\"\ncurrent = \"1 A\"\n",
            ),
            "drive.current",
        ),
        (
            ISOBARIC.replace(
                "points = [[0, \"20 degC\"], [\"600 s\", \"120 degC\"], [\"1200 s\", \"20 degC\"]]",
                &format!("file = \"{}\"", write("bad.csv", "0, 20 degC\n10, hot\n")),
            ),
            "row 2",
        ),
        (
            ISOBARIC.replace("[material]\n", "[material]\nplateau_modulus = \"0 GPa\"\n"),
            "material.plateau_modulus",
        ),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let path = write(&format!("case{i}.toml"), text);
        let out = smasim(&[
            "simulate",
            &path,
            "--no-plots",
            "--out",
            &dir.path().join("o").display().to_string(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "case {i}: {err}");
        assert!(
            err.contains(needle),
            "case {i}: expected `{needle}` in: {err}"
        );
        assert!(!err.contains("panicked"), "case {i}: {err}");
    }
}

#[test]
fn strain_at_inverts_the_stress_of_both_sublayer_laws() {
    // series: ε = (1 − ξ) σ/E_A + ξ ε_M(σ), with ε_M the trilinear curve inverted by hand; parallel:
    // the strain whose stress (1 − ξ) σ_A + ξ σ_M is σ again
    let m = flexinol();
    let (ea, em, sy, et, el) = (
        m.austenite_modulus,
        m.martensite_modulus,
        m.detwinning_stress,
        m.plateau_modulus,
        m.transformation_strain,
    );
    let eps_m = |s: f64| {
        if s <= sy {
            s / em
        } else if s <= sy + et * el {
            sy / em + (s - sy) / et
        } else {
            sy / em + el + (s - sy - et * el) / m.detwinned_modulus
        }
    };
    let series = Constitutive::with_sublayers(&m, Sublayers::Series);
    let parallel = Constitutive::with_sublayers(&m, Sublayers::Parallel);
    for sigma in [20e6, 100e6, 200e6, 400e6] {
        for xi in [0.0, 0.1, 0.4, 0.8, 1.0] {
            let expect = (1.0 - xi) * sigma / ea + xi * eps_m(sigma);
            let eps = series.strain_at(sigma, xi);
            assert!(
                (eps - expect).abs() < 1e-12,
                "series σ = {sigma}, ξ = {xi}: {eps} vs {expect}"
            );
            let back = parallel.stress(parallel.strain_at(sigma, xi), xi).stress;
            assert!(
                (back - sigma).abs() < 1e-6 * sigma,
                "parallel σ = {sigma}, ξ = {xi}: {back}"
            );
        }
    }
}
