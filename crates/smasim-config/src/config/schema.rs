//! The schema: every configuration key declared once, in one [`keys!`] line each (its kind,
//! default, the kinds it applies to, its accepted magnitude, its [`Param`] handle and its meaning).
//! The reference page `docs/CONFIG.md` ([`super::reference_markdown`]), `--set`, sweeps, fits and
//! the antagonist's copies of `[actuator]` and `[drive]` all read this table.

use super::keydoc::{keys, Key, KeyDoc, KeyKind, Limits};
use crate::model::drive::Drive;
use crate::model::geometry::Geometry;
use crate::model::load::Load;
use crate::model::phase::KineticsKind;
use crate::model::thermal::Cooling;
use crate::scenario::Scenario;
use crate::units::{format_quantity, Dimension};
use std::sync::OnceLock;

use Dimension as D;
use KeyKind::*;

/// Names of the material presets (files `data/materials/NAME.toml`).
pub const PRESET_NAMES: &[&str] = &["flexinol-lt", "flexinol-ht", "lgh97", "flexinol-datasheet"];
pub(crate) const ACTUATOR_KINDS: &[&str] = &["woven", "wire"];
pub(crate) const MEDIA: &[&str] = crate::model::thermal::Fluid::NAMES;
pub(crate) const ENDS: &[&str] = &["insulated", "clamped"];
pub(crate) const LOAD_KINDS: &[&str] = &["none", "force", "spring", "antagonist", "blocked"];
pub(crate) const DRIVE_KINDS: &[&str] = &[
    "off",
    "constant",
    "pulse",
    "pwm",
    "table",
    "csv",
    "temperature",
];
pub(crate) const KINETICS: &[&str] = KineticsKind::NAMES;
pub(crate) const SOURCES: &[&str] = &["current", "voltage", "power"];
pub(crate) const SUBLAYERS: &[&str] = crate::model::constitutive::Sublayers::NAMES;
pub(crate) const CONTROL_KINDS: &[&str] = &["pid", "onoff", "vsc"];
pub(crate) const MEASURES: &[&str] = &["stroke", "force", "temperature", "resistance"];
pub(crate) const PROFILES: &[&str] =
    &["constant", "step", "ramp", "sine", "square", "table", "csv"];
pub(crate) const OUTPUTS: &[&str] = &["current", "voltage", "duty"];
pub(crate) const CALIBRATIONS: &[&str] = &["none", "table", "line"];
/// The profile keys of `[control]` and the profiles each applies to (checked by hand: the
/// table's `kind` is the law's).
pub(crate) const PROFILE_KEYS: &[(&str, &[&str])] = &[
    ("setpoint", &["constant", "step", "ramp", "sine", "square"]),
    ("initial", &["step", "ramp", "square"]),
    ("at", &["step", "ramp"]),
    ("ramp_time", &["ramp"]),
    ("amplitude", &["sine"]),
    ("frequency", &["sine"]),
    ("phase", &["sine"]),
    ("period", &["square"]),
    ("duty", &["square"]),
    ("points", &["table"]),
    ("file", &["csv"]),
];

/// The material fields that `[material]` overrides and preset files set, with their dimensions
/// (in the order of [`crate::model::material::Material`]; for listing presets).
pub const MATERIAL_KEYS: &[(&str, Dimension)] = MATERIAL_FIELDS;
pub(crate) const MATERIAL_FIELDS: &[(&str, Dimension)] = crate::model::material::FIELDS;

const FROM_PRESET: &str = "preset";

