//! The constants and limits the code refers to, in one place (SI: Pa, K, –).

/// 0 °C in kelvin.
pub const ZERO_CELSIUS: f64 = 273.15;
/// The default ambient, 20 °C, K.
pub const ROOM_TEMPERATURE: f64 = ZERO_CELSIUS + 20.0;
/// Stefan–Boltzmann constant σ_SB, W/(m²·K⁴).
pub const STEFAN_BOLTZMANN: f64 = 5.670_374_419e-8;
/// Standard gravity g, m/s².
pub const GRAVITY: f64 = 9.806_65;

/// Long-life design stress of NiTi fibres (Dynalloy "maximum safe stress"), Pa.
pub const LONG_LIFE_STRESS: f64 = 172e6;
/// Strain above which fatigue life drops sharply, –.
pub const LONG_LIFE_STRAIN: f64 = 0.04;
/// Surface temperature at which `thermal_a` and the time constant are quoted, K (PHYSICS §1).
pub const THERMAL_REFERENCE_TEMPERATURE: f64 = 90.0 + ZERO_CELSIUS;
/// Fibre temperature above which a run or a check warns (the wire ages; NiTi melts at ≈ 1310 °C), K.
pub const HOT_WARNING_TEMPERATURE: f64 = 200.0 + ZERO_CELSIUS;
/// The steady temperature rise the comparisons' nominal current produces, K.
pub const NOMINAL_STEADY_RISE: f64 = 200.0;

/// Default `[simulation] max_temperature`: 500 °C, NiTi's shape-setting (annealing) temperature; above
/// it the trained shape and the transformation temperatures change within minutes (and oxide and
/// insulation fail), so a run that gets there describes a destroyed actuator. K.
pub const DEFAULT_MAX_TEMPERATURE: f64 = 500.0 + ZERO_CELSIUS;
/// Default `[simulation] max_steps`: ten million steps, about a minute of work.
pub const DEFAULT_MAX_STEPS: u64 = 10_000_000;
