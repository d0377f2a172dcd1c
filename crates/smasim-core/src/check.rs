//! Derived quantities of a scenario (what `smasim check` prints) and its physical warnings.

use crate::constants::HOT_WARNING_TEMPERATURE;
use crate::error::Result;
use crate::model::actuator::ActuatorSpec;
use crate::model::constitutive::Constitutive;
use crate::model::drive::Drive;
use crate::model::geometry::Geometry;
use crate::model::thermal::{lumped_constants, ZERO_CELSIUS};
use crate::scenario::Scenario;
use crate::sim::System;

pub use crate::constants::{LONG_LIFE_STRAIN, LONG_LIFE_STRESS, THERMAL_REFERENCE_TEMPERATURE};

/// Recommended current through one Flexinol wire in still air at room temperature, by diameter
/// (m, A): Dynalloy, "Technical Characteristics of Flexinol Actuator Wires", F1140 Rev I.2,
/// physical-properties table ("approximate current for 1 second contraction"; the same figures
/// are repeated in the distributors' tables, e.g. the 100 µm wire's 180–200 mA). It is the current
/// at which a wire in still air contracts in about a second without overheating; a shorter pulse may
/// carry more, and water or oil cool better.
pub const RATED_CURRENT: [(f64, f64); 12] = [
    (25e-6, 0.045),
    (38e-6, 0.055),
    (50e-6, 0.085),
    (76e-6, 0.150),
    (100e-6, 0.200),
    (127e-6, 0.320),
    (150e-6, 0.410),
    (200e-6, 0.660),
    (250e-6, 1.050),
    (300e-6, 1.500),
    (375e-6, 2.250),
    (510e-6, 4.000),
];

/// The still-air rated current of a wire of diameter `d` (m), A, interpolated linearly in diameter
/// between the entries of [`RATED_CURRENT`]; None outside the catalogue's 25–510 µm.
pub fn rated_current(d: f64) -> Option<f64> {
    let t = &RATED_CURRENT;
    let tol = 1e-12;
    if !(d >= t[0].0 * (1.0 - tol) && d <= t[t.len() - 1].0 * (1.0 + tol)) {
        return None;
    }
    let d = d.clamp(t[0].0, t[t.len() - 1].0);
    let k = t.partition_point(|p| p.0 < d).clamp(1, t.len() - 1);
    let ((d0, i0), (d1, i1)) = (t[k - 1], t[k]);
    Some(i0 + (i1 - i0) * (d - d0) / (d1 - d0))
}

/// The current per fibre that heats like the drive's for the rating: the peak of a constant current,
/// a pulse or a table, the RMS I √duty of a pulse train, A.
pub fn rating_current(drive: &Drive, paths: u32) -> f64 {
    let i = match drive {
        Drive::Pwm { current, duty, .. } => current.abs() * duty.sqrt(),
        other => peak_current(other),
    };
    i / paths as f64
}

/// A warning when the drive's current per fibre exceeds the still-air rating of its diameter,
/// saying by how much; `who` names the actuator ("" for the main one, " of the antagonist").
pub fn rated_current_warning(drive: &Drive, spec: &ActuatorSpec, who: &str) -> Option<String> {
    let d = spec.geometry.fiber_diameter();
    let rated = rated_current(d)?;
    let i = rating_current(drive, spec.paths);
    if i <= rated * (1.0 + 1e-9) {
        return None;
    }
    let what = match drive {
        Drive::Pwm { .. } => "the RMS current per fibre",
        _ => "the current per fibre",
    };
    let note = match drive {
        Drive::Pulse { width, .. } if *width < 1.0 => format!(
            "; a {:.0} ms pulse may carry more than the 1 s rating if the peak temperature stays safe",
            width * 1e3
        ),
        _ => String::new(),
    };
    Some(format!(
        "{what}{who}, {:.0} mA, exceeds the {:.0} mA recommended for a {:.0} µm wire in still air by {:.0} % ({:.2}×; Dynalloy's 1 s contraction current){note}",
        i * 1e3,
        rated * 1e3,
        d * 1e6,
        (i / rated - 1.0) * 100.0,
        i / rated
    ))
}

