//! Isobaric thermal cycles: a dead-weight wire with its temperature prescribed along the measured
//! path, the material parameters fitted to the strain, one offset per file.

use super::*;

/// One isobaric curve: a stretch of a file at one stress.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub file: usize,
    /// Stress, Pa.
    pub stress: f64,
    pub temperature: Vec<f64>,
    pub strain: Vec<f64>,
}

/// The curves of isobaric files: a file's stress is the one given with it (`FILE@150MPa`) or its
/// stress column, split into runs of one stress.
pub fn isobaric_curves(files: &[(Dataset, Option<f64>)]) -> Result<Vec<Curve>, CalibrationError> {
    let mut curves = Vec::new();
    for (fi, (d, given)) in files.iter().enumerate() {
        let t = d.require(
            Quantity::Temperature,
            "an isobaric cycle is strain against temperature",
        )?;
        let e = d.require(
            Quantity::Strain,
            "an isobaric cycle is strain against temperature",
        )?;
        let stress: Vec<f64> = match (given, d.column(Quantity::Stress)) {
            (Some(s), _) => vec![*s; d.len()],
            (None, Some(s)) => s.to_vec(),
            (None, None) => {
                return Err(DataError::file(
                    &d.file,
                    None,
                    format!(
                        "no stress: give a stress column ({}) or the stress with the file, e.g. {}@150MPa",
                        Quantity::Stress.names().join(" or "),
                        d.file
                    ),
                )
                .into())
            }
        };
        if let Some(i) = stress.iter().position(|s| s.is_nan() || *s <= 0.0) {
            return Err(DataError {
                file: d.file.clone(),
                line: Some(d.lines[i]),
                column: d.header(Quantity::Stress).map(str::to_string),
                message: "an isobaric cycle needs a positive (tensile) stress".into(),
            }
            .into());
        }
        let mut start = 0;
        for i in 1..=d.len() {
            let split = i == d.len() || (stress[i] - stress[start]).abs() > 0.005 * stress[start];
            if split {
                let n = i - start;
                if n < 3 {
                    return Err(DataError {
                        file: d.file.clone(),
                        line: Some(d.lines[start]),
                        column: d.header(Quantity::Stress).map(str::to_string),
                        message: format!("only {n} rows at this stress: a cycle needs at least 3"),
                    }
                    .into());
                }
                let mean = stress[start..i].iter().sum::<f64>() / n as f64;
                curves.push(Curve {
                    file: fi,
                    stress: mean,
                    temperature: t[start..i].to_vec(),
                    strain: e[start..i].to_vec(),
                });
                start = i;
            }
        }
    }
    Ok(curves)
}

/// The configuration of an isobaric rig: a single wire (150 µm, 100 mm, no prestrain) under a
/// dead weight, of the named material preset; [`isobaric_model`] prescribes its temperature.
pub fn rig_config_text(preset: &str) -> String {
    format!(
        r#"[material]
preset = "{preset}"
[actuator]
kind = "wire"
diameter = "150 um"
length = "100 mm"
count = 1
prestrain = "0 %"
[load]
kind = "force"
force = "1 N"
[drive]
kind = "off"
[simulation]
duration = "1 s"
rtol = 1e-8
atol_temperature = "1e-6 K"
"#
    )
}

/// The rig of [`rig_config_text`] with the material, kinetics and sublayers of `base`.
pub fn isobaric_rig(base: &Scenario) -> Result<Scenario, CalibrationError> {
    let cfg = Config::from_str("isobaric rig", &rig_config_text("flexinol-lt"), None)
        .map_err(|e| CalibrationError::Input(e.to_string()))?;
    let mut sc = cfg
        .build()
        .map_err(|e| CalibrationError::Input(e.to_string()))?
        .scenario;
    sc.material = base.material.clone();
    sc.simulation.kinetics = base.simulation.kinetics;
    sc.simulation.sublayers = base.simulation.sublayers;
    sc.name = base.name.clone();
    Ok(sc)
}

/// The area that carries the dead weight in [`isobaric_rig`], m².
pub(super) fn rig_area(sc: &Scenario) -> f64 {
    match &sc.actuator.geometry {
        crate::model::geometry::Geometry::Wire(w) => {
            std::f64::consts::PI / 4.0 * w.diameter * w.diameter
        }
        _ => f64::NAN,
    }
}

