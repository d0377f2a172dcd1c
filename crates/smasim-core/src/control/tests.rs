//! The power-averaged PWM plant against closed forms, and `--tune` on it against the hand gains.

use super::*;
use crate::model::actuator::ActuatorSpec;
use crate::model::constitutive::Sublayers;
use crate::model::geometry::{Geometry, Memory, Wire};
use crate::model::load::Load;
use crate::model::material::Material;
use crate::model::thermal::{Cooling, Fluid};
use crate::scenario::{Environment, LumpedThermal, SimulationSettings};

const C0: f64 = ZERO_CELSIUS;

/// The flexinol-lt preset (data/materials/flexinol-lt.toml) in SI.
fn flexinol_lt() -> Material {
    let mut m = Material::blank("flexinol-lt");
    for (f, v) in [
        ("density", 6450.0),
        ("specific_heat", 450.0),
        ("latent_heat", 24.2e3),
        ("resistivity_martensite", 80e-8),
        ("resistivity_austenite", 82e-8),
        ("resistivity_temperature_coefficient", 2.0e-4),
        ("resistivity_temperature_coefficient_martensite", 3.0e-4),
        ("resistivity_reference_temperature", C0 + 20.0),
        ("austenite_start", C0 + 66.03),
        ("austenite_finish", C0 + 89.37),
        ("martensite_start", C0 + 67.67),
        ("martensite_finish", C0 + 44.33),
        ("stress_slope_austenite", 10.33e6),
        ("stress_slope_martensite", 9.375e6),
        ("stress_slope_austenite_finish", 6.661e6),
        ("stress_slope_martensite_start", 6.25e6),
        ("austenite_modulus", 35.9e9),
        ("martensite_modulus", 20.5e9),
        ("detwinning_stress", 50e6),
        ("plateau_modulus", 0.83e9),
        ("transformation_strain", 0.04),
        ("detwinned_modulus", 16.8e9),
        ("emissivity", 0.4),
        ("thermal_conductivity", 18.0),
        ("transformation_strain_max", 0.041),
        ("orientation_stress", 16e6),
        ("reference_stress", 0.0),
        ("resistivity_detwinned", 93e-8),
    ] {
        *m.field_mut(f).expect("a material field") = v;
    }
    m.validate().expect("the preset is valid");
    m
}

fn wire(diameter: f64, length: f64, prestrain: f64) -> ActuatorSpec {
    ActuatorSpec {
        geometry: Geometry::Wire(
            Wire::new(diameter, 1, length, Memory::Prestrain(prestrain)).unwrap(),
        ),
        paths: 1,
        springs: None,
    }
}

/// A lumped first-order thermal plant, dT/dt = C i² − a (T − T∞) [LGH97 eq. 2–4]: a blocked
/// 250 µm × 100 mm wire whose transformation lies far above any temperature reached (it stays
/// martensite, no latent heat), so its resistance is constant.
fn lumped(c: f64, a: f64, duration: f64) -> Scenario {
    let mut m = flexinol_lt();
    m.latent_heat = 0.0;
    for (f, t) in [
        ("martensite_finish", 560.0),
        ("martensite_start", 570.0),
        ("austenite_start", 580.0),
        ("austenite_finish", 590.0),
    ] {
        *m.field_mut(f).unwrap() = C0 + t;
    }
    Scenario {
        name: "lumped".into(),
        material: m,
        actuator: wire(250e-6, 0.1, 0.03),
        environment: Environment {
            ambient: C0 + 20.0,
            cooling: Cooling::Natural(Fluid::Air),
            lumped: Some(LumpedThermal { c, a }),
        },
        load: Load::Blocked,
        inertia: None,
        antagonist: None,
        drive: Drive::Off,
        supply: Supply::default(),
        simulation: SimulationSettings {
            duration,
            output_interval: 0.01,
            ..SimulationSettings::default()
        },
    }
}

/// PID on the lumped plant's temperature with duty output: a step from 20 to 60 °C at 0.1 s.
fn temperature_loop(rate: f64, carrier: f64, max_current: f64) -> ControlSpec {
    let mut spec = ControlSpec::new(
        Law::Pid(Pid {
            kp: 0.2,
            ki: 0.5,
            kd: 0.0,
            anti_windup: true,
        }),
        Measure::Temperature,
        Profile::Step {
            initial: C0 + 20.0,
            value: C0 + 60.0,
            at: 0.1,
        },
        rate,
        Output::Duty { carrier },
    );
    spec.max_current = max_current;
    spec
}

