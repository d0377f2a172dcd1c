//! Reference tests of the physics and the integrator against closed forms and hand calculations.
mod common;

use common::*;
use smasim::model::actuator::ActuatorSpec;
use smasim::model::constitutive::Constitutive;
use smasim::model::drive::Drive;
use smasim::model::geometry::{Geometry, Memory, Woven};
use smasim::model::load::Load;
use smasim::model::phase::{Kinetics, KineticsKind, IKUTA_KAPPA};
use smasim::model::thermal::{Cooling, Fluid};
use smasim::scenario::{LumpedThermal, Scenario};
use smasim::sim::{simulate, simulate_with};
use smasim_core::test_models::{constant_coefficient_wire, FirstOrder};
use std::f64::consts::PI;

const AMB: f64 = 293.15;

#[test]
fn thermal_closed_form_lgh97_eq3_pulse() {
    let (sc, wire) = constant_coefficient_wire(
        Drive::Pulse {
            current: 0.8,
            width: 0.05,
            start: 0.0,
        },
        0.5,
    );
    // C = ρ_e/(ρ c_p s²) = 1e-6/(6450 · 837 · (π 1e-8/4)²) by hand
    assert!((wire.c - 3003.4).abs() < 1.0, "C = {}", wire.c);
    let out = simulate(&sc).unwrap();
    let mut worst: f64 = 0.0;
    for s in &out.samples {
        let exact = wire.pulse(0.8, 0.05, s.time);
        let rel = (s.temperature - exact).abs() / (exact - AMB).abs().max(1e-300);
        if s.time > 0.0 {
            worst = worst.max(rel);
        }
    }
    assert!(worst < 1e-9, "worst relative error of T − T∞: {worst:e}");
    assert_eq!(out.samples.len(), 501);
}

#[test]
fn thermal_closed_form_with_entered_constants() {
    let (mut sc, _) = constant_coefficient_wire(Drive::Constant { current: 1.0 }, 2.0);
    sc.environment.lumped = Some(LumpedThermal {
        c: 0.66 * 4500.0,
        a: 1.1,
    });
    // a test of the integrator against eq. 3, far beyond any physical temperature
    sc.simulation.max_temperature = 1e6;
    let out = simulate(&sc).unwrap();
    let entered = FirstOrder {
        ambient: AMB,
        c: 2970.0,
        a: 1.1,
    };
    for s in out.samples.iter().skip(1) {
        let exact = entered.heating(1.0, s.time);
        assert!(
            ((s.temperature - exact) / (exact - AMB)).abs() < 1e-9,
            "t = {}",
            s.time
        );
    }
}

#[test]
fn energy_is_conserved_with_latent_heat_and_antagonist() {
    let cases = vec![
        scenario(
            prototype(),
            Load::Antagonist,
            Drive::Pulse {
                current: 6.0,
                width: 0.05,
                start: 0.01,
            },
            1.0,
        ),
        scenario(
            wire(150e-6, 0.1, 0.03),
            Load::Force { force: 1.0 },
            Drive::Pwm {
                current: 0.9,
                period: 0.2,
                duty: 0.4,
                count: Some(4),
                start: 0.0,
            },
            1.5,
        ),
        scenario(
            wire(100e-6, 0.1, 0.02),
            Load::Spring {
                stiffness: 200.0,
                preload: 0.3,
            },
            Drive::Table {
                points: vec![(0.0, 0.0), (0.2, 0.4), (0.5, 0.4), (0.6, 0.0)],
            },
            1.2,
        ),
    ];
    for (k, sc) in cases.into_iter().enumerate() {
        let out = simulate(&sc).unwrap();
        println!("case {k}: {:?}", out.summary);
        assert!(out.summary.energy_J > 0.0);
        assert!(
            out.summary.energy_balance_error < 1e-3,
            "balance error {}",
            out.summary.energy_balance_error
        );
        // the run transformed: latent heat mattered
        assert!(out.summary.min_martensite_fraction < 0.9);
    }
}

