//! Comparison actuators (PHYSICS §6): McKibben closed forms and the Bridgestone calibration,
//! and finiteness of every output.

use smasim::model::comparison::mckibben::MAGIC_ANGLE;
use smasim::model::comparison::{Comparable, McKibben};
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
fn every_returned_number_is_finite() {
    let mut all: Vec<Box<dyn Comparable>> =
        vec![Box::new(McKibben::bridgestone()), Box::new(ideal())];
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