keys! {
    [material]
    preset => Text(PRESET_NAMES), default "flexinol-lt",
        doc "Material preset that the overrides below start from (`smasim materials` lists them; data in `data/materials/`).";
    density => Quantity(D::Density), default FROM_PRESET, within(100.0, 1e5),
        param Density = |s| s.material.field_mut("density"),
        doc "Mass density ρ (> 0).";
    specific_heat => Quantity(D::SpecificHeat), default FROM_PRESET, within(1.0, 1e5),
        param SpecificHeat = |s| s.material.field_mut("specific_heat"),
        doc "Specific heat c_p (> 0).";
    latent_heat => Quantity(D::SpecificEnergy), default FROM_PRESET, within(0.0, 1e7),
        param LatentHeat = |s| s.material.field_mut("latent_heat"),
        doc "Latent heat of transformation ΔH (≥ 0; released A→M, absorbed M→A; 0 turns it off).";
    resistivity_martensite => Quantity(D::Resistivity), default FROM_PRESET, within(1e-10, 1e-2),
        param ResistivityMartensite = |s| s.material.field_mut("resistivity_martensite"),
        doc "Electrical resistivity of martensite ρ_M at the reference temperature (> 0).";
    resistivity_austenite => Quantity(D::Resistivity), default FROM_PRESET, within(1e-10, 1e-2),
        param ResistivityAustenite = |s| s.material.field_mut("resistivity_austenite"),
        doc "Electrical resistivity of austenite ρ_A at the reference temperature (> 0); 1/ρ_e = (1 − ξ)/ρ_A + ξ/ρ_M.";
    resistivity_temperature_coefficient => Quantity(D::TemperatureCoefficient), default FROM_PRESET, within(0.0, 0.1),
        param ResistivityTemperatureCoefficient = |s| s.material.field_mut("resistivity_temperature_coefficient"),
        doc "α_A in ρ_A(T) = ρ_A0 (1 + α_A (T − T0)): the austenite's; also the martensite's unless resistivity_temperature_coefficient_martensite is given.";
    resistivity_temperature_coefficient_martensite => Quantity(D::TemperatureCoefficient), default FROM_PRESET, within(0.0, 0.1),
        param ResistivityTemperatureCoefficientMartensite = |s| s.material.field_mut("resistivity_temperature_coefficient_martensite"),
        doc "α_M in ρ_M(T) = ρ_M0 (1 + α_M (T − T0)), for the twinned and the detwinned martensite (default: resistivity_temperature_coefficient).";
    resistivity_reference_temperature => Quantity(D::Temperature), default FROM_PRESET, within(MIN_TEMPERATURE, 1000.0),
        param ResistivityReferenceTemperature = |s| s.material.field_mut("resistivity_reference_temperature"),
        doc "Reference temperature T0 of the resistivities.";
    austenite_start => Quantity(D::Temperature), default FROM_PRESET, within(MIN_TEMPERATURE, 1000.0),
        param AusteniteStart = |s| s.material.field_mut("austenite_start"),
        doc "Austenite start temperature A_s at zero stress.";
    austenite_finish => Quantity(D::Temperature), default FROM_PRESET, within(MIN_TEMPERATURE, 1000.0),
        param AusteniteFinish = |s| s.material.field_mut("austenite_finish"),
        doc "Austenite finish temperature A_f at zero stress (> A_s).";
    martensite_start => Quantity(D::Temperature), default FROM_PRESET, within(MIN_TEMPERATURE, 1000.0),
        param MartensiteStart = |s| s.material.field_mut("martensite_start"),
        doc "Martensite start temperature M_s at zero stress (> M_f).";
    martensite_finish => Quantity(D::Temperature), default FROM_PRESET, within(MIN_TEMPERATURE, 1000.0),
        param MartensiteFinish = |s| s.material.field_mut("martensite_finish"),
        doc "Martensite finish temperature M_f at zero stress.";
    stress_slope_austenite => Quantity(D::StressSlope), default FROM_PRESET, within(1e3, 1e10),
        param StressSlopeAustenite = |s| s.material.field_mut("stress_slope_austenite"),
        doc "Clausius–Clapeyron slope C_A (> 0): a stress σ moves A_s up by σ/C_A, and A_f too unless stress_slope_austenite_finish is given (setting this key alone moves the whole heating band).";
    stress_slope_martensite => Quantity(D::StressSlope), default FROM_PRESET, within(1e3, 1e10),
        param StressSlopeMartensite = |s| s.material.field_mut("stress_slope_martensite"),
        doc "Clausius–Clapeyron slope C_M (> 0): a stress σ moves M_f up by σ/C_M, and M_s too unless stress_slope_martensite_start is given (setting this key alone moves the whole cooling band).";
    stress_slope_austenite_finish => Quantity(D::StressSlope), default FROM_PRESET, within(1e3, 1e10),
        param StressSlopeAusteniteFinish = |s| s.material.field_mut("stress_slope_austenite_finish"),
        doc "Stress slope C_Af (> 0) of the austenite finish: A_f moves up by σ/C_Af; below C_A the heating band widens with stress, as measured wire's does.";
    stress_slope_martensite_start => Quantity(D::StressSlope), default FROM_PRESET, within(1e3, 1e10),
        param StressSlopeMartensiteStart = |s| s.material.field_mut("stress_slope_martensite_start"),
        doc "Stress slope C_Ms (> 0) of the martensite start: M_s moves up by σ/C_Ms; below C_M the cooling band widens with stress.";
    austenite_modulus => Quantity(D::Pressure), default FROM_PRESET, within(1e6, 1e13),
        param AusteniteModulus = |s| s.material.field_mut("austenite_modulus"),
        doc "Young's modulus of austenite E_A (> 0): σ_A = E_A ε.";
    martensite_modulus => Quantity(D::Pressure), default FROM_PRESET, within(1e6, 1e13),
        param MartensiteModulus = |s| s.material.field_mut("martensite_modulus"),
        doc "Initial (twinned) modulus of martensite E_M (> 0).";
    detwinning_stress => Quantity(D::Pressure), default FROM_PRESET, within(1e3, 1e10),
        param DetwinningStress = |s| s.material.field_mut("detwinning_stress"),
        doc "Detwinning stress σ_y where the martensite plateau starts (> 0).";
    plateau_modulus => Quantity(D::Pressure), default FROM_PRESET, within(0.0, 1e13),
        param PlateauModulus = |s| s.material.field_mut("plateau_modulus"),
        doc "Slope E_T of the detwinning plateau (≥ 0; > 0 for the transformation-strain law, whose detwinning strain D(σ) it shapes).";
    transformation_strain => Quantity(D::Dimensionless), default FROM_PRESET,
        param TransformationStrain = |s| s.material.field_mut("transformation_strain"),
        in_percent,
        doc "Plateau (transformation) strain ε_L, in (0, 20 %).";
    detwinned_modulus => Quantity(D::Pressure), default FROM_PRESET, within(1e6, 1e13),
        param DetwinnedModulus = |s| s.material.field_mut("detwinned_modulus"),
        doc "Modulus E_D of detwinned martensite beyond the plateau (> 0).";
    emissivity => Quantity(D::Dimensionless), default FROM_PRESET,
        param Emissivity = |s| s.material.field_mut("emissivity"),
        doc "Thermal emissivity of the fibre surface, in [0, 1] (radiation e σ_SB (T⁴ − T∞⁴)).";
    thermal_conductivity => Quantity(D::ThermalConductivity), default FROM_PRESET, within(1e-3, 1e4),
        param ThermalConductivity = |s| s.material.field_mut("thermal_conductivity"),
        doc "Thermal conductivity (> 0; checks the lumped, Biot ≪ 1 assumption).";
    transformation_strain_max => Quantity(D::Dimensionless), default FROM_PRESET, within(1e-4, 0.2),
        param TransformationStrainMax = |s| s.material.field_mut("transformation_strain_max"),
        doc "Transformation-strain law: saturated transformation strain H_sat (> 0) of martensite formed under stress, H(σ) = H_sat (1 − exp(−σ/σ_H)) [Lagoudas 2012].";
    orientation_stress => Quantity(D::Pressure), default FROM_PRESET, within(1e3, 1e10),
        param OrientationStress = |s| s.material.field_mut("orientation_stress"),
        doc "Transformation-strain law: stress σ_H (> 0) of H(σ) = H_sat (1 − exp(−σ/σ_H)); H reaches 63 % of H_sat at σ_H.";
    reference_stress => Quantity(D::Pressure), default FROM_PRESET, within(0.0, 1e10),
        param ReferenceStress = |s| s.material.field_mut("reference_stress"),
        doc "Stress σ_ref (≥ 0) at which the transformation temperatures above hold: they move by (σ − σ_ref)/C. 0: zero-stress temperatures (LGH97); the Flexinol presets' hold at the datasheet's 172 MPa.";
    resistivity_detwinned => Quantity(D::Resistivity), default FROM_PRESET, within(1e-10, 1e-2),
        param ResistivityDetwinned = |s| s.material.field_mut("resistivity_detwinned"),
        doc "Transformation-strain law: resistivity ρ_D (> 0) of fully detwinned martensite (resistivity_martensite is the twinned one); the martensite mixes them by its orientation.";
    [actuator => antagonist]
    kind => Text(ACTUATOR_KINDS), default "woven",
        doc "Geometry: the woven actuator of LGH97 §4.1 or straight wires (a `[wire]` table is the same as `[actuator]` with kind = \"wire\").";
    fiber_diameter => Quantity(D::Length), default "", for &["woven"], within(1e-6, 1e-2),
        param FiberDiameter = |s| match &mut s.actuator.geometry { Geometry::Woven(w) => Some(&mut w.fiber_diameter), Geometry::Wire(_) => None },
        doc "Required for woven: fibre diameter d_f (> 0).";
    disks => Integer, default "", for &["woven"], within(2.0, 100000.0),
        doc "Required for woven: number of disks N_s + 1 (≥ 2), so N_s cells.";
    notches => Integer, default "", for &["woven"], within(2.0, 10000.0),
        doc "Required for woven: notches per disk N_n (≥ 2); a cell holds 2 N_n fibres.";
    offset_angle => Quantity(D::Angle), default "", for &["woven"],
        label "offset angle β",
        doc "Required for woven: offset angle β between the notches one fibre joins on successive disks, 0 < β ≤ 180 deg.";
    notch_diameter => Quantity(D::Length), default "", for &["woven"], within(1e-6, 10.0),
        label "notch-circle diameter",
        doc "Required for woven: notch-circle diameter D (> 0); chord c = D sin(β/2).";
    disk_thickness => Quantity(D::Length), default "0", for &["woven"], within(0.0, 10.0),
        doc "For woven: disk thickness t (≥ 0); length L = N_s d + (N_s + 1) t.";
    gap => Quantity(D::Length), default "", for &["woven"], within(1e-7, 10.0),
        doc "Woven: gap d between successive disks at rest (> 0); required unless `actuator.length` is given.";
    prestrain => Quantity(D::Dimensionless), default "one of the two",
        in_percent,
        doc "Fibre strain at the rest length, in (−50 %, 50 %): l_A = l_rest/(1 + ε). It fixes the memorized length l_A, not the strain a load sets: the rest length is the configured geometry (`length` or `gap`), and under a dead weight or a spring the output first moves to where the cold fibres balance the load; a run starts there, at the strain `check` reports as \"length / fibre strain at t = 0\", and its stroke is measured from there. Exactly one of prestrain and free_stroke is required.";
    free_stroke => Quantity(D::Length), default "one of the two", within(0.0, 1e3),
        doc "Contraction from the rest length to the length at which the fibres are at zero strain. Exactly one of prestrain and free_stroke is required.";
    spring_stiffness => Quantity(D::Stiffness), default "none", for &["woven"], within(0.0, 1e10),
        param SpringStiffness = |s| Some(&mut s.actuator.springs.as_mut()?.stiffness),
        label "cell spring stiffness",
        doc "For woven: stiffness k of the preload springs inside one cell (≥ 0); push F_p = P + k (d_rest − d).";
    spring_preload => Quantity(D::Force), default "0", for &["woven"], within(0.0, 1e6),
        param SpringPreload = |s| Some(&mut s.actuator.springs.as_mut()?.preload),
        label "cell spring preload",
        doc "For woven: push P of the springs of one cell at the rest gap (≥ 0); setting it adds cell springs.";
    diameter => Quantity(D::Length), default "", for &["wire"], within(1e-6, 1e-2),
        param WireDiameter = |s| match &mut s.actuator.geometry { Geometry::Wire(w) => Some(&mut w.diameter), Geometry::Woven(_) => None },
        label "wire diameter",
        doc "Required for wire: wire diameter (> 0).";
    length => Quantity(D::Length), default "", within(1e-6, 1e3),
        label "actuator length",
        doc "Wire (required): wire length at rest (> 0). Woven (instead of `gap`): overall length at rest, L = N_s d + (N_s + 1) t, so the gap follows from the disks and their thickness.";
    count => Integer, default "1", for &["wire"], within(1.0, 1e6),
        label "wires in parallel",
        doc "For wire: number of wires pulling in parallel (≥ 1).";
    ends => Text(ENDS), default "insulated", for &["wire"],
        doc "For wire: how the wire's ends are held. insulated: no heat leaves through them, one temperature along the wire (the lumped model). clamped: crimped terminals hold both ends at end_temperature; the axial temperature profile is solved with Joule heating, the surface losses and conduction along the wire (PHYSICS §1.3), each segment with its own fraction, strain and resistance, under a dead weight or no load. Woven fibres keep the lumped model.";
    end_temperature => Quantity(D::Temperature), default "the ambient", for &["wire"], within(MIN_TEMPERATURE, 1000.0),
        doc "For wire with ends = \"clamped\": the temperature the terminals hold the wire's ends at.";
    [electrical => antagonist]
    paths => Integer, default "1", within(1.0, 1000000.0),
        label "parallel electrical paths",
        doc "Parallel electrical paths P (≥ 1); must divide the fibre count (2 N_n N_s woven, count for wires); each fibre carries I/P.";
    [environment]
    ambient => Quantity(D::Temperature), default "20 degC", within(MIN_TEMPERATURE, 1000.0),
        param Ambient = |s| Some(&mut s.environment.ambient),
        label "ambient temperature",
        doc "Ambient temperature T∞.";
    medium => Text(MEDIA), default "air",
        doc "Fluid around the fibres: picks the fluid of the Churchill–Chu natural-convection correlation (and of Churchill–Bernstein with flow_speed).";
    flow_speed => Quantity(D::Speed), default "0 m/s", within(1e-6, 100.0),
        param FlowSpeed = |s| match &mut s.environment.cooling { Cooling::Forced { speed, .. } => Some(speed), _ => None },
        label "flow speed",
        doc "Speed (≥ 0) of a cross-flow of the medium over the fibres (a fan, a pump): Churchill–Bernstein forced convection blended with the natural correlation (PHYSICS §1.1); 0 is a still fluid. Not used with heat_transfer.";
    heat_transfer => Quantity(D::HeatTransfer), default "from medium", within(1e-3, 1e6),
        param HeatTransfer = |s| match &mut s.environment.cooling { Cooling::Constant(h) | Cooling::Quadratic { h0: h, .. } => Some(h), Cooling::Natural(_) | Cooling::Forced { .. } => None },
        label "heat transfer coefficient h",
        doc "A constant convective h (> 0) that replaces the medium's correlation (radiation is still added); h0 when heat_transfer_quadratic is set.";
    heat_transfer_quadratic => Quantity(D::HeatTransferQuadratic), default "none", within(0.0, 1e3),
        param HeatTransferQuadratic = |s| match &mut s.environment.cooling { Cooling::Quadratic { h2, .. } => Some(h2), _ => None },
        doc "h2 (≥ 0) of h = h0 + h2 T_C² (T_C the fibre temperature in °C), with heat_transfer as h0; needs heat_transfer.";
    thermal_C => Quantity(D::ThermalC), default "none", within(1e-6, 1e10),
        param ThermalC = |s| Some(&mut s.environment.lumped.as_mut()?.c),
        doc "LGH97's C (> 0, per fibre) in dT/dt = C i² − a (T − T∞); with thermal_a it replaces the physical heating and cooling. Both or neither.";
    thermal_a => Quantity(D::Rate), default "none", within(1e-6, 1e5),
        param ThermalA = |s| Some(&mut s.environment.lumped.as_mut()?.a),
        doc "LGH97's a (> 0) in dT/dt = C i² − a (T − T∞). Both or neither with thermal_C.";
    [load]
    kind => Text(LOAD_KINDS), default "none",
        doc "What the actuator pulls against: nothing, a dead weight, a bias spring, an antagonist actuator (`[antagonist]`), or a blocked output.";
    force => Quantity(D::Force), default "", for &["force"], within(0.0, 1e6),
        param LoadForce = |s| match &mut s.load { Load::Force { force } => Some(force), _ => None },
        label "dead weight",
        doc "Required for force: the dead weight's constant tension on the actuator, as a force (\"4.9 N\") or as the hanging mass (\"500 g\": its weight m g_n, g_n = 9.80665 m/s²; its inertia needs load.mass too).";
    stiffness => Quantity(D::Stiffness), default "", for &["spring"], within(0.0, 1e10),
        param LoadStiffness = |s| match &mut s.load { Load::Spring { stiffness, .. } => Some(stiffness), _ => None },
        label "bias spring stiffness",
        doc "Required for spring: bias stiffness k in F = P + k (L_rest − L); may be negative (a negative-stiffness mechanism).";
    preload => Quantity(D::Force), default "0", for &["spring"], within(0.0, 1e6),
        param LoadPreload = |s| match &mut s.load { Load::Spring { preload, .. } => Some(preload), _ => None },
        label "bias spring preload",
        doc "For spring: tension P of the bias spring at the rest length.";
    mass => Quantity(D::Mass), default "", for &["none", "force", "spring", "antagonist"], within(1e-6, 1e6),
        param Mass = |s| Some(&mut s.inertia.as_mut()?.mass),
        label "moving mass",
        doc "A moving mass M on the output (not for blocked): M dV/dt = F_load − F_actuator − c V replaces the quasi-static balance (second-order dynamics, the ripples LGH97 §4.2 could not model).";
    damping => Quantity(D::Damping), default "0", for &["none", "force", "spring", "antagonist"], within(0.0, 1e9),
        param Damping = |s| Some(&mut s.inertia.as_mut()?.damping),
        doc "With load.mass: viscous damping c of the output motion. The velocity relaxes in M/c, which the integrator resolves: at most 1e6 such times within simulation.duration (an output damped harder moves quasi-statically: leave out load.mass).";
    [drive => antagonist_drive]
    kind => Text(DRIVE_KINDS), default "off",
        doc "Current waveform: none, constant, one pulse, a pulse train, a table of points, or a CSV file (table and csv are piecewise linear); or temperature, a prescribed fibre temperature (an oven or bath: drive.points or drive.file of time, temperature; no current flows).";
    current => Quantity(D::Current), default "", for &["constant", "pulse", "pwm"], within(0.0, 1e4),
        param DriveCurrent = |s| match &mut s.drive { Drive::Constant { current } | Drive::Pulse { current, .. } | Drive::Pwm { current, .. } => Some(current), _ => None },
        label "drive current",
        doc "For constant, pulse and pwm, one of current, voltage or power: total terminal current I (any sign; each fibre carries I/P).";
    voltage => Quantity(D::Voltage), default "", for &["constant", "pulse", "pwm"], within(0.0, 1e5),
        label "drive voltage",
        doc "For constant, pulse and pwm, instead of current: a source voltage V behind drive.source_resistance, so the current V/(R_s + R(t)) follows the wire's resistance.";
    power => Quantity(D::Power), default "", for &["constant", "pulse", "pwm"], within(0.0, 1e6),
        label "drive power",
        doc "For constant, pulse and pwm, instead of current: the electrical power P ≥ 0 into the actuator (I = √(P/R(t))).";
    source => Text(SOURCES), default "current", for &["table", "csv"],
        doc "For table and csv: what the points' second column is (current in A, voltage in V behind drive.source_resistance, or power in W).";
    source_resistance => Quantity(D::Resistance), default "0", for &["constant", "pulse", "pwm", "table", "csv"], within(0.0, 1e6),
        doc "With a voltage: the source resistance R_s in series with the actuator (≥ 0).";
    max_current => Quantity(D::Current), default "none", for &["constant", "pulse", "pwm", "table", "csv"], within(1e-9, 1e4),
        doc "The driver's current limit |I| (> 0); unlimited by default.";
    max_voltage => Quantity(D::Voltage), default "none", for &["constant", "pulse", "pwm", "table", "csv"], within(1e-9, 1e5),
        doc "The driver's compliance |I R| across the actuator (> 0); unlimited by default.";
    width => Quantity(D::Time), default "", for &["pulse"], within(1e-9, MAX_DURATION * 10.0),
        param PulseWidth = |s| match &mut s.drive { Drive::Pulse { width, .. } => Some(width), _ => None },
        label "pulse width",
        doc "Required for pulse: pulse width (> 0).";
    start => Quantity(D::Time), default "0", for &["pulse", "pwm"], within(0.0, MAX_DURATION * 10.0),
        param DriveStart = |s| match &mut s.drive { Drive::Pulse { start, .. } | Drive::Pwm { start, .. } => Some(start), _ => None },
        label "drive start",
        doc "For pulse and pwm: start of the pulse or of the first period (≥ 0).";
    period => Quantity(D::Time), default "", for &["pwm"], within(1e-9, MAX_DURATION * 10.0),
        param PwmPeriod = |s| match &mut s.drive { Drive::Pwm { period, .. } => Some(period), _ => None },
        label "PWM period",
        doc "Required for pwm: period (> 0).";
    duty => Quantity(D::Dimensionless), default "", for &["pwm"],
        param PwmDuty = |s| match &mut s.drive { Drive::Pwm { duty, .. } => Some(duty), _ => None },
        label "duty cycle",
        in_percent,
        doc "Required for pwm: duty cycle, 0 < duty ≤ 1 (\"25 %\" works).";
    count => Integer, default "unending", for &["pwm"], within(1.0, u32::MAX as f64),
        label "PWM periods",
        doc "For pwm: number of periods (≥ 1).";
    points => Points, default "", for &["table", "temperature"],
        doc "Required for table: `[[time, current], ...]`, times strictly increasing, each a number (s, A) or a unit string; held at the end values outside them. With `source = \"voltage\"` or `\"power\"` the values are volts or watts (\"5 V\", \"2 W\"). For temperature: `[[time, temperature], ...]` (s, K, or unit strings such as \"80 degC\").";
    file => Path, default "", for &["csv", "temperature"],
        doc "Required for csv: a file of `time, current` rows (s, A, or with units; V or W with `source`), relative to this file's directory; a header row is optional. For temperature, instead of drive.points: `time, temperature` rows (s, K, or with units).";
    [control]
    kind => Text(CONTROL_KINDS), default "pid",
        doc "The control law, ticking at `rate`: PID (with anti-windup and output limits), on/off with hysteresis, or the variable-structure (sliding-mode) law of Grant & Hayward with a boundary layer. With `[control]` present, `simulate` runs the closed loop: the controller replaces `[drive]` (and, for a pair, `[antagonist_drive]`).";
    measure => Text(MEASURES), default "stroke",
        doc "The measured quantity y: the stroke (m, contraction from t = 0), the pull on the load (N), the fibre temperature (K), or the terminal resistance (Ω; with `calibration`, the stroke estimated from it, m). Set-points and the keys marked *measured* are in its units.";
    profile => Text(PROFILES), default "constant",
        doc "The set-point profile r(t): a constant `setpoint`; a step from `initial` to `setpoint` at `at`; a ramp from `initial` at `at` to `setpoint` at `at + ramp_time`; a sine `setpoint + amplitude sin(2π frequency t + phase)`; a square wave at `setpoint` for the first `duty` of each `period` and at `initial` for the rest; a table of `points`; or a CSV `file` (table and csv piecewise linear, held at the end values). Profile keys of another profile are errors.";
    setpoint => Measured(false), default "",
        doc "Required for constant, step, ramp, sine and square: the set-point (the final value of a step or ramp, the centre of a sine, the high level of a square), in the units of `measure` (\"1 mm\", \"60 degC\", \"2 N\", \"5.2 ohm\").";
    initial => Measured(false), default "",
        doc "Required for step, ramp and square: the value before the step or ramp, the low level of the square.";
    at => Quantity(D::Time), default "0", within(0.0, MAX_DURATION),
        doc "For step and ramp: when the step happens or the ramp starts.";
    ramp_time => Quantity(D::Time), default "", within(1e-9, MAX_DURATION),
        doc "Required for ramp: its duration (> 0).";
    amplitude => Measured(true), default "",
        doc "Required for sine: the amplitude.";
    frequency => Quantity(D::Rate), default "", within(1e-9, 1e6),
        doc "Required for sine: the frequency (> 0; `\"0.5 Hz\"`).";
    phase => Quantity(D::Angle), default "0", within(0.0, 1e3),
        doc "For sine: the phase at t = 0 (`\"90 deg\"`).";
    period => Quantity(D::Time), default "", within(1e-9, MAX_DURATION),
        doc "Required for square: the period (> 0).";
    duty => Quantity(D::Dimensionless), default "50 %",
        doc "For square: the fraction of each period at `setpoint`, in [0, 1].";
    points => Series, default "",
        doc "Required for table: `[[time, value], ...]`, times strictly increasing, values in the units of `measure`.";
    file => Path, default "",
        doc "Required for csv: a file of `time, value` rows (s and the units of `measure`, or with units), relative to this file's directory; a header row is optional.";
    rate => Quantity(D::Rate), default "1 kHz", within(1e-6, crate::control::MAX_RATE),
        doc "The controller's tick rate: it samples and commands at t_k = k/rate exactly (each tick an integrator breakpoint; the command is held between ticks). At most 1 MHz and 2e6 ticks a run, and one tick's worst temperature rise (C i_max² / rate) at most 10 K.";
    kp => Quantity(D::Dimensionless), default "0", for &["pid"], within(0.0, 1e15),
        doc "For pid: proportional gain K_p (≥ 0), SI output unit per measured unit (A/m, V/K, 1/Ω for duty …).";
    ki => Quantity(D::Dimensionless), default "0", for &["pid"], within(0.0, 1e15),
        doc "For pid: integral gain K_i (≥ 0), output unit per (measured unit · s).";
    kd => Quantity(D::Dimensionless), default "0", for &["pid"], within(0.0, 1e15),
        doc "For pid: derivative gain K_d (≥ 0, on the measurement), output unit · s per measured unit. Not all three 0, except with `simulate --tune`, which chooses them.";
    anti_windup => Bool, default "true", for &["pid"],
        doc "For pid: conditional integration (the integral holds while the output is saturated in the direction the error pushes).";
    hysteresis => Measured(true), default "0", for &["onoff"],
        doc "For onoff: the relay's band h (≥ 0): on when e > h/2, off when e < −h/2.";
    lambda => Quantity(D::Time), default "0", for &["vsc"], within(0.0, MAX_DURATION),
        doc "For vsc: λ of the sliding surface s = e − λ dy/dt (≥ 0).";
    boundary_layer => Measured(true), default "0", for &["vsc"],
        doc "For vsc: the boundary layer Φ (≥ 0) of u = u_max sat(s/Φ); 0 is pure switching.";
    output => Text(OUTPUTS), default "current",
        doc "What the command is at the plant: a current in [0, max_current], a voltage in [0, max_voltage] behind `source_resistance`, or a PWM duty in [0, 1] at `carrier` of max_current pulses (or of `supply_voltage` pulses).";
    carrier => Quantity(D::Rate), default "10 kHz", within(1e-6, 1e7),
        doc "For duty: the PWM carrier frequency (> 0; at most 4e6 edges a run).";
    supply_voltage => Quantity(D::Voltage), default "none", within(1e-9, 1e5),
        doc "For duty: the pulses are this supply voltage behind `source_resistance` (a MOSFET switching a supply), not a max_current current.";
    source_resistance => Quantity(D::Resistance), default "0", within(0.0, 1e6),
        doc "For voltage and duty with supply_voltage: the source resistance R_s (≥ 0) in series with the actuator.";
    max_current => Quantity(D::Current), default "none", within(1e-9, 1e4),
        doc "The largest current (> 0): the command's limit for current output, the pulse height for duty (without supply_voltage), the driver's limit otherwise. Required for current and for duty without supply_voltage.";
    max_voltage => Quantity(D::Voltage), default "none", within(1e-9, 1e5),
        doc "The largest voltage (> 0): the command's limit for voltage output (required there), the driver's compliance otherwise.";
    max_temperature => Quantity(D::Temperature), default "150 degC", within(MIN_TEMPERATURE, 1000.0),
        doc "The cut-off: a side whose fibre is at or above it at a tick gets no heat until the next tick, so no fibre passes it by more than one tick's rise; below simulation.max_temperature.";
    antagonistic => Bool, default "true with an antagonist",
        doc "With load.kind = \"antagonist\": a negative command heats the antagonist, so the sign of the error picks the side; false leaves the antagonist to `[antagonist_drive]`.";
    invert => Bool, default "false",
        doc "The measured quantity falls as the actuator is heated (e = y − r): a resistance that falls as the wire contracts, a force held by a heated antagonist.";
    noise => Measured(true), default "0",
        doc "Standard deviation of Gaussian sensor noise added to each measurement (≥ 0), seeded by `seed`.";
    seed => Integer, default "1", within(0.0, 9.0e15),
        doc "Seed of the sensor noise (the same seed, the same run).";
    quantisation => Measured(true), default "0",
        doc "The sensor's resolution (≥ 0): each measurement is rounded to a multiple of it; 0: none.";
    calibration => Text(CALIBRATIONS), default "none",
        doc "With measure = \"resistance\": estimate the stroke from the resistance (self-sensing) through a calibration from the open-loop run of `[drive]` before the closed loop: a table of its heating branch (`table`, piecewise linear) or a least-squares line (`line`). Set-points are then strokes; the summary's tracking figures use the true stroke.";
    calibration_ambient => Quantity(D::Temperature), default "environment.ambient", within(0.0, 1000.0),
        doc "The ambient of the calibration's open-loop run: a calibration taken at this ambient and used at environment.ambient (the drift of self-sensing with the ambient).";
    calibration_points => Integer, default "200", within(2.0, 100000.0),
        doc "For calibration = \"table\": most points kept from the open-loop run (≥ 2).";
    [simulation]
    duration => Quantity(D::Time), default "1 s", within(1e-9, MAX_DURATION),
        param Duration = |s| Some(&mut s.simulation.duration),
        label "simulated time",
        doc "Simulated time (> 0).";
    output_interval => Quantity(D::Time), default "1 ms", within(1e-12, MAX_DURATION),
        doc "Interval between trace rows (> 0, ≤ duration); by default 1 ms, or the duration if that is shorter.";
    rtol => Quantity(D::Dimensionless), default "1e-6", within(1e-12, 0.1),
        doc "Relative tolerance of the adaptive integrator, in (0, 0.1).";
    atol_temperature => Quantity(D::TemperatureDifference), default "1e-4 K", within(1e-10, 100.0),
        doc "Absolute tolerance on temperature (> 0); ξ uses atol/100 K.";
    max_step => Quantity(D::Time), default "none", within(1e-12, MAX_DURATION * 10.0),
        doc "Largest internal step (> 0); unbounded by default.";
    max_temperature => Quantity(D::Temperature), default "500 degC", within(MIN_TEMPERATURE, NITI_MELTING_POINT),
        doc "A fibre above this temperature stops the run as a failure (exit 1) naming the time, the current per fibre and the wiring; above the ambient, and below NiTi's melting point (1310 °C). By default NiTi's shape-setting temperature, where the trained shape is lost.";
    max_steps => Integer, default "10000000", within(1.0, 1000000000.0),
        doc "Work budget: most integrator steps (accepted and rejected) in one run (1 to 1e9); a run that needs more stops (exit 1) with the time it reached.";
    kinetics => Text(KINETICS), default "ikuta",
        doc "Phase kinetics: Ikuta's logistic law or Tanaka's exponential law.";
    kappa => Quantity(D::Dimensionless), default "from preset", within(1e-3, 1e3),
        param Kappa = |s| match &mut s.simulation.kinetics { KineticsKind::Ikuta { kappa } => Some(kappa), _ => None },
        doc "Ikuta only: steepness κ of the logistic law (> 0); 6.2 (the default, and lgh97's) puts 4.3 %/95.7 % on the start/finish temperatures; a smaller κ spreads the transformation wider than A_f − A_s (5–95 % over 5.9/κ (A_f − A_s)): the Flexinol presets default to 3, a 20 K spread as measured wire shows.";
    sublayers => Text(SUBLAYERS), default "from preset",
        doc "The stress–strain law: parallel sublayers (iso-strain, Ikuta's; stresses add by fraction), series sublayers (iso-stress; strains add by fraction), or transformation (a transformation strain H(σ) carried by martensite formed under stress, detwinning, kept on unloading; PHYSICS §3.6). By default the preset's: parallel for lgh97 (the paper's model), transformation for the Flexinol presets.";
    detwinning_width => Quantity(D::Dimensionless), default "0", within(0.0, 1e-3),
        doc "The transformation-strain law's switch to detwinning, max(ε_t, ξ D(σ)): 0 (the default) is the exact maximum, which the integrator follows as a sliding mode on ε_t = ξ D(σ); a width w > 0 rounds it over ξ w instead, as a reference for the w → 0 limit (a stiff layer: slower, and w = 1e-5 moves the prototype's trace by 0.5 %; PHYSICS §3.6).";
    axial_nodes => Integer, default "24", within(4.0, 64.0),
        doc "With actuator.ends = \"clamped\": nodes on the wire's half-length (4 to 64), on a grid graded toward the ends (the end spacing at most an eighth of √(k d / 4h)); the default's steady profile matches the fin solution within 0.1 % (PHYSICS §1.9).";

}