#[test]
fn fixed_steps_converge_at_fifth_order() {
    // smooth problem: constant current through the transformation (no drive discontinuity)
    let mut sc = scenario(
        wire(100e-6, 0.1, 0.02),
        Load::Force { force: 0.5 },
        Drive::Constant { current: 0.45 },
        0.4,
    );
    sc.simulation.output_interval = 0.4;
    // a linear martensite branch keeps SS smooth along the path (its kinks would cap the order at 1)
    sc.material.detwinning_stress = 1e9;
    // and a constant h: Churchill–Chu's Ra^(1/6) is not smooth at T = T∞
    sc.environment.cooling = Cooling::Constant(150.0);
    let reference = {
        let mut s = sc.clone();
        s.simulation.rtol = 1e-12;
        s.simulation.atol_temperature = 1e-10;
        simulate(&s).unwrap().samples.last().unwrap().temperature
    };
    let err = |h: f64| {
        (simulate_with(&sc, Some(h))
            .unwrap()
            .samples
            .last()
            .unwrap()
            .temperature
            - reference)
            .abs()
    };
    let e1 = err(0.0025);
    let e2 = err(0.00125);
    let e3 = err(0.000625);
    let p1 = (e1 / e2).log2();
    let p2 = (e2 / e3).log2();
    assert!(
        p1 > 4.0 && p1 < 7.0,
        "observed orders {p1}, {p2} (errors {e1:e} {e2:e} {e3:e})"
    );
    assert!(
        p2 > 4.0 && p2 < 7.0,
        "observed orders {p1}, {p2} (errors {e1:e} {e2:e} {e3:e})"
    );
}

#[test]
fn adaptive_error_falls_as_tolerance_tightens() {
    let sc0 = scenario(
        prototype(),
        Load::Antagonist,
        Drive::Pulse {
            current: 6.0,
            width: 0.05,
            start: 0.0,
        },
        0.5,
    );
    let run = |rtol: f64| {
        let mut s = sc0.clone();
        s.simulation.rtol = rtol;
        s.simulation.atol_temperature = rtol * 100.0;
        let out = simulate(&s).unwrap();
        (
            out.samples.iter().map(|x| x.stroke).collect::<Vec<_>>(),
            out.stats.steps,
        )
    };
    let (reference, _) = run(1e-12);
    let mut last = f64::INFINITY;
    let mut last_steps = 0;
    for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let (v, steps) = run(rtol);
        let e = v
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(e < last, "rtol {rtol}: error {e:e} not below {last:e}");
        assert!(steps >= last_steps);
        last = e;
        last_steps = steps;
    }
    assert!(last < 1e-9, "stroke error at rtol 1e-10: {last:e} m");
}