#[test]
fn the_averaged_drive_carries_the_pulse_trains_mean_power() {
    // at fixed R the train of duty d delivers d I_on² R on average, I_on = min(I, I_max) for a
    // current source and min(V/(R_s + R), I_max) for a supply V behind R_s; the averaged drive
    // must deliver exactly that as a constant, and the train (integrated over one tick of whole
    // periods) too
    let sc = lumped(3000.0, 1.14, 1.0);
    let (rate, carrier) = (100.0, 1000.0);
    let tick = 1.0 / rate;
    // (PWM amplitude: a current or a supply voltage, source resistance, current limit)
    let sources: [(Option<f64>, f64, f64); 4] = [
        (None, 0.0, 0.15),
        (Some(2.0), 3.0, f64::INFINITY),
        (Some(2.0), 0.0, f64::INFINITY),
        // the limit binds: 2 V / (3 Ω + R) is above 0.05 A
        (Some(2.0), 3.0, 0.05),
    ];
    for (volts, rs, i_max) in sources {
        let mut spec = temperature_loop(rate, carrier, i_max);
        spec.pwm_voltage = volts;
        spec.source_resistance = rs;
        let supply = spec.supply();
        for d in [0.2, 0.5, 0.83] {
            let mut mean = Vec::new();
            let mut r_seen = Vec::new();
            for plant in [Plant::Full, Plant::PowerAveraged] {
                let mut sim = Simulation::new(&sc).unwrap();
                sim.set_supply(0, supply).unwrap();
                let s0 = sim.sample().unwrap();
                apply(&mut sim, &spec, plant, &supply, 0, d, 0.0).unwrap();
                sim.advance_to(tick).unwrap();
                let s1 = sim.sample().unwrap();
                if plant == Plant::PowerAveraged {
                    // a constant drive: the power at the tick is the mean itself
                    mean.push(s1.power);
                }
                mean.push((s1.energy_in - s0.energy_in) / tick);
                r_seen.extend([s0.resistance, s1.resistance]);
            }
            let r = r_seen[0];
            assert!(
                r_seen.iter().all(|&x| (x - r).abs() <= 1e-12 * r),
                "the lumped plant's resistance is fixed: {r_seen:?}"
            );
            let i_on = match volts {
                None => i_max,
                Some(v) => (v / (rs + r)).min(i_max),
            };
            let want = d * i_on * i_on * r;
            for p in &mean {
                assert!(
                    (p / want - 1.0).abs() < 1e-6,
                    "{volts:?} V, R_s {rs} Ω, I_max {i_max} A, d = {d}: mean power {p} W, closed form {want} W"
                );
            }
        }
    }
}

#[test]
fn a_first_order_plant_under_the_train_and_under_its_average_follows_the_closed_forms() {
    // dT/dt = C i² − a (T − T∞) from T∞: under the constant √d I, x(t) = d K (1 − e^(−a t)) with
    // K = C I²/a; under the square wave (on for d P of each period P), at the period starts
    // x_n = x* (1 − qⁿ), q = e^(−a P), with the periodic state's minimum
    // x* = K (1 − e^(−a d P)) e^(−a (1 − d) P) / (1 − q). The two differ at the period starts by
    // (d K − x*)(1 − qⁿ), within the ripple C I² d (1 − d) P ≤ C I² / (4 f_c)
    let (c, a, i, d) = (3000.0, 1.14, 0.15, 0.5);
    let carrier = 100.0;
    let period = 1.0 / carrier;
    let sc = lumped(c, a, 6.0);
    let k = c * i * i / a;
    let q = (-a * period).exp();
    let x_star = k * (1.0 - (-a * d * period).exp()) * (-a * (1.0 - d) * period).exp() / (1.0 - q);
    let ripple = c * i * i * d * (1.0 - d) * period;
    assert!(d * k - x_star > 0.0 && d * k - x_star < ripple);
    assert!(ripple <= c * i * i / (4.0 * carrier));
    let spec = temperature_loop(10.0, carrier, i);
    let supply = spec.supply();
    let mut full = Simulation::new(&sc).unwrap();
    full.set_drive(
        0,
        Drive::Pwm {
            current: i,
            period,
            duty: d,
            count: None,
            start: 0.0,
        },
    )
    .unwrap();
    let mut avg = Simulation::new(&sc).unwrap();
    apply(&mut avg, &spec, Plant::PowerAveraged, &supply, 0, d, 0.0).unwrap();
    let t_inf = sc.environment.ambient;
    for n in [25u32, 100, 600] {
        let t = n as f64 * period;
        full.advance_to(t).unwrap();
        avg.advance_to(t).unwrap();
        let xf = full.sample().unwrap().temperature - t_inf;
        let xa = avg.sample().unwrap().temperature - t_inf;
        let want_f = x_star * (1.0 - q.powi(n as i32));
        let want_a = d * k * (1.0 - (-a * t).exp());
        assert!(
            (xf - want_f).abs() < 1e-3,
            "n = {n}: train {xf} K, closed form {want_f} K"
        );
        assert!(
            (xa - want_a).abs() < 1e-3,
            "n = {n}: average {xa} K, closed form {want_a} K"
        );
        assert!((xa - xf).abs() <= ripple, "n = {n}: {xa} − {xf} K");
    }
}