/// Drops the points of a piecewise-linear path that lie on the line through their neighbours
/// (a linear ramp keeps only its ends): each kept point is a breakpoint of the integrator.
pub fn compress_path(points: &[(f64, f64)], tol: f64) -> Vec<(f64, f64)> {
    if points.len() <= 2 {
        return points.to_vec();
    }
    let mut out = vec![points[0]];
    let mut anchor = 0;
    for i in 1..points.len() - 1 {
        // the segment anchor → i+1 must pass within tol of every point between
        let (t0, v0) = points[anchor];
        let (t1, v1) = points[i + 1];
        let ok = (anchor + 1..=i).all(|k| {
            let (t, v) = points[k];
            let lin = v0 + (v1 - v0) * (t - t0) / (t1 - t0);
            (lin - v).abs() <= tol
        });
        if !ok {
            out.push(points[i]);
            anchor = i;
        }
    }
    out.push(*points.last().unwrap());
    out
}

/// Linear interpolation of a trace column at t (held at the ends).
pub(super) fn interpolate(samples: &[Sample], t: f64, f: impl Fn(&Sample) -> f64) -> f64 {
    let i = samples.partition_point(|s| s.time < t);
    if i == 0 {
        return f(&samples[0]);
    }
    if i >= samples.len() {
        return f(samples.last().unwrap());
    }
    let (a, b) = (&samples[i - 1], &samples[i]);
    let w = if b.time > a.time {
        (t - a.time) / (b.time - a.time)
    } else {
        1.0
    };
    f(a) + w * (f(b) - f(a))
}

/// The model's strain along one curve's temperature path at its stress, piecewise linear through the
/// measured temperatures: the rig's material, kinetics and stress–strain law evaluated along the path
/// without a clock (`smasim_core::isobaric::strain_path`, which [`isobaric_model_integrated`] equals
/// to the integrator's tolerance).
pub fn isobaric_model(rig: &Scenario, curve: &Curve) -> crate::Result<Vec<f64>> {
    rig.validate().map_err(smasim_core::Error::from)?;
    smasim_core::isobaric::strain_path(
        &rig.material,
        rig.simulation.kinetics,
        rig.simulation.sublayers,
        curve.stress,
        &curve.temperature,
    )
}

/// [`isobaric_model`] by time integration: the rig simulated with the temperature prescribed. The
/// model is rate-independent under a prescribed temperature (quasi-static, no thermal lag), so the
/// path's timing is free: one second per data point puts a trace row on every point.
pub fn isobaric_model_integrated(rig: &Scenario, curve: &Curve) -> crate::Result<Vec<f64>> {
    let mut sc = rig.clone();
    let n = curve.temperature.len();
    let points: Vec<(f64, f64)> = curve
        .temperature
        .iter()
        .enumerate()
        .map(|(i, t)| (i as f64, *t))
        .collect();
    sc.drive = Drive::Table {
        points: compress_path(&points, 1e-9),
    };
    sc.supply = Supply {
        source: Source::Temperature,
        ..Supply::default()
    };
    sc.load = Load::Force {
        force: curve.stress * rig_area(&sc),
    };
    sc.environment.ambient = curve.temperature[0];
    sc.simulation.duration = (n - 1).max(1) as f64;
    sc.simulation.output_interval = 1.0;
    let out = simulate(&sc)?;
    Ok((0..n)
        .map(|i| interpolate(&out.samples, i as f64, |s| s.strain))
        .collect())
}

/// What an isobaric fit varies.
#[derive(Debug, Clone, Default)]
pub struct IsobaricSpec {
    /// Add the moduli.
    pub moduli: bool,
    /// Further parameters (any [`Param`] key), or new bounds for default ones.
    pub extra: Vec<Request>,
    /// Keys left at their start values.
    pub fixed: Vec<String>,
}