/// A wire under a dead weight (constant stress, so u = T − σ/C is a shifted temperature) heated
/// partly, cooled partly and heated again; returns the run, the samples at the two reversals and the
/// largest distance of ξ from the algebraic branches of PHYSICS §2 with return-point memory.
fn reversal_loop(
    kind: KineticsKind,
) -> (
    smasim::sim::Outcome,
    smasim::sim::Sample,
    smasim::sim::Sample,
    f64,
) {
    let d = 100e-6;
    let force = 0.5;
    let mut sc = scenario(
        wire(d, 0.1, 0.03),
        Load::Force { force },
        Drive::Table {
            points: vec![
                (0.0, 0.2),
                (1.2, 0.2),
                (1.2 + 1e-9, 0.0),
                (1.75, 0.0),
                (1.75 + 1e-9, 0.2),
                (3.0, 0.2),
            ],
        },
        3.0,
    );
    sc.simulation.kinetics = kind;
    sc.simulation.rtol = 1e-10;
    sc.simulation.atol_temperature = 1e-8;
    let out = simulate(&sc).unwrap();
    let sigma = force / (PI * d * d / 4.0);
    assert!(out
        .samples
        .iter()
        .all(|s| (s.stress - sigma).abs() < 1e-6 * sigma));
    let kin = Kinetics::new(kind, &sc.material);
    let u = |t: f64| t - sigma / sc.material.stress_slope_austenite;
    let at = |time: f64| {
        *out.samples
            .iter()
            .min_by(|a, b| (a.time - time).abs().total_cmp(&(b.time - time).abs()))
            .unwrap()
    };
    let (s0, r1, r2) = (out.samples[0], at(1.2), at(1.75));
    let (u0, ur1, ur2) = (u(s0.temperature), u(r1.temperature), u(r2.temperature));
    let (x0, xr1, xr2) = (
        s0.martensite_fraction,
        r1.martensite_fraction,
        r2.martensite_fraction,
    );
    let (fa, fm) = (
        |v: f64| kin.heating_branch(v),
        |v: f64| kin.cooling_branch(v),
    );
    let mut worst: f64 = 0.0;
    for s in &out.samples {
        let v = u(s.temperature);
        // return-point memory (PHYSICS §2): the cooling heads back to the start (u0, ξ0) and
        // the re-heat back to the first reversal (u_r1, ξ_r1), each a chord of its major branch,
        // after which the re-heat continues on the branch the first reversal interrupted
        let expect = if s.time <= 1.2 {
            kin.heating_from(u0, x0, v)
        } else if s.time <= 1.75 {
            x0 + (xr1 - x0) * (fm(v) - fm(u0)) / (fm(ur1) - fm(u0))
        } else if v < ur1 {
            xr1 + (xr2 - xr1) * (fa(v) - fa(ur1)) / (fa(ur2) - fa(ur1))
        } else {
            kin.heating_from(ur1, xr1, v)
        };
        worst = worst.max((s.martensite_fraction - expect).abs());
    }
    (out, r1, r2, worst)
}

#[test]
fn minor_loops_follow_the_reversal_anchored_branches() {
    let (out, r1, r2, worst) = reversal_loop(KineticsKind::Ikuta { kappa: IKUTA_KAPPA });
    assert!(
        r1.martensite_fraction < 0.9 && r1.martensite_fraction > 0.1,
        "partial heating: ξ = {}",
        r1.martensite_fraction
    );
    assert!(
        r2.martensite_fraction < 0.95 && r2.martensite_fraction > r1.martensite_fraction + 0.05,
        "partial cooling: ξ = {}",
        r2.martensite_fraction
    );
    assert!(worst < 1e-5, "rate form vs algebraic branches: {worst:e}");
    // continuity at a reversal: the largest jump between 1 ms samples is a small fraction of the loop
    let max_jump = out
        .samples
        .windows(2)
        .map(|w| (w[1].martensite_fraction - w[0].martensite_fraction).abs())
        .fold(0.0, f64::max);
    assert!(
        max_jump < 0.05,
        "largest step of ξ between samples {max_jump}"
    );
    // ξ stays put just after the heating→cooling reversal (the cooling branch is flat above M_s)
    let after = out.samples.iter().find(|s| s.time >= 1.25).unwrap();
    assert!((after.martensite_fraction - r1.martensite_fraction).abs() < 1e-4);
}

#[test]
fn held_fibre_recovery_stress_saturates_near_ca_times_t_minus_af() {
    // a blocked wire at 3 % prestrain could hold E_A ε = 510 MPa; heated to a steady 110 °C it stops near C_A (T − A_f)
    let mut sc = scenario(
        wire(100e-6, 0.1, 0.03),
        Load::Blocked,
        Drive::Constant { current: 0.0 },
        3.0,
    );
    sc.environment.cooling = Cooling::Constant(150.0);
    sc.material.emissivity = 0.0;
    let (c, a, _) = smasim::check::thermal_constants(&sc, &sc.actuator);
    // current for a steady 110 °C, austenite resistance (ρ_A = 1e-6 vs C computed with ρ_M: scale)
    let target = 90.0;
    let i = (target * a / c * 0.8).sqrt();
    sc.drive = Drive::Constant { current: i };
    let out = simulate(&sc).unwrap();
    let last = out.samples.last().unwrap();
    let t_c = last.temperature - 273.15;
    let shift = last.stress / sc.material.stress_slope_austenite;
    let af = sc.material.austenite_finish - 273.15;
    let as_ = sc.material.austenite_start - 273.15;
    assert!(t_c > af + 10.0, "steady temperature {t_c}");
    assert!(
        last.stress < 0.9 * 17e9 * 0.03,
        "stress {} MPa did not saturate",
        last.stress / 1e6
    );
    assert!(
        shift > t_c - af - 3.0 && shift < t_c - as_,
        "σ/C_A = {shift} K, T − A_f = {} K",
        t_c - af
    );
}