/// Derived quantities of one scenario, SI.
#[allow(non_snake_case)]
#[derive(Debug, Clone, serde::Serialize)]
pub struct CheckReport {
    pub name: String,
    pub kind: &'static str,
    pub fiber_count: u32,
    /// One fibre of one cell at rest, m.
    pub fiber_length_m: f64,
    pub total_fiber_length_m: f64,
    pub memorized_fiber_length_m: f64,
    pub sin_alpha: f64,
    /// Displacement gain Δd/Δl = 1/sin α at rest (LGH97 eq. 7).
    pub gain: f64,
    pub length_m: f64,
    pub memorized_length_m: f64,
    /// Extension of the rest state beyond the memorized length (the free stroke), m.
    pub free_stroke_m: f64,
    pub prestrain: f64,
    pub fiber_mass_kg: f64,
    pub paths: u32,
    pub fibers_per_path: f64,
    /// Cold (martensite, ambient) terminal resistance at rest, Ω.
    pub resistance_ohm: f64,
    /// Hot (austenite) terminal resistance at rest, Ω.
    pub resistance_hot_ohm: f64,
    /// C = R/(ρ c_p V) of one fibre, K/(A²·s) (LGH97 eq. 4).
    pub thermal_C: f64,
    /// a = h A/(ρ c_p V) at a 90 °C surface in the configured medium, radiation included, 1/s.
    pub thermal_a: f64,
    pub time_constant_s: f64,
    /// h at a 90 °C surface (radiation included), W/(m²·K); None when thermal_C and thermal_a
    /// replace the physical heat transfer.
    pub heat_transfer_W_per_m2K: Option<f64>,
    /// Speed of the cross-flow over the fibres, m/s, and its Reynolds number at a 90 °C surface
    /// (None in a still fluid or with a given h).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flow_speed_m_per_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flow_reynolds: Option<f64>,
    /// With clamped ends: the characteristic length L_c = √(k d/4h) at the h above, m, and the share
    /// 2 L_c/L of the stroke the cold ends take, about (PHYSICS §1.9).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_length_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_stroke_loss: Option<f64>,
    /// Peak terminal current of the drive, A, and C i²/a for its fibre current, K.
    pub drive_peak_current_A: f64,
    /// Still-air recommended current of one fibre of this diameter, A (None outside 25–510 µm).
    pub rated_current_per_fiber_A: Option<f64>,
    /// The drive's current per fibre compared with it (peak, RMS for a pulse train), A.
    pub rating_current_per_fiber_A: f64,
    pub steady_rise_K: f64,
    /// Temperature rise the drive can reach before latent heat (steady for a constant current, the end
    /// of a single pulse, the end of a pulse train's last on-time), K.
    pub drive_rise_K: f64,
    /// Fibre stress at rest, cold (ξ = 1) and hot (ξ = 0), Pa.
    pub cold_stress_Pa: f64,
    pub hot_stress_Pa: f64,
    /// Hot fibre stress against the load, Pa (None if there is no hot equilibrium).
    pub hot_loaded_stress_Pa: Option<f64>,
    /// Pull at the rest length, cold and hot, N.
    pub cold_force_N: f64,
    pub hot_force_N: f64,
    /// Length at t = 0 against the load (cold equilibrium), m.
    pub initial_length_m: f64,
    /// Fibre strain at t = 0 against the load (at `initial_length_m`; the prestrain is the strain at
    /// the rest length), –.
    pub initial_strain: f64,
    pub warnings: Vec<String>,
}

/// Peak terminal current of a drive, A.
pub fn peak_current(drive: &Drive) -> f64 {
    match drive {
        Drive::Off => 0.0,
        Drive::Constant { current } | Drive::Pulse { current, .. } | Drive::Pwm { current, .. } => {
            current.abs()
        }
        Drive::Table { points } => points.iter().map(|p| p.1.abs()).fold(0.0, f64::max),
    }
}