/// Lowest absolute temperature accepted, K: the air correlation's viscosity (PHYSICS §1) falls to
/// 0 at 125 K, and a plain number below 150 K is a Celsius value written without its unit.
pub const MIN_TEMPERATURE: f64 = 150.0;
/// NiTi's melting point, K (1310 °C): no temperature of the model lies above it.
pub const NITI_MELTING_POINT: f64 = 1583.15;
/// Longest simulated time, s (about 11.6 days; a lumped thermal model has nothing to say beyond).
pub const MAX_DURATION: f64 = 1e6;
/// Most internal steps that `simulation.max_step` alone may force (duration / max_step).
pub const MAX_FORCED_STEPS: f64 = 1e6;
/// Most drive edges (instants where the current jumps) in one run: every edge restarts the
/// integrator, so a 1 ns PWM period or a 10⁷-row drive file is refused up front.
pub const MAX_DRIVE_EDGES: f64 = 1e6;
/// Most relaxation times M/c of the output's damper within a run (the integrator resolves each).
pub const MAX_DAMPER_RELAXATIONS: f64 = 1e6;
/// Most points of a table or CSV drive.
pub const MAX_DRIVE_POINTS: usize = 100_000;

/// The accepted range of a numeric key (`[antagonist]` and `[antagonist_drive]` share the bounds
/// of `[actuator]` and `[drive]`; `wire.X` is `actuator.X`).
pub fn limits(key: &str) -> Option<Limits> {
    key_doc(&super::canonical(key)).and_then(|d| d.limits)
}