#[test]
fn churchill_chu_gives_the_quoted_coefficients() {
    let air = Fluid::Air.churchill_chu(363.15, AMB, 100e-6);
    assert!(air > 130.0 && air < 170.0, "air h = {air}");
    let water = Fluid::Water.churchill_chu(363.15, AMB, 100e-6);
    let oil = Fluid::Oil.churchill_chu(363.15, AMB, 100e-6);
    let rad = 4.0 * 0.4 * 5.67e-8 * 330f64.powi(3);
    let ratio_w = water / (air + rad);
    let ratio_o = oil / (air + rad);
    assert!(ratio_w > 25.0 && ratio_w < 60.0, "water/air {ratio_w}");
    assert!(ratio_o > 4.0 && ratio_o < 12.0, "oil/air {ratio_o}");
    // the physical a of a 100 µm fibre, ≈ 1.1 1/s (PHYSICS §1)
    let a = 4.0 * (air + rad) / (6450.0 * 837.0 * 1e-4);
    assert!(a > 1.0 && a < 1.3, "a = {a}");
}

#[test]
fn fig2_temperature_rises_of_a_100um_fibre() {
    // LGH97 Fig. 2: 50 ms pulses of 0.6 and 1.1 A, ρ_e = 1.0e-6 Ω·m, before latent heat: ≈ 53 K and ≈ 176 K
    for (i, paper) in [(0.6, 53.0), (1.1, 176.0)] {
        let mut sc = scenario(
            wire(100e-6, 0.1, 0.0),
            Load::Blocked,
            Drive::Pulse {
                current: i,
                width: 0.05,
                start: 0.0,
            },
            0.05,
        );
        sc.material.latent_heat = 0.0;
        sc.material.resistivity_austenite = 1e-6;
        sc.material.resistivity_martensite = 1e-6;
        let out = simulate(&sc).unwrap();
        let rise = out.summary.peak_temperature_C - 20.0;
        assert!(
            (rise - paper).abs() / paper < 0.05,
            "{i} A: ΔT = {rise} K vs the paper's {paper} K"
        );
    }
}