/// Peak of a first-order response dT/dt = C i² − a (T − T∞) to a pulse train from T∞, as a share of
/// C i²/a: at the end of the n-th on-time t_on = D T, (1 − e^{−a t_on}) (1 − qⁿ)/(1 − q) with
/// q = e^{−a T} (LGH97 eq. 3 summed over the periods), n the pulses that start within `span` (all
/// of `count`, or every period when it is unbounded).
pub fn pwm_peak_factor(a: f64, period: f64, duty: f64, count: Option<u32>, span: f64) -> f64 {
    let on = 1.0 - (-a * duty * period).exp();
    if !(span > 0.0 && period > 0.0) || on <= 0.0 {
        return 0.0;
    }
    let in_span = (span / period).ceil();
    let n = count.map_or(in_span, |c| (c as f64).min(in_span));
    let q = (-a * period).exp();
    if q >= 1.0 {
        return on * n;
    }
    on * (1.0 - q.powf(n)) / (1.0 - q)
}

/// C and a of one fibre segment at rest, cold (martensite at the ambient, stretched to its rest
/// strain; h at a 90 °C surface), by [`lumped_constants`] (LGH97 eq. 4, PHYSICS §1), and that h.
pub fn thermal_constants(sc: &Scenario, spec: &ActuatorSpec) -> (f64, f64, f64) {
    let m = &sc.material;
    if let Some(l) = sc.environment.lumped {
        return (l.c, l.a, f64::NAN);
    }
    let strain = spec.geometry.kinematics(spec.geometry.rest_length()).strain;
    let env = &sc.environment;
    let d = spec.geometry.fiber_diameter();
    let h = env
        .cooling
        .effective_h(THERMAL_REFERENCE_TEMPERATURE, env.ambient, d, m.emissivity);
    let rho_e = m.resistivity(1.0, env.ambient);
    let (c, a) = lumped_constants(rho_e, h, m.density, m.specific_heat, d, strain);
    (c, a, h)
}

/// Computes every derived quantity and warning of a scenario.
pub fn check(sc: &Scenario) -> Result<CheckReport> {
    let spec = &sc.actuator;
    let g = &spec.geometry;
    let m = &sc.material;
    let law = Constitutive::with_sublayers(m, sc.simulation.sublayers);
    let rest = g.rest_length();
    let kin = g.kinematics(rest);
    let cold = spec.mechanics(&law, rest, 1.0);
    let hot = spec.mechanics(&law, rest, 0.0);
    let strain = kin.strain;
    let (c, a, h) = thermal_constants(sc, spec);
    let flow = sc
        .environment
        .cooling
        .flow()
        .filter(|_| sc.environment.lumped.is_none());
    let r_cold =
        spec.terminal_resistance(spec.fiber_resistance(m, 1.0, sc.environment.ambient, strain));
    let (drive, i_peak, rise, reachable) = heating(sc, c, a, r_cold);
    let r_hot =
        spec.terminal_resistance(spec.fiber_resistance(m, 0.0, sc.environment.ambient, strain));
    let (initial_length, hot_loaded) = loaded_start(sc)?;
    let seg_len = match g {
        Geometry::Woven(w) => w.segment_length_at_gap(w.rest_gap),
        Geometry::Wire(w) => w.rest_length,
    };
    let mut warnings = stress_warnings(sc, hot.stress, hot_loaded, strain);
    warnings.extend(drive_warnings(sc, &drive, i_peak, reachable));
    warnings.extend(thermal_warnings(sc, h));
    // the ends' reach into a clamped wire, √(k d/4h) [PHYSICS §1.9]
    let lc = (matches!(sc.simulation.ends, crate::scenario::Ends::Clamped { .. }) && h.is_finite())
        .then(|| (m.thermal_conductivity * g.fiber_diameter() / (4.0 * h)).sqrt());
    Ok(CheckReport {
        name: sc.name.clone(),
        kind: match g {
            Geometry::Woven(_) => "woven",
            Geometry::Wire(_) => "wire",
        },
        fiber_count: g.fiber_count(),
        fiber_length_m: seg_len,
        total_fiber_length_m: seg_len * g.fiber_count() as f64,
        memorized_fiber_length_m: g.memorized_fiber_length(),
        sin_alpha: kin.sin_alpha,
        gain: 1.0 / kin.sin_alpha,
        length_m: rest,
        memorized_length_m: g.memorized_length(),
        free_stroke_m: rest - g.memorized_length(),
        prestrain: strain,
        fiber_mass_kg: g.fiber_mass(m.density),
        paths: spec.paths,
        fibers_per_path: spec.fibers_per_path(),
        resistance_ohm: r_cold,
        resistance_hot_ohm: r_hot,
        thermal_C: c,
        thermal_a: a,
        time_constant_s: 1.0 / a,
        heat_transfer_W_per_m2K: h.is_finite().then_some(h),
        flow_speed_m_per_s: flow.map(|f| f.1),
        flow_reynolds: flow.map(|(fluid, v)| {
            fluid.reynolds(
                THERMAL_REFERENCE_TEMPERATURE,
                sc.environment.ambient,
                g.fiber_diameter(),
                v,
            )
        }),
        end_length_m: lc,
        end_stroke_loss: lc.map(|l| 2.0 * l / g.memorized_length()),
        drive_peak_current_A: i_peak,
        rated_current_per_fiber_A: rated_current(g.fiber_diameter()),
        rating_current_per_fiber_A: rating_current(&drive, spec.paths),
        steady_rise_K: rise,
        drive_rise_K: reachable,
        cold_stress_Pa: cold.stress,
        hot_stress_Pa: hot.stress,
        hot_loaded_stress_Pa: hot_loaded,
        cold_force_N: cold.force,
        hot_force_N: hot.force,
        initial_length_m: initial_length,
        initial_strain: g.kinematics(initial_length).strain,
        warnings,
    })
}