/// A bound in words: "10 m", "1 µm", "1e-9 s", "1000 K" (with °C when `celsius`).
pub(crate) fn bound_text(v: f64, d: Dimension, celsius: bool) -> String {
    use crate::units::fmt_num;
    match d {
        D::Temperature if celsius => format!("{} K ({})", fmt_num(v), format_quantity(v, d)),
        D::Temperature => format!("{} K", fmt_num(v)),
        D::Time => format!("{} s", fmt_num(v)),
        D::Length if v.abs() >= 1.0 => format!("{} m", fmt_num(v)),
        _ => format_quantity(v, d),
    }
}

/// A key's range in words for the reference page ("1 µm – 10 mm"), "" when it has none.
pub(crate) fn limits_text(doc: &KeyDoc) -> String {
    if doc.kind == Integer {
        let (lo, hi) = integer_bounds(doc.key);
        return if hi < i64::MAX / 2 {
            format!("{lo} – {hi}")
        } else {
            String::new()
        };
    }
    let (Some(l), Quantity(d)) = (limits(doc.key), doc.kind) else {
        return String::new();
    };
    let f = |v: f64| bound_text(v, d, false);
    if l.min > 0.0 {
        format!("{} – {}", f(l.min), f(l.max))
    } else {
        format!("≤ {}", f(l.max))
    }
}

