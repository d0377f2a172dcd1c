//! Property tests: under random drives and random valid scenarios the trace stays finite and ξ in [0, 1].
mod common;

use common::*;
use proptest::prelude::*;
use smasim::model::actuator::ActuatorSpec;
use smasim::model::drive::Drive;
use smasim::model::geometry::{Geometry, Memory, Woven};
use smasim::model::load::Load;
use smasim::model::thermal::{Cooling, Fluid};
use smasim::sim::simulate;

fn drive_strategy(scale: f64) -> impl Strategy<Value = Drive> {
    prop_oneof![
        (0.0..2.0f64).prop_map(move |i| Drive::Constant { current: i * scale }),
        (0.0..3.0f64, 0.001..0.2f64, 0.0..0.1f64).prop_map(move |(i, w, s)| Drive::Pulse {
            current: i * scale,
            width: w,
            start: s
        }),
        (0.0..3.0f64, 0.01..0.1f64, 0.05..1.0f64, 1u32..6).prop_map(move |(i, p, d, n)| {
            Drive::Pwm {
                current: i * scale,
                period: p,
                duty: d,
                count: Some(n),
                start: 0.0,
            }
        }),
        proptest::collection::vec((0.001..0.1f64, -0.5..3.0f64), 1..6).prop_map(move |steps| {
            let mut t = 0.0;
            let points = steps
                .into_iter()
                .map(|(dt, i)| {
                    t += dt;
                    (t, i * scale)
                })
                .collect();
            Drive::Table { points }
        }),
    ]
}

fn actuator_strategy() -> impl Strategy<Value = (ActuatorSpec, f64)> {
    prop_oneof![
        (25e-6..510e-6f64, 0.02..0.3f64, 0.0..0.05f64).prop_map(|(d, l, e)| {
            let spec = wire(d, l, e);
            // current scale for a ≈ 100 K steady rise: i ∝ d^1.5
            (spec, 0.25 * (d / 1e-4).powf(1.5))
        }),
        (
            2u32..10,
            2u32..12,
            30.0..170.0f64,
            5e-3..20e-3f64,
            0.5e-3..4e-3f64,
            0.0..0.02f64
        )
            .prop_filter_map("buildable weave", |(disks, notches, beta, dn, gap, e)| {
                let w = Woven::new(
                    100e-6,
                    disks,
                    notches,
                    beta.to_radians(),
                    dn,
                    0.5e-3,
                    gap,
                    Memory::Prestrain(e),
                )
                .ok()?;
                let paths = 2 * notches;
                Some((
                    ActuatorSpec {
                        geometry: Geometry::Woven(w),
                        paths,
                        springs: None,
                    },
                    0.25 * paths as f64,
                ))
            }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, .. ProptestConfig::default() })]
    #[test]
    fn traces_stay_finite_and_fraction_bounded(
        (spec, scale) in actuator_strategy(),
        load_kind in 0usize..5,
        load_frac in 0.05..0.6f64,
        medium in 0usize..3,
        series in proptest::bool::ANY,
        drive in drive_strategy(1.0),
    ) {
        let drive = match drive {
            Drive::Constant { current } => Drive::Constant { current: current * scale },
            Drive::Pulse { current, width, start } => Drive::Pulse { current: current * scale, width, start },
            Drive::Pwm { current, period, duty, count, start } => Drive::Pwm { current: current * scale, period, duty, count, start },
            Drive::Table { points } => Drive::Table { points: points.into_iter().map(|(t, i)| (t, i * scale)).collect() },
            Drive::Off => Drive::Off,
        };
        // loads scaled to the actuator's cold strength at 100 MPa
        let cap = spec.geometry.kinematics(spec.geometry.rest_length()).force_factor * 100e6;
        let load = match load_kind {
            0 => Load::None,
            1 => Load::Force { force: load_frac * cap },
            2 => Load::Spring { stiffness: load_frac * cap / spec.geometry.rest_length() * 10.0, preload: load_frac * cap },
            3 => Load::Antagonist,
            _ => Load::Blocked,
        };
        let mut sc = scenario(spec, load, drive, 0.4);
        sc.environment.cooling = [Cooling::Natural(Fluid::Air), Cooling::Natural(Fluid::Water), Cooling::Constant(300.0)][medium].clone();
        sc.simulation.output_interval = 2e-3;
        if series {
            sc.simulation.sublayers = smasim::model::constitutive::Sublayers::Series;
        }
        // a drawn drive may overheat a thin fibre: the run then stops at simulation.max_temperature
        // with its reason (exit 1), which is an answer, not a failure of the engine
        let out = match simulate(&sc) {
            Ok(out) => out,
            Err(smasim::Error::Stopped { limit, message }) if limit.to_string() == "simulation.max_temperature" && message.contains("simulation.max_temperature") => return Ok(()),
            Err(e) => panic!("a valid scenario simulates: {e}"),
        };
        for s in &out.samples {
            prop_assert!((0.0..=1.0).contains(&s.martensite_fraction));
            for v in [s.time, s.current, s.voltage, s.power, s.temperature, s.stress, s.strain, s.force, s.length, s.stroke, s.resistance] {
                prop_assert!(v.is_finite(), "non-finite value in {:?}", s);
            }
            prop_assert!(s.temperature > 200.0, "temperature {} K", s.temperature);
        }
        prop_assert!(out.summary.energy_balance_error < 1e-3, "energy balance {}", out.summary.energy_balance_error);
    }
}