/// The current the supply delivers into the cold wire (a voltage or power drive, limits) of
/// terminal resistance `r_cold`, its peak (A), the steady rise C i²/a at that peak per fibre and
/// the rise the drive reaches (K).
fn heating(sc: &Scenario, c: f64, a: f64, r_cold: f64) -> (Drive, f64, f64, f64) {
    let drive = sc.supply.current_drive(&sc.drive, r_cold);
    let i_peak = peak_current(&drive);
    let i_f = i_peak / sc.actuator.paths as f64;
    let rise = c * i_f * i_f / a;
    let reachable = drive_rise(&drive, rise, a, sc.simulation.duration);
    (drive, i_peak, rise, reachable)
}

/// The temperature rise the drive itself can reach, of a steady rise C i²/a: steady for a constant
/// current, the end of the pulse for a single pulse and the end of the last on-time for a pulse
/// train (eq. 3) over a run of `duration` s, K.
fn drive_rise(drive: &Drive, rise: f64, a: f64, duration: f64) -> f64 {
    match drive {
        Drive::Off => 0.0,
        Drive::Pulse { width, .. } => rise * (1.0 - (-a * width).exp()),
        Drive::Pwm {
            period,
            duty,
            count,
            start,
            ..
        } => rise * pwm_peak_factor(a, *period, *duty, *count, duration - start),
        _ => rise,
    }
}

/// The run's start: its initial length in the static balance, m, and the stress hot against the
/// load (antagonist as at t = 0), Pa; a lost equilibrium there is reported, not fatal.
fn loaded_start(sc: &Scenario) -> Result<(f64, Option<f64>)> {
    let mut sys = System::new(sc)?;
    let y0 = sys.initial_state()?;
    let initial_length = sys.equilibrium(y0[1], y0[3])?.length;
    let hot_loaded = sys
        .equilibrium(0.0, y0[3])
        .ok()
        .and_then(|e| e.unit(0).map(|m| m.stress));
    Ok((initial_length, hot_loaded))
}

