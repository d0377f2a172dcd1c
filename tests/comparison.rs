//! Comparison actuators (PHYSICS §6): McKibben closed forms and the Bridgestone calibration,
//! the solenoid's 1/(g + g0)² law, saturation cap, L/R and work, and finiteness of every output.

use smasim::model::comparison::mckibben::MAGIC_ANGLE;
use smasim::model::comparison::{simpson, Comparable, McKibben, Solenoid, MU0};
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// An ideal muscle (t_k = 0, η = 1): Ø15 × 147 mm at 38°, 4 bar.
fn ideal() -> McKibben {
    McKibben::from_rest(0.147, 0.015, 38f64.to_radians(), 4.0e5).unwrap()
}

#[test]
fn mckibben_force_matches_both_closed_forms_at_chosen_angles() {
    let m = ideal();
    let (b, n, p) = (m.thread_length, m.turns, m.pressure);
    let d0 = b / (n * PI);
    for deg in [20.0f64, 30.0, 38.0, 45.0] {
        let th = deg.to_radians();
        let c2 = th.cos() * th.cos();
        let by_b = p * b * b * (3.0 * c2 - 1.0) / (4.0 * PI * n * n);
        let by_d0 = PI * d0 * d0 * p / 4.0 * (3.0 * c2 - 1.0);
        assert!(rel(by_b, by_d0) < 1e-12, "{deg}°: the two forms disagree");
        assert!(rel(m.force_at_angle(th), by_b) < 1e-12, "{deg}°");
        assert!(rel(m.ideal_force(th, p), by_d0) < 1e-12, "{deg}°");
    }
    // Zero pull at acos(1/√3) = 54.7356°.
    let magic = (1.0 / 3f64.sqrt()).acos();
    assert!((magic.to_degrees() - 54.7356).abs() < 1e-4);
    assert!((MAGIC_ANGLE - magic).abs() < 1e-15);
    let scale = PI * d0 * d0 * p / 4.0;
    assert!(m.force_at_angle(magic).abs() < 1e-12 * scale);
    assert!((m.zero_force_angle() - magic).abs() < 1e-15);
    // Past it the ideal model pushes (signed), the trait clamps the pull at zero.
    assert!(m.force_at_angle(60f64.to_radians()) < 0.0);
    assert_eq!(m.force_at_travel(m.max_contraction() + 1e-3), 0.0);
}

#[test]
fn mckibben_geometry_by_hand() {
    let m = ideal();
    // b = L0/cos θ0 = 0.147/cos 38° = 0.186546 m; n = b sin θ0/(π D_r) = 2.43717 turns.
    let b = 0.147 / 38f64.to_radians().cos();
    assert!(rel(m.thread_length, b) < 1e-12);
    assert!((b - 0.186_546).abs() < 1e-6);
    assert!((m.turns - 2.437_17).abs() < 1e-5);
    assert!(rel(m.rest_length(), 0.147) < 1e-12);
    assert!(rel(m.rest_diameter(), 0.015) < 1e-12);
    // D0 = D_r / sin θ0 = 0.015/0.615661 = 24.364 mm.
    assert!((m.d0() - 0.024_364).abs() < 1e-6);
    // 25 mm contraction: L = 0.122 m, cos θ = 0.122/b, θ = 49.16°; D = b sin θ/(n π).
    let th = m.angle_at_contraction(0.025);
    assert!(rel(th.cos(), 0.122 / b) < 1e-12);
    assert!((th.to_degrees() - 49.16).abs() < 0.01);
    assert!(rel(m.length_at_angle(th), 0.122) < 1e-12);
    assert!(rel(m.diameter_at_angle(th), b * th.sin() / (m.turns * PI)) < 1e-12);
    // Ideal pull there: 186.5 N × (3 · 0.4277 − 1) ≈ 52.8 N (the ideal over-prediction of 50 N).
    assert!((m.force_at_contraction(0.025) - 52.80).abs() < 0.01);
    // Free contraction to 54.74°: L0 − b/√3 = 147 − 107.70 = 39.30 mm.
    assert!((m.max_contraction() - (0.147 - b / 3f64.sqrt())).abs() < 1e-12);
    assert!((m.max_contraction() - 0.039_298).abs() < 1e-6);
}

