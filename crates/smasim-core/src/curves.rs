//! Force–displacement curves of an actuator at fixed martensite fractions or temperatures
//! (LGH97 Figs. 7, 10, 11). Displacement is the extension from the memorized (zero-strain) length.

use crate::model::constitutive::Constitutive;
use crate::model::material::Material;
use crate::model::phase::Kinetics;
use crate::scenario::Scenario;

/// What each curve holds fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Family {
    /// A martensite fraction ξ.
    Fraction(f64),
    /// A temperature (K), with ξ on the major heating branch at the fibre's own stress.
    Temperature(f64),
}

/// One point of a curve, SI.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CurvePoint {
    pub displacement_m: f64,
    pub force_N: f64,
    pub strain: f64,
    pub stress_Pa: f64,
    pub martensite_fraction: f64,
}

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub family: Family,
    pub points: Vec<CurvePoint>,
}

/// Refuses curves with a non-finite point (`Error::Run` naming the curve and the extension):
/// nothing should be written from them.
pub fn ensure_finite(curves: &[Curve]) -> crate::Result<()> {
    for c in curves {
        let finite = |p: &&CurvePoint| {
            [
                p.displacement_m,
                p.force_N,
                p.strain,
                p.stress_Pa,
                p.martensite_fraction,
            ]
            .iter()
            .all(|x| x.is_finite())
        };
        if let Some(p) = c.points.iter().find(|p| !finite(p)) {
            return Err(crate::Error::Run(format!(
                "the curve {} is not finite at an extension of {}: nothing written",
                match c.family {
                    Family::Fraction(x) => format!("ξ = {x}"),
                    Family::Temperature(t) =>
                        format!("at {:.1} °C", t - crate::constants::ZERO_CELSIUS),
                },
                crate::units::format_quantity(p.displacement_m, crate::units::Dimension::Length)
            )));
        }
    }
    Ok(())
}

/// Extensions from 0 to `max` in `n` points with `include` (the rest extension) always among them.
pub fn extensions(max: f64, n: usize, include: Option<f64>) -> Vec<f64> {
    extension_range(0.0, max, n, include)
}

/// Extensions from `a` to `b` in `n` points, plus `include` when it lies inside, sorted.
pub fn extension_range(a: f64, b: f64, n: usize, include: Option<f64>) -> Vec<f64> {
    let n = n.max(2);
    let mut v: Vec<f64> = (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect();
    if let Some(x) = include {
        if x >= a.min(b)
            && x <= a.max(b)
            && !v
                .iter()
                .any(|&y| (y - x).abs() <= 1e-12 * b.abs().max(1e-12))
        {
            v.push(x);
        }
    }
    v.sort_by(f64::total_cmp);
    v
}

/// Fraction on the major heating branch at temperature T and strain ε, solving ξ = F_A(u_A(T, SS(ε, ξ)))
/// (u_A = T − (σ − σ_ref)/C_A with one slope, PHYSICS §2.1) by Brent's method (roots crate) on [0, 1];
/// the residual is monotone in ξ (PHYSICS §3).
pub fn fraction_at_temperature(
    law: &Constitutive,
    kin: &Kinetics,
    material: &Material,
    temp: f64,
    strain: f64,
) -> f64 {
    let r = |xi: f64| {
        xi - kin.heating_branch(
            material
                .effective_temperatures(temp, law.stress(strain, xi).stress)
                .0,
        )
    };
    if r(0.0) >= 0.0 {
        return 0.0;
    }
    if r(1.0) <= 0.0 {
        return 1.0;
    }
    let mut conv = roots::SimpleConvergency {
        eps: 1e-14,
        max_iter: 200,
    };
    // bracketed by the two checks above, so Brent cannot fail to bracket; fall back to the midpoint
    roots::find_root_brent(0.0, 1.0, r, &mut conv).unwrap_or(0.5)
}

/// Force–displacement curves of the scenario's actuator for each family member at the given extensions (m).
pub fn curves(sc: &Scenario, families: &[Family], extensions: &[f64]) -> Vec<Curve> {
    let law = Constitutive::with_sublayers(&sc.material, sc.simulation.sublayers);
    let kin = Kinetics::new(sc.simulation.kinetics, &sc.material);
    let spec = &sc.actuator;
    let la = spec.geometry.memorized_length();
    families
        .iter()
        .map(|&family| {
            let points = extensions
                .iter()
                .map(|&x| {
                    let length = la + x;
                    let strain = spec.geometry.kinematics(length).strain;
                    let xi = match family {
                        Family::Fraction(xi) => xi,
                        Family::Temperature(t) => {
                            fraction_at_temperature(&law, &kin, &sc.material, t, strain)
                        }
                    };
                    let m = spec.mechanics(&law, length, xi);
                    CurvePoint {
                        displacement_m: x,
                        force_N: m.force,
                        strain: m.kin.strain,
                        stress_Pa: m.stress,
                        martensite_fraction: xi,
                    }
                })
                .collect();
            Curve { family, points }
        })
        .collect()
}