/// Bounds of an integer key (its `limits`), or the whole range of i64.
pub(crate) fn integer_bounds(key: &str) -> (i64, i64) {
    match limits(key) {
        Some(l) => (l.min as i64, l.max as i64),
        None => (i64::MIN, i64::MAX),
    }
}

/// The tables of a configuration file, in the order of the reference page, with their intros.
pub(crate) const TABLES: &[(&str, &str)] = &[
    ("material", "The NiTi alloy: a preset and overrides of any of its values."),
    ("actuator", "The geometry. `kind = \"woven\"` (LGH97 §4.1: disks with notches, fibres crossing every gap) or `\"wire\"` (straight wires in parallel). Woven-only keys on a wire, and wire-only keys on a woven actuator, are errors."),
    ("electrical", "How the fibres are wired."),
    ("environment", "Surroundings and heat transfer."),
    ("load", "What the actuator pulls against. Keys of other kinds are errors."),
    ("antagonist", "Only with `load.kind = \"antagonist\"`: the second actuator, pulling the other way with the sum of lengths fixed. Every key is optional; an unset key copies the main actuator's (`[actuator]`, and `electrical.paths` for `paths`), so an empty table (or none) gives an identical antagonist. If `kind` differs from the main actuator's, nothing is copied."),
    ("antagonist_drive", "Only with `load.kind = \"antagonist\"`: the antagonist's own current, with the keys of `[drive]`; off (cold) by default."),
    ("drive", "The terminal current. Keys that do not apply to the chosen kind are errors."),
    ("simulation", "Duration, output and the integrator."),
    ("control", "Optional: closed-loop control. With this table `simulate` runs a sampled controller instead of `[drive]`: each tick it measures, compares with the set-point, and commands a current, a voltage or a PWM duty; `simulate --tune` chooses PID gains. Keys of another law (`kind`) or profile (`profile`) are errors."),
];