#[test]
fn mckibben_thick_wall_correction_by_hand() {
    let mut m = ideal();
    m.wall_thickness = 1.0e-3;
    m.efficiency = 0.9;
    let (p, t, d0) = (m.pressure, 1.0e-3, m.d0());
    let th = 38f64.to_radians();
    let s = th.sin();
    let hand = 0.9
        * (PI * d0 * d0 * p / 4.0 * (3.0 * th.cos().powi(2) - 1.0)
            + PI * p * (d0 * t * (2.0 * s - 1.0 / s) - t * t));
    assert!(rel(m.force_at_angle(th), hand) < 1e-12);
    // Below 45° the wall lowers the pull; the zero moves past 54.74°.
    assert!(m.force_at_angle(th) < 0.9 * ideal().force_at_angle(th));
    let z = m.zero_force_angle();
    assert!(z > MAGIC_ANGLE);
    assert!(m.force_at_angle(z).abs() < 1e-9);
}

#[test]
fn bridgestone_preset_within_its_stated_calibration() {
    let m = McKibben::bridgestone();
    assert!(rel(m.rest_length(), 0.147) < 1e-12);
    assert!(rel(m.rest_diameter(), 0.015) < 1e-12);
    assert_eq!(m.pressure, 4.0e5);
    // ≈ 50 N at 4 bar and 25 mm: stated residual < 0.01 %.
    let f25 = m.force_at_contraction(0.025);
    assert!(rel(f25, 50.0) < 1e-4, "F(25 mm) = {f25}");
    // 260 N maximum: zero contraction at the fitted rated pressure (8.086 bar).
    assert!(
        rel(m.rated_max_force(), 260.0) < 1e-3,
        "{}",
        m.rated_max_force()
    );
    // ... and at 4 bar it is the stated 128.6 N, far from 260 N.
    assert!((m.max_force() - 128.6).abs() < 0.05, "{}", m.max_force());
    // Stated: zero pull at 56.1°, 43.0 mm; mass ≈ 17.0 g; rise ≈ 51 ms.
    assert!((m.zero_force_angle().to_degrees() - 56.13).abs() < 0.01);
    assert!((m.max_contraction() - 0.0430).abs() < 1e-4);
    assert!((m.mass() - 0.0170).abs() < 1e-4, "{}", m.mass());
    assert!((m.rise_time().unwrap() - 0.0514).abs() < 1e-3);
    // The trait's stroke is the free contraction and the pull falls to zero there.
    assert!(m.force_at_travel(m.stroke()).abs() < 1e-9);
}

#[test]
fn mckibben_scaling_keeps_the_angle_and_scales_force_with_area_and_pressure() {
    let m = McKibben::bridgestone();
    let same = m.scaled(0.147, 0.015, 4.0e5).unwrap();
    assert!(
        rel(
            same.force_at_contraction(0.025),
            m.force_at_contraction(0.025)
        ) < 1e-12
    );
    assert!(rel(same.mass(), m.mass()) < 1e-12);
    // Geometric similarity ×2 at the same pressure: force ×4, strokes ×2, mass ×8 (fittings, wall).
    let big = m.scaled(0.294, 0.030, 4.0e5).unwrap();
    assert!(rel(big.max_force(), 4.0 * m.max_force()) < 1e-12);
    assert!(rel(big.max_contraction(), 2.0 * m.max_contraction()) < 1e-9);
    assert!(rel(big.mass(), 8.0 * m.mass()) < 1e-12);
    // Half the pressure: half the force.
    let low = m.scaled(0.147, 0.015, 2.0e5).unwrap();
    assert!(rel(low.max_force(), 0.5 * m.max_force()) < 1e-12);
    assert!(m.scaled(0.147, -0.015, 4.0e5).is_err());
    assert!(McKibben::from_rest(0.147, 0.015, 60f64.to_radians(), 4.0e5).is_err());
}