/// Fits the material of `base` to isobaric cycles: strain offsets per file and the material
/// parameters of [`ISOBARIC_PARAMS`] (with [`ISOBARIC_MODULI`] on request) that apply.
pub fn isobaric(
    base: &Scenario,
    files: &[(Dataset, Option<f64>)],
    spec: &IsobaricSpec,
    settings: &Settings,
) -> Result<Calibration, CalibrationError> {
    let began = Instant::now();
    let curves = isobaric_curves(files)?;
    let rig = isobaric_rig(base)?;
    let (params, explicit_bounds) = isobaric_param_table(&rig, spec)?;
    require_two_stresses(&curves, files, &params)?;
    let mut keys: Vec<String> = params.iter().map(|p| p.key().to_string()).collect();
    let mut starts: Vec<f64> = params.iter().map(|p| p.get(&rig).unwrap()).collect();
    let mut explicit: Vec<bool> = params
        .iter()
        .map(|p| explicit_bounds.iter().any(|(q, _)| q == p))
        .collect();
    let mut bounds = param_bounds(&params, &starts, &explicit_bounds);
    let np = params.len();
    // one strain offset per file, started at the mean misfit of the start model
    let rig_ref = &rig;
    for ((d, _), off) in files.iter().zip(start_offsets(rig_ref, &curves, files)?) {
        keys.push(format!("offset[{}]", d.file));
        starts.push(off);
        bounds.push(Bound::new(off - 0.1, off + 0.1));
        explicit.push(false);
    }
    let m: usize = curves.iter().map(|c| c.strain.len()).sum();
    let names: Vec<&str> = files.iter().map(|(d, _)| d.file.as_str()).collect();
    require_more_points(&names.join(", "), m, keys.len())?;
    let pairs = Pairs::find(&keys, &explicit);
    let (u0, ubounds) = pairs.internal(&starts, &bounds);
    let eval = |u: &[f64]| -> Result<Vec<Vec<f64>>, String> {
        let x = pairs.external(u);
        let mut sc = rig_ref.clone();
        let values: Vec<(Param, f64)> = params.iter().copied().zip(x.iter().copied()).collect();
        Param::set_many(&mut sc, &values).map_err(|e| e.to_string())?;
        curves
            .iter()
            .map(|c| {
                isobaric_model(&sc, c)
                    .map(|v| v.into_iter().map(|e| e + x[np + c.file]).collect())
                    .map_err(|e| e.to_string())
            })
            .collect()
    };
    let residuals = |x: &[f64], r: &mut [f64]| -> Result<(), String> {
        let model = eval(x)?;
        let mut k = 0;
        for (c, mv) in curves.iter().zip(&model) {
            for (a, b) in mv.iter().zip(&c.strain) {
                r[k] = a - b;
                k += 1;
            }
        }
        Ok(())
    };
    let sol = least_squares_observed(
        &residuals,
        m,
        &u0,
        &ubounds,
        &settings.options,
        settings.observe,
    )?;
    let model = eval(&sol.x).map_err(CalibrationError::Input)?;
    let sol = pairs.externalize(sol);
    let series = isobaric_series(files, &curves, model);
    let parameters = fitted(&keys, &starts, &bounds, &sol, np);
    Ok(Calibration {
        parameters,
        solution: sol,
        series,
        elapsed_s: began.elapsed().as_secs_f64(),
        scaled: false,
    })
}

/// The parameters a fit varies, and the bounds given for some of them.
type ParamTable = (Vec<Param>, Vec<(Param, Bound)>);