/// Hand-computed geometry of the paper's cases (PHYSICS §4, §8; arithmetic done on a calculator).
#[test]
fn paper_geometry_by_hand() {
    let law = Constitutive::new(&material());
    let case = |disks, notches, beta: f64, dn, t, length: f64, stroke, df| {
        let ns = (disks - 1) as f64;
        let gap = (length - disks as f64 * t) / ns;
        let w = Woven::new(
            df,
            disks,
            notches,
            beta.to_radians(),
            dn,
            t,
            gap,
            Memory::FreeStroke(stroke),
        )
        .unwrap();
        let spec = ActuatorSpec {
            geometry: Geometry::Woven(w),
            paths: 1,
            springs: None,
        };
        let m = spec.mechanics(&law, spec.geometry.rest_length(), 0.0);
        let Geometry::Woven(w) = &spec.geometry else {
            unreachable!()
        };
        (
            w.segment_length_at_gap(gap),
            m.kin.sin_alpha,
            m.kin.strain,
            m.force,
            spec.geometry.rest_length(),
        )
    };
    let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * b.abs();
    // prototype: d = 2 mm, c = 7.5 mm, l = √(4 + 56.25) = 7.76209 mm, sin α = 0.25766, d_A = 2 − 2.5/7 mm
    let (l, sa, e, f, len) = case(8, 6, 60.0, 15e-3, 2e-3, 30e-3, 2.5e-3, 100e-6);
    assert!(close(l, 7.762087e-3, 1e-6) && close(sa, 0.257663, 1e-5) && close(e, 0.010975, 1e-3));
    assert!(close(f, 4.5308, 1e-3) && close(len, 30e-3, 1e-12));
    // microgripper A: d = 3.25 mm, c = 6 sin 45° = 4.24264 mm, l = 5.34439 mm, gain 1.64443, ε = 0.8544 % (< 1 %)
    let (l, sa, e, f, _) = case(5, 4, 90.0, 6e-3, 0.0, 13e-3, 0.3e-3, 100e-6);
    assert!(
        close(l, 5.344390e-3, 1e-6) && close(1.0 / sa, 1.644428, 1e-5) && close(e, 0.008544, 1e-3)
    );
    assert!(f > 5.0 && close(f, 5.5496, 1e-3));
    // microgripper B: d = 6.5 mm, c = 5 sin 54° = 4.04508 mm, ε = 1.686 % (paper ≈ 1.7 %), F = 19.11 N (> 15 N)
    let (_, _, e, f, _) = case(3, 5, 108.0, 5e-3, 0.0, 13e-3, 0.3e-3, 100e-6);
    assert!(close(e, 0.016860, 1e-3) && close(f, 19.112, 1e-3));
    // muscle: d = (147 − 35·1.03)/34 = 3.26324 mm, c = 10.6066 mm, gain 3.4007, exact ε = 1.775 %, F = 33.45 N
    let (_, sa, e, f, _) = case(35, 24, 90.0, 15e-3, 1.03e-3, 147e-3, 25e-3, 100e-6);
    assert!(close(1.0 / sa, 3.400686, 1e-5) && close(e, 0.017751, 1e-3) && close(f, 33.4524, 1e-3));
    let (_, _, _, f200, _) = case(35, 24, 90.0, 15e-3, 1.03e-3, 147e-3, 25e-3, 200e-6);
    assert!(close(f200, 133.8095, 1e-3));
}

#[test]
fn woven_kinematic_derivatives_match_finite_differences() {
    let spec = prototype();
    let law = Constitutive::new(&material());
    for &xi in &[0.0, 0.3, 1.0] {
        for &len in &[29.0e-3, 30.0e-3, 31.5e-3] {
            let h = 1e-9;
            let m = spec.mechanics(&law, len, xi);
            let mp = spec.mechanics(&law, len + h, xi);
            let mm = spec.mechanics(&law, len - h, xi);
            let fd = (mp.force - mm.force) / (2.0 * h);
            assert!(
                (fd - m.dforce_dlength).abs() < 1e-4 * m.dforce_dlength.abs(),
                "dF/dL {fd} vs {}",
                m.dforce_dlength
            );
            let dx = 1e-6;
            let fx = (spec.mechanics(&law, len, (xi + dx).min(1.0)).force
                - spec.mechanics(&law, len, (xi - dx).max(0.0)).force)
                / ((xi + dx).min(1.0) - (xi - dx).max(0.0));
            assert!((fx - m.dforce_dxi).abs() < 1e-6 * m.dforce_dxi.abs().max(1e-9));
        }
    }
}

#[test]
fn a_negative_stiffness_load_with_several_equilibria_is_reported() {
    // 150 µm wire, 3 % prestrain: the martensite plateau (E_T s / l_A ≈ 150 N/m) is softer than a
    // −2000 N/m mechanism, the elastic branches (≈ 3700 and 3000 N/m) are stiffer: G(L) turns back
    let mut sc = scenario(
        wire(150e-6, 0.1, 0.03),
        Load::Spring {
            stiffness: -2000.0,
            preload: 1.2,
        },
        Drive::Off,
        0.1,
    );
    sc.material.martensite_modulus = 20.5e9;
    let err = simulate(&sc).unwrap_err();
    assert_eq!(err.exit_code(), 1);
    let msg = err.to_string();
    assert!(
        msg.contains("equilibria") && msg.contains("snap through"),
        "{msg}"
    );
    // the same mechanism with a positive stiffness has one equilibrium and runs
    sc.load = Load::Spring {
        stiffness: 2000.0,
        preload: 1.2,
    };
    assert!(simulate(&sc).is_ok());
}

