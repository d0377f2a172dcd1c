//! The clockless isobaric evaluation (`smasim::isobaric::strain_path`, what `fit isobaric` evaluates)
//! against the same rig integrated in time by `simulate` with the temperature prescribed: every law,
//! both kinetic laws, full cycles and nested minor loops (the return-point memory's wiping-out).

use smasim::calibrate::{self, Curve};
use smasim::config::Config;
use smasim::model::constitutive::Sublayers;
use smasim::model::phase::KineticsKind;
use smasim::scenario::Scenario;
use smasim_core::test_models::orientation_strain;

fn rig(preset: &str) -> Scenario {
    let cfg = Config::from_str("rig", &calibrate::rig_config_text(preset), None).unwrap();
    calibrate::isobaric_rig(&cfg.build().unwrap().scenario).unwrap()
}

/// Piecewise-linear temperature path through the corners (°C), `per` points per leg.
fn path(corners: &[f64], per: usize) -> Vec<f64> {
    let mut t = vec![corners[0] + 273.15];
    for w in corners.windows(2) {
        for i in 1..=per {
            t.push(273.15 + w[0] + (w[1] - w[0]) * i as f64 / per as f64);
        }
    }
    t
}

/// Largest |ε_clockless − ε_integrated| over a path.
fn misfit(sc: &Scenario, stress: f64, temperature: &[f64]) -> f64 {
    let c = Curve {
        file: 0,
        stress,
        temperature: temperature.to_vec(),
        strain: vec![0.0; temperature.len()],
    };
    let a = calibrate::isobaric_model(sc, &c).unwrap();
    let b = calibrate::isobaric_model_integrated(sc, &c).unwrap();
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The rig integrates at rtol 1e-8 and the integrated ξ is steered back at each reversal: the two
/// agree to 5e-6 strain (most cases to 1e-7), a twentieth of the 1e-4 strain noise of measured
/// isobaric data, and far below the 1e-3…4e-2 strain the cycles span.
const AGREE: f64 = 5e-6;

#[test]
fn the_clockless_path_equals_the_integrated_rig_on_every_law() {
    let full = path(&[-10.0, 130.0, -10.0], 60);
    // heat into the band, cool part-way, re-heat past the first reversal (the inner loop closes and
    // the outer branch continues), cool to martensite, then a minor loop from the cold side
    let nested = path(
        &[-10.0, 80.0, 60.0, 75.0, 50.0, 130.0, 40.0, 70.0, 20.0],
        25,
    );
    let mut failed = Vec::new();
    for preset in ["flexinol-lt", "flexinol-datasheet", "lgh97"] {
        for sublayers in [
            Sublayers::Transformation,
            Sublayers::Parallel,
            Sublayers::Series,
        ] {
            for kinetics in [KineticsKind::Ikuta { kappa: 4.4 }, KineticsKind::Tanaka] {
                let mut sc = rig(preset);
                sc.simulation.sublayers = sublayers;
                sc.simulation.kinetics = kinetics;
                for stress in [50e6, 200e6] {
                    for (name, p) in [("full", &full), ("nested", &nested)] {
                        let d = misfit(&sc, stress, p);
                        if d.is_nan() || d >= AGREE {
                            failed.push(format!(
                                "{preset} {sublayers:?} {kinetics:?} at {} MPa, {name} path: {d:e}",
                                stress / 1e6
                            ));
                        }
                    }
                }
            }
        }
    }
    assert!(
        failed.is_empty(),
        "the clockless and integrated strains differ:\n{}",
        failed.join("\n")
    );
}

#[test]
fn the_path_moves_the_strain_the_way_a_loaded_wire_moves() {
    // independent of either implementation: under 150 MPa the cold wire is longer than the hot one
    // by about H(σ) (the preset's H_sat (1 − e^(−σ/σ_H)) ≈ 4 %), and the cooling return comes back
    // to the start (a full cycle closes)
    let sc = rig("flexinol-lt");
    let t = path(&[-10.0, 130.0, -10.0], 100);
    let e = smasim::isobaric::strain_path(
        &sc.material,
        sc.simulation.kinetics,
        sc.simulation.sublayers,
        150e6,
        &t,
    )
    .unwrap();
    let hot = e[100];
    let h = orientation_strain(&sc.material, 150e6);
    let stroke = e[0] - hot;
    assert!(
        (stroke - h).abs() < 0.1 * h,
        "stroke {stroke} against H(σ) {h}"
    );
    assert!((e[0] - e[200]).abs() < 1e-4 * h, "{} vs {}", e[0], e[200]);
}

#[test]
fn bad_paths_are_refused() {
    let sc = rig("flexinol-lt");
    let m = &sc.material;
    let (k, s) = (sc.simulation.kinetics, sc.simulation.sublayers);
    assert!(smasim::isobaric::strain_path(m, k, s, 0.0, &[300.0]).is_err());
    assert!(smasim::isobaric::strain_path(m, k, s, 1e8, &[300.0, f64::NAN]).is_err());
    assert!(smasim::isobaric::strain_path(m, k, s, 1e8, &[])
        .unwrap()
        .is_empty());
}