/// The material parameters an isobaric fit varies on `rig` ([`ISOBARIC_PARAMS`], the moduli and
/// `--param` keys on request, less the `--fix` keys and those the rig lacks), with the bounds
/// `--param` gave explicitly.
fn isobaric_param_table(
    rig: &Scenario,
    spec: &IsobaricSpec,
) -> Result<ParamTable, CalibrationError> {
    let mut params: Vec<Param> = isobaric_params(rig.simulation.sublayers).to_vec();
    // a configuration whose bands widen with stress fits each boundary's slope (PHYSICS §2.1); a
    // rigid one fits one slope per phase, which carries the other boundary with it
    let m = &rig.material;
    for (own, other, own_value, other_value) in [
        (
            Param::StressSlopeAustenite,
            Param::StressSlopeAusteniteFinish,
            m.stress_slope_austenite,
            m.stress_slope_austenite_finish,
        ),
        (
            Param::StressSlopeMartensite,
            Param::StressSlopeMartensiteStart,
            m.stress_slope_martensite,
            m.stress_slope_martensite_start,
        ),
    ] {
        if own_value != other_value && params.contains(&own) && !params.contains(&other) {
            params.push(other);
        }
    }
    if spec.moduli {
        params.extend_from_slice(ISOBARIC_MODULI);
    }
    let mut explicit_bounds: Vec<(Param, Bound)> = Vec::new();
    for r in &spec.extra {
        let p = Param::from_key(&r.key).ok_or_else(|| {
            CalibrationError::Input(format!(
                "--param `{}`: an isobaric fit varies scenario parameters (material.*), and this key is not one",
                r.key
            ))
        })?;
        if !params.contains(&p) {
            params.push(p);
        }
        if let Some(b) = r.bound {
            explicit_bounds.push((p, b));
        }
    }
    for f in &spec.fixed {
        let k = canonical_key(f);
        if Param::from_key(&k).is_none() {
            return Err(CalibrationError::Input(format!(
                "--fix `{f}`: not a parameter of an isobaric fit ({})",
                params
                    .iter()
                    .map(|p| p.key())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    }
    params.retain(|p| !spec.fixed.iter().any(|f| canonical_key(f) == p.key()));
    params.retain(|p| p.get(rig).is_some());
    Ok((params, explicit_bounds))
}

/// Each parameter's search box: the one `--param` gave, else the default around its start.
fn param_bounds(
    params: &[Param],
    starts: &[f64],
    explicit_bounds: &[(Param, Bound)],
) -> Vec<Bound> {
    params
        .iter()
        .zip(starts)
        .map(|(p, &s)| {
            explicit_bounds
                .iter()
                .find(|(q, _)| q == p)
                .map(|(_, b)| *b)
                .unwrap_or_else(|| default_bound(p.dimension(), s))
        })
        .collect()
}

/// A slope (and σ_H) needs two stresses: an error naming the `--fix` flags when every curve is at
/// one stress and `params` holds one of [`MULTI_STRESS`].
fn require_two_stresses(
    curves: &[Curve],
    files: &[(Dataset, Option<f64>)],
    params: &[Param],
) -> Result<(), CalibrationError> {
    let mut stresses: Vec<f64> = curves.iter().map(|c| c.stress).collect();
    stresses.sort_by(f64::total_cmp);
    stresses.dedup_by(|a, b| (*a - *b).abs() <= 0.005 * b.abs());
    let multi: Vec<Param> = params
        .iter()
        .copied()
        .filter(|p| MULTI_STRESS.contains(p))
        .collect();
    if stresses.len() < 2 && !multi.is_empty() {
        let files: Vec<&str> = files.iter().map(|(d, _)| d.file.as_str()).collect();
        let fixes: Vec<String> = multi.iter().map(|p| format!("--fix {}", p.key())).collect();
        return Err(DataError::file(
            &files.join(", "),
            None,
            format!(
                "every curve is at one stress ({:.4} MPa): the stress slopes and the orientation stress need cycles at two or more stresses (or {})",
                stresses[0] / 1e6,
                fixes.join(" ")
            ),
        )
        .into());
    }
    Ok(())
}

/// Each file's start strain offset: the mean misfit (measured − model) of the start model over
/// that file's curves.
fn start_offsets(
    rig: &Scenario,
    curves: &[Curve],
    files: &[(Dataset, Option<f64>)],
) -> Result<Vec<f64>, CalibrationError> {
    let mut offsets = Vec::with_capacity(files.len());
    for (fi, (d, _)) in files.iter().enumerate() {
        let mut sum = 0.0;
        let mut n = 0usize;
        for c in curves.iter().filter(|c| c.file == fi) {
            let m = isobaric_model(rig, c).map_err(|e| {
                CalibrationError::Input(format!(
                    "{}: the start model cannot be evaluated: {e}",
                    d.file
                ))
            })?;
            sum += c.strain.iter().zip(&m).map(|(a, b)| a - b).sum::<f64>();
            n += m.len();
        }
        offsets.push(sum / n as f64);
    }
    Ok(offsets)
}

/// The fitted model's strain against each curve's measurement, one series per curve.
fn isobaric_series(
    files: &[(Dataset, Option<f64>)],
    curves: &[Curve],
    model: Vec<Vec<f64>>,
) -> Vec<SeriesFit> {
    curves
        .iter()
        .zip(model)
        .map(|(c, mv)| {
            let rms = rms_diff(&mv, &c.strain);
            SeriesFit {
                label: format!(
                    "{} at {} MPa",
                    files[c.file].0.file,
                    fmt_num(c.stress / 1e6)
                ),
                quantity: Quantity::Strain,
                x: c.temperature.clone(),
                x_quantity: Quantity::Temperature,
                measured: c.strain.clone(),
                model: mv,
                residual_rms: rms,
            }
        })
        .collect()
}

pub(super) fn rms_diff(a: &[f64], b: &[f64]) -> f64 {
    let s: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    (s / a.len().max(1) as f64).sqrt()
}

pub(super) fn fitted(
    keys: &[String],
    starts: &[f64],
    bounds: &[Bound],
    sol: &Solution,
    config_keys: usize,
) -> Vec<Fitted> {
    keys.iter()
        .enumerate()
        .map(|(i, k)| {
            let (dimension, unit) = if i < config_keys {
                match key_doc(k) {
                    Some(d) => match d.kind {
                        KeyKind::Quantity(dim) => (dim, d.unit.to_string()),
                        _ => (Dimension::Dimensionless, String::new()),
                    },
                    None => (Dimension::Dimensionless, String::new()),
                }
            } else {
                (Dimension::Dimensionless, String::new())
            };
            Fitted {
                key: k.clone(),
                dimension,
                unit,
                value: sol.x[i],
                start: starts[i],
                bound: bounds[i],
                std_error: sol.std_error[i],
                ci95: sol.ci95[i],
                unidentified: sol.unidentified[i],
                at_bound: sol.at_bound[i],
                is_config_key: i < config_keys,
            }
        })
        .collect()
}