#[test]
fn solenoid_force_follows_inverse_square_of_gap_plus_fringe() {
    let s = Solenoid::microgripper();
    let (ni, g0) = (s.ampere_turns(), s.fringe_gap);
    assert!((ni - 166.0).abs() < 1e-12);
    // Ratio at two unsaturated gaps equals the squared ratio of (g + g0).
    let (g1, g2) = (0.3e-3, 0.15e-3);
    let ratio = s.force(g2, s.current) / s.force(g1, s.current);
    let expect = ((g1 + g0) / (g2 + g0)).powi(2);
    assert!(rel(ratio, expect) < 1e-12, "{ratio} vs {expect}");
    // Hand value at 0.3 mm: μ0 = 1.25664e-6 H/m, A_p = π (1.5e-3)² = 7.06858e-6 m², (NI)² = 27556 A²,
    // (g + g0)² = (0.35e-3)² = 1.225e-7 m²:
    // F = 1.25664e-6 × 7.06858e-6 × 27556 / (2 × 1.225e-7) = 2.44775e-7 / 2.45e-7 = 0.99908 N.
    let hand: f64 = 1.25664e-6 * 7.06858e-6 * 27556.0 / (2.0 * 1.225e-7);
    assert!((hand - 0.999_08).abs() < 1e-4);
    let f = s.force(0.3e-3, s.current);
    assert!(rel(f, hand) < 1e-4, "{f} vs {hand}");
    assert!(
        rel(
            f,
            MU0 * s.plunger_area() * ni * ni / (2.0 * (0.3e-3 + g0).powi(2))
        ) < 1e-12
    );
    // Travel: x = 0 is the open gap (the start), force rises as it closes.
    assert_eq!(s.force_at_travel(0.0), f);
    assert!(s.force_at_travel(0.1e-3) > f);
}

#[test]
fn solenoid_saturation_cap() {
    let s = Solenoid::microgripper();
    // Cap B_sat² A_p/(2 μ0) = 1.6² × 7.06858e-6 / (2 × 1.25664e-6) = 7.2003 N.
    let cap = 1.6 * 1.6 * 7.06858e-6 / (2.0 * 1.25664e-6);
    assert!(rel(s.saturation_force(), cap) < 1e-4);
    // At g → 0 the unsaturated law would give (0.35/0.05)² × 0.999 ≈ 49 N: the cap holds instead.
    assert!(s.unsaturated_force(0.0, s.current) > 40.0);
    assert!(rel(s.force(0.0, s.current), s.saturation_force()) < 1e-15);
    assert!(rel(s.force_at_travel(s.stroke), s.saturation_force()) < 1e-15);
    // The cap starts where μ0 N i/(g + g0) = B_sat: g_s = 1.2566e-6 × 166/1.6 − 0.05e-3 = 0.0804 mm.
    let gs = s.saturation_gap(s.current);
    assert!((gs - 0.080_38e-3).abs() < 1e-8, "{gs}");
    assert!(rel(s.unsaturated_force(gs, s.current), s.saturation_force()) < 1e-12);
    assert!(s.force(gs * 0.5, s.current) == s.saturation_force());
    assert!(s.force(gs * 1.5, s.current) < s.saturation_force());
}

#[test]
fn solenoid_resistance_inductance_and_time_constant_by_hand() {
    let s = Solenoid::microgripper();
    // R = ρ N l_mt/a_w = 1.72e-8 × 630 × π × 4.25e-3 / (π (0.05e-3)²) = 18.42 Ω.
    let r = 1.72e-8 * 630.0 * (PI * 4.25e-3) / (PI * 0.05e-3 * 0.05e-3);
    assert!(rel(s.resistance(), r) < 1e-12);
    assert!((r - 18.42).abs() < 0.01);
    // L at the open gap = μ0 N² A_p/(S + g0) = 1.25664e-6 × 396900 × 7.06858e-6 / 0.35e-3 = 10.07 mH.
    let l = 1.25664e-6 * 396_900.0 * 7.06858e-6 / 0.35e-3;
    assert!(rel(s.inductance(s.stroke), l) < 1e-5);
    // L/R = 10.07 mH / 18.42 Ω = 0.5468 ms; rise 2.2 L/R = 1.203 ms.
    assert!(rel(s.time_constant(), l / r) < 1e-5);
    assert!((l / r - 0.5468e-3).abs() < 1e-7);
    assert!(rel(s.rise_time().unwrap(), 2.2 * l / r) < 1e-5);
    // Copper loss i² R with i = 166/630 A: 1.278 W.
    let i = 166.0 / 630.0;
    assert!(rel(s.input_power().unwrap(), i * i * r) < 1e-12);
    assert!((i * i * r - 1.278).abs() < 1e-3);
    // Stated mass ≈ 2.38 g.
    assert!((s.mass() - 2.38e-3).abs() < 0.01e-3, "{}", s.mass());
    assert!(s.window_fill() < 0.61 && s.window_fill() > 0.59);
}