/// Every key, in the order of the reference page.
pub fn schema() -> &'static [KeyDoc] {
    static SCHEMA: OnceLock<Vec<KeyDoc>> = OnceLock::new();
    SCHEMA.get_or_init(|| {
        let leak = |s: String| -> &'static str { Box::leak(s.into_boxed_str()) };
        let mut out: Vec<KeyDoc> = Vec::new();
        for (table, _) in TABLES {
            // the antagonist's tables repeat the keys of the tables declared with `=> TABLE`, with
            // the same kind, unit, kinds and limits; an unset [antagonist] key copies the main
            // actuator's value, an unset [antagonist_drive] key has the drive's default
            let copies = BASE
                .iter()
                .zip(key::ALL)
                .filter_map(|(d, k)| Some((d, k.antagonist()?)))
                .filter(|(_, c)| c.table() == *table);
            let mut copied = false;
            for (d, c) in copies {
                copied = true;
                out.push(KeyDoc {
                    key: c.as_str(),
                    default: if *table == "antagonist" {
                        d.key
                    } else {
                        d.default
                    },
                    doc: leak(format!("The antagonist's `{}`.", d.key)),
                    ..*d
                });
            }
            if !copied {
                out.extend(
                    BASE.iter()
                        .filter(|d| d.key.split('.').next() == Some(*table))
                        .copied(),
                );
            }
        }
        out
    })
}