#[test]
fn closed_loops_on_the_train_and_on_its_average_agree_within_the_ripple() {
    // the same PID on the lumped plant's temperature, driven by 1 kHz pulses of 0.15 A or by
    // their power average: at every tick the temperatures differ by less than the open loop's
    // offset at a period start, (d K − x*) ≤ C I² d (1 − d)/(2 f_c) ≤ C I²/(8 f_c) (the closed
    // forms above, to first order in a/f_c), which the feedback only reduces
    let (c, a, i, carrier) = (3000.0, 1.14, 0.15, 1000.0);
    let sc = lumped(c, a, 3.0);
    let spec = temperature_loop(100.0, carrier, i);
    let full = run_on(&sc, &spec, Plant::Full).unwrap();
    let avg = run_on(&sc, &spec, Plant::PowerAveraged).unwrap();
    assert_eq!(full.records.len(), avg.records.len());
    let bound = c * i * i / (8.0 * carrier);
    let worst = full
        .records
        .iter()
        .zip(&avg.records)
        .map(|(f, g)| (f.truth - g.truth).abs())
        .fold(0.0, f64::max);
    assert!(worst <= bound, "{worst} K apart, ripple bound {bound} K");
    // the loop did move the plant: it reached the set-point
    let last = full.records.last().unwrap();
    assert!(
        (last.truth - (C0 + 60.0)).abs() < 0.5,
        "{}",
        last.truth - C0
    );
    // and the averaged plant takes fewer steps (no edge is a breakpoint)
    assert!(avg.outcome.stats.steps * 2 < full.outcome.stats.steps);
}

/// After examples/wire-pwm-pid.toml (the library's defaults elsewhere), over its first 2 s (the
/// 4 mm step): a 250 µm × 250 mm Flexinol LT wire under 5 N, 5 V pulses at 1 kHz, PID on the
/// stroke at 200 Hz with the example's gains.
fn wire_pwm_pid() -> (Scenario, ControlSpec) {
    let sc = Scenario {
        name: "wire-pwm-pid".into(),
        material: flexinol_lt(),
        actuator: wire(250e-6, 0.25, 0.035),
        environment: Environment {
            ambient: C0 + 20.0,
            cooling: Cooling::Natural(Fluid::Air),
            lumped: None,
        },
        load: Load::Force { force: 5.0 },
        inertia: None,
        antagonist: None,
        drive: Drive::Off,
        supply: Supply::default(),
        simulation: SimulationSettings {
            duration: 2.0,
            output_interval: 5e-3,
            sublayers: Sublayers::Series,
            ..SimulationSettings::default()
        },
    };
    let mut spec = ControlSpec::new(
        Law::Pid(Pid {
            kp: 800.0,
            ki: 300.0,
            kd: 0.0,
            anti_windup: true,
        }),
        Measure::Stroke,
        Profile::Table {
            points: vec![(0.0, 0.0), (0.2, 0.0), (0.25, 4e-3)],
        },
        200.0,
        Output::Duty { carrier: 1000.0 },
    );
    spec.pwm_voltage = Some(5.0);
    spec.max_temperature = C0 + 100.0;
    (sc, spec)
}

#[test]
fn gains_tuned_on_the_averaged_plant_beat_the_hand_gains_on_the_pwm_plant() {
    let (sc, spec) = wire_pwm_pid();
    let dt = 1.0 / spec.rate;
    let iae = |out: &ClosedLoop| {
        out.records
            .iter()
            .map(|r| (r.setpoint - r.truth).abs() * dt)
            .sum::<f64>()
    };
    let hand = iae(&run(&sc, &spec).unwrap());
    let (tuned, carried) = tune_and_run(&sc, &spec, 3).unwrap();
    assert_eq!(tuned.searched_on, Plant::PowerAveraged);
    // the reported IAE is the PWM plant's at the chosen gains, and the run the tuner hands back
    // (the one `simulate --tune` reports) is a fresh run of the PWM plant at them, tick for tick
    let mut at = spec.clone();
    at.kind = Law::Pid(tuned.pid);
    let fresh = run(&sc, &at).unwrap();
    let full = iae(&fresh);
    assert_eq!(tuned.iae, full);
    assert_eq!(carried.records, fresh.records);
    assert_eq!(carried.outcome.samples.len(), fresh.outcome.samples.len());
    assert!(
        full <= hand,
        "tuned {:?}: IAE {full} m·s on the PWM plant, the hand gains' {hand} m·s",
        tuned.pid
    );
}

#[test]
fn gains_on_the_upper_edge_of_the_box_are_named() {
    use crate::fit::Bound;
    let at = |kp: f64, ki: f64, kd: f64| Tuned {
        pid: Pid {
            kp,
            ki,
            kd,
            anti_windup: true,
        },
        iae: 1.0,
        searched_on: Plant::Full,
        search_iae: 1.0,
        bounds: [
            Bound::new(0.0, 5e3),
            Bound::new(0.0, 1.25e4),
            Bound::new(0.0, 2e3),
        ],
        evaluations: 1,
        converged: true,
    };
    assert_eq!(at(5e3, 1.25e4, 0.0).on_upper_edge(), ["kp", "ki"]);
    assert_eq!(at(4.99e3, 1.0e4, 2e3).on_upper_edge(), ["kd"]);
    assert!(at(4.99e3, 1.0e4, 0.0).on_upper_edge().is_empty());
    assert!(at(4.99e3, 1.0e4, 0.0).edge_warning().is_none());
    let w = at(5e3, 0.0, 0.0).edge_warning().unwrap();
    assert!(w.contains("kp ended on the search box's upper edge"), "{w}");
}