/// The stress and strain warnings: hot fibres held at the rest length or against the load above
/// the long-life stress, no hot equilibrium, a rest strain above the long-life strain.
fn stress_warnings(
    sc: &Scenario,
    hot_stress: f64,
    hot_loaded: Option<f64>,
    strain: f64,
) -> Vec<String> {
    let mut warnings = Vec::new();
    // only where the output is held (blocked): a free, weighted or sprung output moves, and the
    // stress against the load below is the one that applies
    let held = matches!(sc.load, crate::model::load::Load::Blocked);
    if held && hot_stress > LONG_LIFE_STRESS * (1.0 + 1e-9) {
        warnings.push(format!(
            "held at its rest length, the hot fibres would carry {:.0} MPa, above the {:.0} MPa long-life limit",
            hot_stress / 1e6,
            LONG_LIFE_STRESS / 1e6
        ));
    }
    match hot_loaded {
        Some(s) if s > LONG_LIFE_STRESS * (1.0 + 1e-9) && !held => warnings.push(format!(
            "against its load the hot fibres carry {:.0} MPa, above the {:.0} MPa long-life limit",
            s / 1e6,
            LONG_LIFE_STRESS / 1e6
        )),
        None => warnings.push(
            "no hot equilibrium against the load (the load is too heavy or too stiff)".into(),
        ),
        _ => {}
    }
    if strain > LONG_LIFE_STRAIN * (1.0 + 1e-9) {
        warnings.push(format!(
            "fibre strain at rest {:.2} % exceeds {:.0} %",
            strain * 100.0,
            LONG_LIFE_STRAIN * 100.0
        ));
    }
    warnings
}

/// The drive's warnings: a rise outside 1–500 K, fibres driven above 200 °C, a current above the
/// still-air rating (the actuator's and the antagonist's).
fn drive_warnings(sc: &Scenario, drive: &Drive, i_peak: f64, reachable: f64) -> Vec<String> {
    let spec = &sc.actuator;
    let m = &sc.material;
    let mut warnings = Vec::new();
    if i_peak > 0.0 {
        if !(1.0..=500.0).contains(&reachable) {
            match drive {
                Drive::Constant { .. } => warnings.push(format!(
                    "the drive ({i_peak:.3} A) settles at C i²/a = {reachable:.3} K above ambient, outside 1–500 K"
                )),
                Drive::Pwm { .. } => warnings.push(format!(
                    "the drive ({i_peak:.3} A) peaks at {reachable:.3} K above ambient at the end of its last on-time, outside 1–500 K"
                )),
                _ => {}
            }
        }
        let t_reach = sc.environment.ambient + reachable - ZERO_CELSIUS;
        if t_reach > HOT_WARNING_TEMPERATURE - ZERO_CELSIUS {
            warnings.push(format!(
                "the drive ({i_peak:.3} A) can heat the fibres to ≈ {t_reach:.0} °C before latent heat and stress (above 200 °C)"
            ));
        }
    }
    if let Some(w) = rated_current_warning(drive, spec, "") {
        warnings.push(w);
    }
    if let Some(a) = &sc.antagonist {
        let aspec = &a.actuator;
        let astrain = aspec
            .geometry
            .kinematics(aspec.geometry.rest_length())
            .strain;
        let ar = aspec.terminal_resistance(aspec.fiber_resistance(
            m,
            1.0,
            sc.environment.ambient,
            astrain,
        ));
        let adrive = a.supply.current_drive(&a.drive, ar);
        if let Some(w) = rated_current_warning(&adrive, aspec, " of the antagonist") {
            warnings.push(w);
        }
    }
    warnings
}

/// The thermal model's warnings: an entered C/a outside 1–500 K at 1 A, a Biot number above 0.1
/// (h at a 90 °C surface, W/(m²·K); NaN when C and a are given).
fn thermal_warnings(sc: &Scenario, h: f64) -> Vec<String> {
    let (g, m) = (&sc.actuator.geometry, &sc.material);
    let mut warnings = Vec::new();
    if let Some(a_c) = sc.environment.lumped {
        let rise1 = a_c.c / a_c.a;
        if !(1.0..=500.0).contains(&rise1) {
            warnings.push(format!(
                "the entered C/a = {rise1:.3} K/A² gives C i²/a outside 1–500 K at 1 A per fibre"
            ));
        }
    }
    let biot = if h.is_finite() {
        h * g.fiber_diameter() / 4.0 / m.thermal_conductivity
    } else {
        0.0
    };
    if biot > 0.1 {
        warnings.push(format!(
            "Biot number {biot:.2} > 0.1: the lumped (uniform temperature) model is doubtful"
        ));
    }
    warnings
}