impl KeyDoc {
    /// The default of a numeric key as an SI value, read from the declared default ("0",
    /// "20 degC", "1 kHz", "200"); None when the key is required or its default is in words
    /// ("none", "from preset"). An antagonist key's default is the default of the key it copies.
    pub fn default_value(&self) -> Option<f64> {
        if self.key.starts_with("antagonist") {
            if let Some(copied) = key_doc(self.default).filter(|d| d.key != self.key) {
                return copied.default_value();
            }
        }
        match self.kind {
            KeyKind::Quantity(d) => crate::units::parse(self.default, d).ok().map(|p| p.value),
            KeyKind::Integer => self.default.parse::<i64>().ok().map(|i| i as f64),
            // a measured default is a number the same in every measure's units ("0")
            KeyKind::Measured(_) => self.default.parse::<f64>().ok(),
            _ => None,
        }
    }

    /// The default of a `true`/`false` key; None when it is in words.
    pub fn default_flag(&self) -> Option<bool> {
        match (self.kind, self.default) {
            (KeyKind::Bool, "true") => Some(true),
            (KeyKind::Bool, "false") => Some(false),
            _ => None,
        }
    }
}

/// The documentation of one dotted key.
pub fn key_doc(key: &str) -> Option<&'static KeyDoc> {
    schema().iter().find(|d| d.key == key)
}