#[test]
fn an_overload_is_a_lost_equilibrium_not_a_hidden_one() {
    let sc = scenario(
        wire(100e-6, 0.1, 0.02),
        Load::Force { force: 100.0 },
        Drive::Off,
        0.1,
    );
    let err = simulate(&sc).unwrap_err();
    assert_eq!(err.exit_code(), 1);
    assert!(err.to_string().contains("20 %"), "{err}");
}

#[test]
fn cell_preload_springs_balance_the_fibres_and_the_hot_actuator_contracts() {
    use smasim::model::load::CellSprings;
    let mut spec = prototype();
    // springs that push 3 N per cell at the rest gap, 200 N/m: ≈ 120 MPa in the fibres, on the
    // martensite plateau (below σ_y = 50 MPa the test material's E_M = E_A and nothing would move)
    spec.springs = Some(CellSprings {
        stiffness: 200.0,
        preload: 3.0,
    });
    let mut sc = scenario(
        spec.clone(),
        Load::None,
        Drive::Pulse {
            current: 7.0,
            width: 0.05,
            start: 0.0,
        },
        0.2,
    );
    sc.simulation.rtol = 1e-9;
    let out = simulate(&sc).unwrap();
    let law = Constitutive::new(&sc.material);
    let Geometry::Woven(w) = &spec.geometry else {
        unreachable!()
    };
    for s in [out.samples[0], *out.samples.last().unwrap()] {
        // at every instant the fibres' pull g σ equals the springs' push P + k (d_rest − d), no net force on the output
        let gap = w.gap(s.length);
        let push = 3.0 + 200.0 * (w.rest_gap - gap);
        let m = spec.mechanics(&law, s.length, s.martensite_fraction);
        let fibres = m.force + push;
        assert!(
            (fibres - push).abs() < 1e-6 * push && m.force.abs() < 1e-6,
            "fibres {fibres} vs springs {push}"
        );
        assert_eq!(s.force, 0.0);
    }
    // cold the springs stretch the fibres past the rest gap or hold them near it; hot they contract
    assert!(
        out.summary.max_stroke_m > 0.5e-3,
        "stroke {}",
        out.summary.max_stroke_m
    );
}

#[test]
fn tanaka_kinetics_follow_their_exponential_branches() {
    let (_, r1, _, worst) = reversal_loop(KineticsKind::Tanaka);
    assert!(
        r1.martensite_fraction < 0.95,
        "heating transformed: {}",
        r1.martensite_fraction
    );
    // Tanaka's branches have a kink at the start temperatures, so the tolerance is looser than Ikuta's
    assert!(worst < 1e-4, "rate form vs exponential branches: {worst:e}");
    // ξ = exp[a_A (A_s − u)] on the major heating branch: 1 % left at A_f (by construction of a_A)
    let m = material();
    let kin = Kinetics::new(KineticsKind::Tanaka, &m);
    assert!((kin.heating_branch(m.austenite_finish) - 0.01).abs() < 1e-12);
    assert!((kin.cooling_branch(m.martensite_finish) - 0.99).abs() < 1e-12);
}

/// A 150 µm wire on a bias spring with a mass: heated through the transformation by a pulse, then
/// ringing in its hot (austenite, linear) state.
fn ringing_wire(mass: f64, damping: f64) -> (Scenario, f64) {
    use smasim::model::load::Inertia;
    let mut sc = scenario(
        wire(150e-6, 0.1, 0.03),
        Load::Spring {
            stiffness: 200.0,
            preload: 4.0,
        },
        Drive::Pulse {
            current: 2.0,
            width: 0.06,
            start: 0.0,
        },
        0.2,
    );
    sc.inertia = Some(Inertia { mass, damping });
    sc.simulation.output_interval = 2e-5;
    sc.simulation.rtol = 1e-9;
    // hot stiffness by hand: n s E_A / l_A + k, l_A = 0.1 m / 1.03 (PHYSICS §4, wire)
    let s = PI * 150e-6 * 150e-6 / 4.0;
    let k = s * 17e9 / (0.1 / 1.03) + 200.0;
    (sc, k)
}

