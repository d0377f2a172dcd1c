//! Quantities typed by a user ("2 N", "4 mm", "300 g"), read in SI within a range; the errors name
//! the option (`--force`) they came from, as the command line spells it.

use smasim_core::units::Dimension;
use smasim_core::Error;

/// A quantity with a unit, in SI; the error names the option.
pub fn quantity(flag: &str, text: &str, dim: Dimension) -> Result<f64, Error> {
    smasim_core::units::parse(text, dim)
        .map(|p| p.value)
        .map_err(|e| Error::Input(format!("--{flag} `{text}`: {e}")))
}

/// As [`quantity`], within [lo, hi] (outside it a search has no meaning: a 1e300 m envelope would
/// have a 1e300 m notch circle and a 1e-301° angle): the error names the option and the range.
pub fn quantity_in(flag: &str, text: &str, dim: Dimension, lo: f64, hi: f64) -> Result<f64, Error> {
    within(flag, text, quantity(flag, text, dim)?, dim, lo, hi)
}

/// A force or a hanging mass (its weight m g_n, as a configuration's `[load] force` takes it), N,
/// within [lo, hi]; the error names the option.
pub fn force_in(flag: &str, text: &str, lo: f64, hi: f64) -> Result<f64, Error> {
    let v = smasim_config::config::force_or_weight(text)
        .map(|p| p.value)
        .map_err(|e| Error::Input(format!("--{flag} `{text}`: {e}")))?;
    within(flag, text, v, Dimension::Force, lo, hi)
}

/// `v` (from `text` for `--flag`) if it lies in [lo, hi], else an error that names the range.
fn within(flag: &str, text: &str, v: f64, dim: Dimension, lo: f64, hi: f64) -> Result<f64, Error> {
    if v >= lo && v <= hi {
        return Ok(v);
    }
    let f = |x: f64| match dim {
        Dimension::Temperature => format!("{} K", smasim_core::units::fmt_num(x)),
        Dimension::Time => format!("{} s", smasim_core::units::fmt_num(x)),
        _ => smasim_core::units::format_quantity(x, dim),
    };
    Err(Error::Input(format!(
        "--{flag} `{text}`: expected {} from {} to {}",
        dim.name(),
        f(lo),
        f(hi)
    )))
}

/// An optional limit: absent (the default), `none` (lifted) or a quantity within [lo, hi].
pub fn limit(
    flag: &str,
    text: &Option<String>,
    dim: Dimension,
    lo: f64,
    hi: f64,
    default: Option<f64>,
) -> Result<Option<f64>, Error> {
    match text.as_deref() {
        None => Ok(default),
        Some(t) if t.trim().eq_ignore_ascii_case("none") => Ok(None),
        Some(t) => quantity_in(flag, t, dim, lo, hi).map(Some),
    }
}

/// Fibre (wire) diameters from a list of lengths (`--fiber`), or None for an empty list; each
/// given once ([`distinct_values`]).
pub fn fiber_diameters(list: &[String]) -> Result<Option<Vec<f64>>, Error> {
    if list.is_empty() {
        return Ok(None);
    }
    let values: Vec<f64> = list
        .iter()
        .map(|f| quantity_in("fiber", f, Dimension::Length, 1e-6, 1e-2))
        .collect::<Result<_, _>>()?;
    distinct_values("fiber", list, &values)?;
    Ok(Some(values))
}

/// An absolute temperature given to a flag, K, from `MIN_TEMPERATURE` to 1000 K: it must carry its
/// unit (a plain "20" would be 20 K, where 20 °C is meant).
pub fn temperature_flag(flag: &str, text: &str) -> Result<f64, Error> {
    if text.trim().parse::<f64>().is_ok() {
        return Err(Error::Input(format!(
            "--{flag} `{}`: a temperature needs its unit (\"{0} degC\" or \"{0} K\")",
            text.trim()
        )));
    }
    quantity_in(
        flag,
        text,
        Dimension::Temperature,
        smasim_config::config::MIN_TEMPERATURE,
        1000.0,
    )
}

/// Most values one list flag (`--fiber 100 um,200 um`) takes: each is a search of its own.
pub const MAX_LIST_VALUES: usize = 64;

/// Refuses a list flag whose values repeat (the same value written twice, or as "100 um" and
/// "0.1 mm": one search done twice) or number more than [`MAX_LIST_VALUES`].
pub fn distinct_values(flag: &str, texts: &[String], values: &[f64]) -> Result<(), Error> {
    if values.len() > MAX_LIST_VALUES {
        return Err(Error::Input(format!(
            "--{flag}: {} values given; at most {MAX_LIST_VALUES} are accepted",
            values.len()
        )));
    }
    for (i, v) in values.iter().enumerate() {
        if let Some(j) = values[..i]
            .iter()
            .position(|w| (v - w).abs() <= 1e-12 * v.abs().max(w.abs()))
        {
            return Err(Error::Input(format!(
                "--{flag}: `{}` repeats `{}`; give each value once",
                texts[i].trim(),
                texts[j].trim()
            )));
        }
    }
    Ok(())
}

fn no_preset(name: &str) -> Error {
    Error::Input(format!(
        "--material `{name}`: no such preset ({})",
        smasim_config::config::PRESET_NAMES.join(", ")
    ))
}

/// The material preset of that name (`--material`).
pub fn material(name: &str) -> Result<smasim_core::model::material::Material, Error> {
    smasim_config::config::preset(name)
        .map(|p| p.material)
        .ok_or_else(|| no_preset(name))
}

/// The stress–strain law and kinetics a configuration of preset `name` builds to when its
/// `[simulation]` leaves them unset (the preset's `[preset] sublayers` and `kappa`).
pub fn preset_model(name: &str) -> Result<smasim_core::design::Model, Error> {
    smasim_config::config::preset(name)
        .map(|p| p.model())
        .ok_or_else(|| no_preset(name))
}

/// Convection in the named fluid (`--medium`): natural in a still fluid, or blended with a
/// cross-flow of `flow` (`--flow-speed`, "2 m/s"; 0 is a still fluid).
pub fn medium(
    name: &str,
    flow: Option<&str>,
) -> Result<smasim_core::model::thermal::Cooling, Error> {
    use smasim_core::model::thermal::{Cooling, Fluid};
    let Some(fluid) = Fluid::from_name(name) else {
        return Err(Error::Input(format!(
            "--medium `{name}`: expected air, water or oil"
        )));
    };
    let speed = match flow {
        Some(text) => {
            let v = quantity("flow-speed", text, Dimension::Speed)?;
            if v == 0.0 {
                0.0
            } else {
                quantity_in("flow-speed", text, Dimension::Speed, 1e-6, 100.0)?
            }
        }
        None => 0.0,
    };
    Ok(Cooling::medium(fluid, speed))
}

/// The `[environment]` lines of a written configuration that name its fluid: `medium`, and
/// `flow_speed` when `cooling` is a cross-flow.
pub fn medium_lines(medium: &str, cooling: &smasim_core::model::thermal::Cooling) -> String {
    match cooling.flow() {
        Some((_, v)) => format!("medium = \"{medium}\"\nflow_speed = {v:?}   # m/s"),
        None => format!("medium = \"{medium}\""),
    }
}