#[test]
fn trait_work_equals_closed_form_integral() {
    // Unsaturated: W = (μ0 A_p (NI)²/2) [1/g0 − 1/(S + g0)].
    let mut s = Solenoid::microgripper();
    s.saturation_flux_density = 1e6;
    let k = MU0 * s.plunger_area() * s.ampere_turns().powi(2) / 2.0;
    let w = k * (1.0 / s.fringe_gap - 1.0 / (s.stroke + s.fringe_gap));
    assert!(rel(s.work(), w) < 1e-5, "{} vs {w}", s.work());
    assert!(rel(s.work_exact(), w) < 1e-12);
    // Saturated (the preset): the kink at g_s costs the Simpson rule a little accuracy.
    let s = Solenoid::microgripper();
    assert!(
        rel(s.work(), s.work_exact()) < 1e-3,
        "{} vs {}",
        s.work(),
        s.work_exact()
    );
    // Simpson itself is exact on a cubic.
    let cubic = simpson(|x| x * x * x - 2.0 * x, 0.0, 2.0, 200);
    assert!((cubic - 0.0).abs() < 1e-12);
}

#[test]
fn solenoid_scaling_rules() {
    let s = Solenoid::microgripper();
    let same = s.scaled(6.0e-3, 13.0e-3).unwrap();
    assert_eq!(same.turns, s.turns);
    assert!(rel(same.force_at_travel(0.0), s.force_at_travel(0.0)) < 1e-12);
    // ×2 in both: plunger D/2, N ×4 at the same current, gaps ×2, so F ∝ D² (NI)²/g² gives ×16.
    let big = s.scaled(12.0e-3, 26.0e-3).unwrap();
    assert!(rel(big.plunger_diameter, 6.0e-3) < 1e-12);
    assert_eq!(big.turns, 4 * s.turns);
    assert_eq!(big.current, s.current);
    assert!(rel(big.current_density(), s.current_density()) < 1e-12);
    assert!(rel(big.force_at_travel(0.0), 16.0 * s.force_at_travel(0.0)) < 1e-9);
    assert!(s.scaled(0.0, 13.0e-3).is_err());
}

#[test]
fn every_returned_number_is_finite() {
    let mut all: Vec<Box<dyn Comparable>> = vec![
        Box::new(McKibben::bridgestone()),
        Box::new(ideal()),
        Box::new(Solenoid::microgripper()),
    ];
    for (d, l) in [(3.0e-3, 8.0e-3), (10.0e-3, 13.0e-3), (20.0e-3, 40.0e-3)] {
        all.push(Box::new(Solenoid::microgripper().scaled(d, l).unwrap()));
    }
    for (l, d, p) in [(0.05, 0.006, 3.0e5), (0.3, 0.03, 6.0e5)] {
        all.push(Box::new(McKibben::bridgestone().scaled(l, d, p).unwrap()));
    }
    for a in &all {
        assert!(["sma", "solenoid", "mckibben"].contains(&a.kind()));
        assert!(!a.name().is_empty());
        let nums = [
            a.stroke(),
            a.mass(),
            a.work(),
            a.rise_time().unwrap(),
            a.input_power().unwrap(),
            a.input_energy().unwrap(),
        ];
        for v in nums {
            assert!(v.is_finite() && v >= 0.0, "{}: {v}", a.name());
        }
        assert!(a.work() > 0.0 && a.stroke() > 0.0 && a.rise_time().unwrap() > 0.0);
        let c = a.curve(51);
        assert_eq!(c.len(), 51);
        assert_eq!(c[0].0, 0.0);
        assert!(rel(c[50].0, a.stroke()) < 1e-12);
        for (x, f) in c {
            assert!(
                x.is_finite() && f.is_finite() && f >= 0.0,
                "{}: F({x}) = {f}",
                a.name()
            );
        }
    }
}