#[test]
fn a_mass_on_the_output_rings_at_the_hot_natural_frequency() {
    let m = 0.002;
    let (sc, k) = ringing_wire(m, 0.0);
    let out = simulate(&sc).unwrap();
    // stroke maxima after the transformation (hot, linear): their spacing is the period 2π √(M/k)
    let win: Vec<_> = out
        .samples
        .iter()
        .filter(|s| s.time > 0.1 && s.time < 0.2)
        .collect();

    assert!(
        win.iter()
            .all(|s| s.martensite_fraction < 1e-3 && s.strain > 0.0),
        "hot and taut while ringing"
    );
    let peaks: Vec<f64> = win
        .windows(3)
        .filter(|w| w[1].stroke > w[0].stroke && w[1].stroke >= w[2].stroke)
        .map(|w| w[1].time)
        .collect();
    assert!(peaks.len() >= 5, "{} peaks", peaks.len());
    let period = (peaks[peaks.len() - 1] - peaks[0]) / (peaks.len() - 1) as f64;
    let expect = 2.0 * PI * (m / k).sqrt();
    assert!(
        (period / expect - 1.0).abs() < 0.01,
        "period {period} s vs 2π√(M/k) = {expect} s"
    );
}

#[test]
fn a_light_damped_mass_converges_to_the_quasi_static_answer() {
    // critically damped, c = 2 √(k M): as M → 0 the output follows the balance and the run tends to
    // the quasi-static one (the heating history differs a little while the strain lags)
    let run = |m: f64| {
        let (mut sc, k) = ringing_wire(m, 0.0);
        sc.inertia.as_mut().unwrap().damping = 2.0 * (k * m).sqrt();
        let out = simulate(&sc).unwrap();
        assert!(out.summary.energy_balance_error < 1e-3);
        *out.samples.last().unwrap()
    };
    let (mut sc, _) = ringing_wire(1e-3, 0.0);
    sc.inertia = None;
    let q = *simulate(&sc).unwrap().samples.last().unwrap();
    let (d3, d4) = (run(1e-3), run(1e-4));
    for d in [d3, d4] {
        assert!(
            (d.stroke - q.stroke).abs() < 1e-3 * q.stroke.abs(),
            "stroke {} vs quasi-static {}",
            d.stroke,
            q.stroke
        );
    }
    let (e3, e4) = (
        (d3.temperature - q.temperature).abs(),
        (d4.temperature - q.temperature).abs(),
    );
    assert!(
        e3 < 0.5 && e4 < e3 / 3.0,
        "temperature gaps {e3} K (1 g), {e4} K (0.1 g)"
    );
}

#[test]
fn two_identical_hot_antagonists_pull_back_to_the_middle() {
    // LGH97 §4.2's pair with the antagonist driven too: once both are austenite the pair is symmetric
    // again, so the stroke is back at zero and both pull the hot force at the rest length
    let mut sc = scenario(
        prototype(),
        Load::Antagonist,
        Drive::Pulse {
            current: 8.0,
            width: 0.05,
            start: 0.0,
        },
        0.16,
    );
    sc.antagonist.as_mut().unwrap().drive = Drive::Pulse {
        current: 8.0,
        width: 0.05,
        start: 0.1,
    };
    let out = simulate(&sc).unwrap();
    let at = |t: f64| {
        *out.samples
            .iter()
            .min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs()))
            .unwrap()
    };
    let (one_hot, both_hot) = (at(0.09), at(0.16));
    assert!(
        one_hot.stroke > 1e-3,
        "the driven actuator contracts first: {}",
        one_hot.stroke
    );
    assert!(both_hot.martensite_fraction < 1e-3 && both_hot.antagonist.unwrap().1 < 1e-3);
    assert!(
        both_hot.stroke.abs() < 2e-6,
        "stroke {} with both hot",
        both_hot.stroke
    );
    // hand value: the prototype's hot pull at its rest length, 4.5308 N (PHYSICS §8)
    assert!(
        (both_hot.force - 4.5308).abs() < 5e-3,
        "force {}",
        both_hot.force
    );
}

#[test]
fn series_sublayers_follow_the_reuss_closed_form_and_stay_below_parallel() {
    use smasim::model::constitutive::Sublayers;
    let mut m = material();
    m.austenite_modulus = 35.9e9;
    m.martensite_modulus = 20.5e9;
    let series = Constitutive::with_sublayers(&m, Sublayers::Series);
    let parallel = Constitutive::with_sublayers(&m, Sublayers::Parallel);
    // both phases elastic (σ < σ_y): σ = ε / ((1 − ξ)/E_A + ξ/E_M), by hand 26.10 MPa at ε = 0.1 %, ξ = ½
    let s = series.stress(0.001, 0.5);
    assert!(
        (s.stress - 0.001 / (0.5 / 35.9e9 + 0.5 / 20.5e9)).abs() < 1e-6,
        "{}",
        s.stress
    );
    assert!((s.stress - 26.097e6).abs() < 0.01e6);
    for &xi in &[0.0, 0.2, 0.5, 0.8, 1.0] {
        for k in 1..200 {
            let eps = k as f64 * 3e-4;
            let (a, b) = (series.stress(eps, xi), parallel.stress(eps, xi));
            // the pure phases agree; mixtures are softer in series (Reuss ≤ Voigt)
            assert!(
                a.stress <= b.stress * (1.0 + 1e-12),
                "ε {eps} ξ {xi}: {} > {}",
                a.stress,
                b.stress
            );
            if xi == 0.0 || xi == 1.0 {
                assert!((a.stress - b.stress).abs() <= 1e-6 * b.stress.max(1.0));
            }
            // ε(σ) of the series law: (1 − ξ) σ/E_A + ξ ε_M(σ) returns the strain
            let back =
                (1.0 - xi) * a.stress / 35.9e9 + xi * parallel.martensite_strain_of(a.stress);
            assert!((back - eps).abs() < 1e-12, "ε {eps} ξ {xi}: back {back}");
            // derivatives against central differences, away from the kinks
            let h = 1e-9;
            let fd =
                (series.stress(eps + h, xi).stress - series.stress(eps - h, xi).stress) / (2.0 * h);
            let same_piece = (series.stress(eps + h, xi).dstress_dstrain
                - series.stress(eps - h, xi).dstress_dstrain)
                .abs()
                < 1.0;
            if same_piece {
                assert!(
                    (fd - a.dstress_dstrain).abs() < 1e-5 * a.dstress_dstrain,
                    "dσ/dε {fd} vs {}",
                    a.dstress_dstrain
                );
            }
            if xi > 0.0 && xi < 1.0 {
                let d = 1e-7;
                let (up, down) = (series.stress(eps, xi + d), series.stress(eps, xi - d));
                if (up.dstress_dstrain - down.dstress_dstrain).abs() < 1.0 {
                    let fx = (up.stress - down.stress) / (2.0 * d);
                    assert!(
                        (fx - a.dstress_dxi).abs() < 1e-5 * a.dstress_dxi.abs().max(1.0),
                        "dσ/dξ {fx} vs {}",
                        a.dstress_dxi
                    );
                }
            }
        }
    }
}

/// Regression (found by tests/robustness.rs): an antagonist pair that cannot be assembled, whose
/// admissible interval of lengths is empty, made the force balance panic in `f64::clamp`.
#[test]
fn an_antagonist_pair_with_no_admissible_length_is_an_error_not_a_panic() {
    let mut sc = scenario(prototype(), Load::Antagonist, Drive::Off, 0.1);
    // a 1 m wire prestrained 45 %: at any length of the prototype it is either beyond 20 % or slack-short
    sc.antagonist.as_mut().unwrap().actuator = wire(100e-6, 1.0, 0.45);
    let err = simulate(&sc).unwrap_err();
    assert_eq!(err.exit_code(), 1);
    assert!(err.to_string().contains("no admissible length"), "{err}");
}
