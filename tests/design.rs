//! Design search (LGH97 §4.1, Fig. 6): roots against hand calculations, every reported design
//! re-evaluated through `ActuatorSpec::mechanics`, exactness against brute force, the paper's
//! microgripper and muscle, and the reasons given when nothing is feasible.

use smasim::design::kernel::{self, Hot};
use smasim::design::*;
use smasim::model::actuator::ActuatorSpec;
use smasim::model::constitutive::Constitutive;
use smasim::model::material::Material;
use smasim::model::thermal::{Cooling, Fluid};
use std::f64::consts::PI;
use std::sync::atomic::{AtomicU64, Ordering};

/// LGH97-calibrated NiTi [PHYSICS §7]: E_A = 17 GPa (hot σ = E_A ε), E_M = 17 GPa, σ_y 50 MPa,
/// E_T 0.83 GPa, ε_L 4 %, E_D 16.8 GPa, ρ = 6450 kg/m³.
fn lgh97() -> Material {
    Material {
        name: "lgh97".into(),
        transformation_strain_max: 0.04,
        orientation_stress: 20e6,
        ..smasim_core::test_models::material()
    }
}

const E_A: f64 = 17e9;

fn area(d: f64) -> f64 {
    PI * d * d / 4.0
}

/// Hand-written exact relations [PHYSICS §4] with the linear hot branch, independent of the crate:
/// F = 2 N_n s E_A (d/l)(l/l_A − 1), l = √(d² + c²), l_A = √((d − δ)² + c²).
fn hand_force(notches: u32, fiber: f64, c: f64, d: f64, delta: f64) -> (f64, f64) {
    let l = (d * d + c * c).sqrt();
    let la = ((d - delta) * (d - delta) + c * c).sqrt();
    let eps = l / la - 1.0;
    (2.0 * notches as f64 * area(fiber) * E_A * d / l * eps, eps)
}

fn microgripper_a() -> Choice {
    Choice {
        fiber_diameter: 100e-6,
        disks: 5,
        notches: 4,
        offset_angle: 90f64.to_radians(),
        notch_diameter: 6e-3,
        disk_thickness: 0.0,
    }
}

fn muscle_class(fiber: f64) -> Choice {
    Choice {
        fiber_diameter: fiber,
        disks: 35,
        notches: 24,
        offset_angle: 90f64.to_radians(),
        notch_diameter: 15e-3,
        disk_thickness: 1.03e-3,
    }
}

/// Fig. 6 (left), both roots by hand. Chord c = D sin(β/2) = 12 mm · sin 30° = 6 mm, one cell
/// (2 disks, t = 0), stroke δ = 0.7 mm, 4 notches of 100 µm fibre. At the rest gap d = 3.2 mm the
/// memorized gap is 2.5 mm and both segments are Pythagorean:
///   l   = √(3.2² + 6²) = √(10.24 + 36) = √46.24 = 6.8 mm,
///   l_A = √(2.5² + 6²) = √(6.25 + 36)  = √42.25 = 6.5 mm,
///   ε = 6.8/6.5 − 1 = 3/65,  sin α = 3.2/6.8 = 8/17,
///   F = 2 N_n s E_A sin α ε = 8 s · 17 GPa · (8/17)(3/65) = 8 s · 24/65 GPa
///     = 8 · 7.853 981 6e-9 m² · 3.692 307 7e8 Pa = 23.1994 N.
/// So for F_req = 8 s · 24/65 GPa the shorter root is exactly L = 3.2 mm. The peak lies near
/// d ≈ √2 c (δ ≪ c), on the far side of which the longer root must satisfy the same closed form.
#[test]
fn fig6_both_roots_match_the_hand_calculation() {
    let m = lgh97();
    let choice = Choice {
        fiber_diameter: 100e-6,
        disks: 2,
        notches: 4,
        offset_angle: 60f64.to_radians(),
        notch_diameter: 12e-3,
        disk_thickness: 0.0,
    };
    let s = area(100e-6);
    let f_req = 8.0 * s * 24.0 / 65.0 * 1e9;
    assert!((f_req - 23.1994).abs() < 1e-4, "hand arithmetic: {f_req}");
    let r = length_roots(&m, &choice, 0.7e-3, f_req).unwrap();
    let short = r.shorter_m.expect("a shorter root");
    let long = r.longer_m.expect("a longer root");
    assert!((short - 3.2e-3).abs() < 1e-12, "shorter root {short}");
    // The longer root satisfies the hand formula, on the other side of the peak.
    let (f_long, _) = hand_force(4, 100e-6, 6e-3, long, 0.7e-3);
    assert!((f_long / f_req - 1.0).abs() < 1e-10, "F(long) = {f_long}");
    assert!(short < r.max_force_length_m && r.max_force_length_m < long);
    // Peak: between √2 c − δ and √2 c + δ for this δ/c; larger than F_req.
    let peak = r.max_force_length_m;
    assert!((peak - 2f64.sqrt() * 6e-3).abs() < 0.7e-3, "peak at {peak}");
    assert!(r.max_force_N > f_req);
    let (f_peak, _) = hand_force(4, 100e-6, 6e-3, peak, 0.7e-3);
    for x in [0.999, 1.001] {
        assert!(hand_force(4, 100e-6, 6e-3, peak * x, 0.7e-3).0 < f_peak);
    }
    // Through ActuatorSpec::mechanics the same two lengths pull F_req, and between them more.
    for l in [short, long] {
        let f = force_at_stroke(&m, &choice, 0.7e-3, l).unwrap().force_N;
        assert!((f / f_req - 1.0).abs() < 1e-9, "F({l}) = {f}");
    }
    for l in [short * 1.01, 0.5 * (short + long), long * 0.99] {
        assert!(force_at_stroke(&m, &choice, 0.7e-3, l).unwrap().force_N > f_req);
    }
    for l in [short * 0.99, long * 1.01] {
        assert!(force_at_stroke(&m, &choice, 0.7e-3, l).unwrap().force_N < f_req);
    }
}

/// Same weave with four cells and 0.5 mm disks: every length scales as L = 4 d + 5 t, so the
/// shorter root is 4 · 3.2 + 5 · 0.5 = 15.3 mm for a 4 · 0.7 = 2.8 mm stroke.
#[test]
fn fig6_roots_scale_with_cells_and_disk_thickness() {
    let m = lgh97();
    let choice = Choice {
        fiber_diameter: 100e-6,
        disks: 5,
        notches: 4,
        offset_angle: 60f64.to_radians(),
        notch_diameter: 12e-3,
        disk_thickness: 0.5e-3,
    };
    let f_req = 8.0 * area(100e-6) * 24.0 / 65.0 * 1e9;
    let r = length_roots(&m, &choice, 2.8e-3, f_req).unwrap();
    assert!((r.shorter_m.unwrap() - 15.3e-3).abs() < 1e-11);
    let one = length_roots(
        &m,
        &Choice {
            disks: 2,
            disk_thickness: 0.0,
            ..choice
        },
        0.7e-3,
        f_req,
    )
    .unwrap();
    assert!((r.longer_m.unwrap() - (4.0 * one.longer_m.unwrap() + 2.5e-3)).abs() < 1e-10);
    assert!((r.max_force_N / one.max_force_N - 1.0).abs() < 1e-9);
}

/// Fig. 6 curves: F(L) rises to an interior maximum and falls; the roots bracket F ≥ F_req; F(N)
/// at fixed length is computed through the same mechanics path.
#[test]
fn fig6_curves_have_an_interior_maximum_and_agree_with_the_roots() {
    let m = lgh97();
    let a = microgripper_a();
    let lengths: Vec<f64> = (1..=400).map(|i| 0.3e-3 + i as f64 * 0.25e-3).collect();
    let curve = force_vs_length(&m, &a, 0.3e-3, &lengths).unwrap();
    assert_eq!(curve.len(), 400);
    let (imax, pmax) = curve
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.force_N.total_cmp(&y.1.force_N))
        .unwrap();
    assert!(imax > 0 && imax < curve.len() - 1, "interior maximum");
    assert!(curve[..imax]
        .windows(2)
        .all(|w| w[0].force_N < w[1].force_N));
    assert!(curve[imax..]
        .windows(2)
        .all(|w| w[0].force_N > w[1].force_N));
    let r = length_roots(&m, &a, 0.3e-3, 5.0).unwrap();
    assert!(r.max_force_N >= pmax.force_N * (1.0 - 1e-12));
    assert!((r.max_force_length_m - pmax.length_m).abs() < 0.25e-3);
    for p in &curve {
        let inside = p.length_m >= r.shorter_m.unwrap() && p.length_m <= r.longer_m.unwrap();
        assert_eq!(
            inside,
            p.force_N >= 5.0,
            "at {} m: {} N",
            p.length_m,
            p.force_N
        );
    }
    // Fig. 6 (right): force against the number of disks at 13 mm.
    let by_disks = force_vs_disks(&m, &a, 0.3e-3, 13e-3, 2..=30).unwrap();
    assert_eq!(by_disks.len(), 29);
    for p in &by_disks {
        let c = Choice {
            disks: p.disks,
            ..a
        };
        let f = force_at_stroke(&m, &c, 0.3e-3, 13e-3).unwrap();
        assert_eq!(f.force_N, p.force_N);
        let (h, _) = hand_force(4, 100e-6, a.chord(), p.gap_m, 0.3e-3 / (p.disks - 1) as f64);
        assert!((h / p.force_N - 1.0).abs() < 1e-12);
    }
    let five = by_disks.iter().find(|p| p.disks == 5).unwrap();
    assert!((five.force_N - 5.5496).abs() < 1e-3);
}

/// Re-evaluates a design independently: its geometry through `Woven::new` (FreeStroke at the rest
/// gap) and `ActuatorSpec::mechanics` at the rest length with ξ = 0; checks every requirement.
fn check_design(m: &Material, req: &Requirement, space: &SearchSpace, d: &Design) {
    let tol = 1e-9;
    let geometry = d.to_geometry().expect("buildable");
    let spec = ActuatorSpec {
        geometry,
        paths: 1,
        springs: None,
    };
    let law = Constitutive::new(m);
    let mech = spec.mechanics(&law, d.length_m, 0.0);
    let g = &spec.geometry;
    assert!((g.rest_length() - d.length_m).abs() < 1e-12);
    // Geometry::memorized_length goes through √(l_A² − c²), which loses ~√ulp · c per cell when
    // the memorized gap is small: compare with that allowance.
    let allowance = 1e-7 * d.notch_diameter_m * (d.disks - 1) as f64 + 1e-12;
    assert!((g.memorized_length() - (d.length_m - req.stroke)).abs() < allowance);
    assert!((d.memorized_length_m - (d.length_m - req.stroke)).abs() < 1e-15);
    assert!(
        mech.force >= req.force * (1.0 - tol),
        "force {} < {}",
        mech.force,
        req.force
    );
    assert!(
        (mech.force / d.force_N - 1.0).abs() < 1e-9,
        "{} vs {}",
        mech.force,
        d.force_N
    );
    assert!((mech.kin.strain / d.fiber_strain - 1.0).abs() < 1e-9);
    assert!((mech.stress / d.fiber_stress_Pa - 1.0).abs() < 1e-9);
    assert!((1.0 / mech.kin.sin_alpha / d.gain - 1.0).abs() < 1e-9);
    assert!((g.fiber_mass(m.density) / d.fiber_mass_kg - 1.0).abs() < 1e-9);
    assert!(
        mech.kin.strain <= req.max_strain * (1.0 + tol),
        "strain {}",
        mech.kin.strain
    );
    if let Some(s) = req.max_stress {
        assert!(mech.stress <= s * (1.0 + tol), "stress {}", mech.stress);
    }
    // flagged above 172 MPa, with designs solved onto a 172 MPa limit not flagged by rounding
    assert_eq!(d.short_lived, d.fiber_stress_Pa > 172e6 * (1.0 + 1e-9));
    assert!(
        d.length_m <= req.length * (1.0 + 1e-12),
        "length {}",
        d.length_m
    );
    assert!(d.notch_diameter_m <= (req.diameter - req.clearance) * (1.0 + 1e-12));
    let pitch = PI * d.notch_diameter_m / d.notches as f64;
    assert!(
        pitch >= req.min_pitch(d.fiber_diameter_m) * (1.0 - 1e-12),
        "pitch {pitch}"
    );
    assert!((d.notch_pitch_m - pitch).abs() < 1e-15);
    let g_min = space
        .min_memorized_gap
        .unwrap_or(2.0 * d.fiber_diameter_m)
        .max(1e-9);
    let memorized_gap = d.gap_m - req.stroke / (d.disks - 1) as f64;
    assert!(
        memorized_gap >= g_min * (1.0 - 1e-9),
        "memorized gap {memorized_gap} < {g_min}"
    );
    assert!(d.disk_thickness_m == space.disk_thickness);
    let beta = d.offset_angle_deg.to_radians();
    match &space.angles {
        Angles::Continuous { min, max } => assert!(beta >= min - 1e-9 && beta <= max + 1e-9),
        Angles::List(v) => assert!(v.iter().any(|b| (b - beta).abs() < 1e-12), "{beta}"),
    }
    match &space.notch_diameters {
        NotchDiameters::Envelope => {
            assert!((d.notch_diameter_m - (req.diameter - req.clearance)).abs() < 1e-15)
        }
        NotchDiameters::List(v) => assert!(v.contains(&d.notch_diameter_m)),
    }
    assert!(space.fiber_diameters.contains(&d.fiber_diameter_m));
    assert!((d.margin - (d.force_N / req.force - 1.0)).abs() < 1e-12);
    assert!(d.max_force_N >= d.force_N * (1.0 - 1e-9));
    assert!(d.feasible_length_min_m <= d.length_m && d.length_m <= d.feasible_length_max_m);
    assert!(d.feasible_length_max_m <= req.length * (1.0 + 1e-12));
    if let Some(r) = d.force_root_short_m {
        assert!(r <= d.length_m * (1.0 + 1e-9));
    }
    if let Some(r) = d.force_root_long_m {
        assert!(r >= d.length_m * (1.0 - 1e-9));
    }
}

fn objective_value(o: Objective, d: &Design) -> f64 {
    match o {
        Objective::Mass => d.fiber_mass_kg,
        Objective::Margin => -d.margin,
        Objective::Strain => d.fiber_strain,
        Objective::RiseTime => d.heating_time_estimate_s.unwrap_or(f64::INFINITY),
    }
}

fn cases() -> Vec<(&'static str, Requirement, SearchSpace)> {
    let micro = Requirement::new(5.0, 0.3e-3, 6e-3, 13e-3);
    let muscle = Requirement::new(30.0, 25e-3, 15e-3, 147e-3);
    let limited = Requirement {
        max_stress: Some(172e6),
        clearance: 1e-3,
        max_strain: 0.03,
        ..Requirement::new(20.0, 5e-3, 12e-3, 60e-3)
    };
    vec![
        (
            "microgripper, continuous angle",
            micro.clone(),
            SearchSpace {
                fiber_diameters: vec![50e-6, 100e-6, 150e-6],
                top: 25,
                ..SearchSpace::default()
            },
        ),
        (
            "microgripper, 90° list",
            micro.clone(),
            SearchSpace {
                fiber_diameters: vec![100e-6],
                angles: Angles::degrees(&[90.0]),
                top: 25,
                ..SearchSpace::default()
            },
        ),
        (
            "muscle, 90° list, t = 1.03 mm",
            muscle.clone(),
            SearchSpace {
                fiber_diameters: vec![100e-6, 200e-6],
                angles: Angles::degrees(&[90.0]),
                disk_thickness: 1.03e-3,
                top: 25,
                ..SearchSpace::default()
            },
        ),
        (
            "muscle, continuous 20°–160°",
            muscle,
            SearchSpace {
                fiber_diameters: CATALOGUE_DIAMETERS.to_vec(),
                angles: Angles::Continuous {
                    min: 20f64.to_radians(),
                    max: 160f64.to_radians(),
                },
                disk_thickness: 1.03e-3,
                top: 25,
                ..SearchSpace::default()
            },
        ),
        (
            "stress-limited, clearance, notch-diameter list",
            limited.clone(),
            SearchSpace {
                angles: Angles::range(30f64.to_radians(), 150f64.to_radians(), 15f64.to_radians())
                    .unwrap(),
                notch_diameters: NotchDiameters::List(vec![6e-3, 8e-3, 11e-3]),
                disk_thickness: 0.5e-3,
                min_memorized_gap: Some(0.2e-3),
                top: 25,
                ..SearchSpace::default()
            },
        ),
        (
            "stress-limited, continuous 40°–140°, notch-diameter list",
            limited.clone(),
            SearchSpace {
                angles: Angles::Continuous {
                    min: 40f64.to_radians(),
                    max: 140f64.to_radians(),
                },
                notch_diameters: NotchDiameters::List(vec![4e-3, 11e-3]),
                disk_thickness: 0.5e-3,
                top: 25,
                ..SearchSpace::default()
            },
        ),
        (
            "stress-limited, continuous",
            limited,
            SearchSpace {
                disk_thickness: 0.5e-3,
                top: 25,
                ..SearchSpace::default()
            },
        ),
    ]
}

#[test]
fn every_reported_design_meets_every_requirement() {
    let m = lgh97();
    for (name, req, space) in cases() {
        for obj in [Objective::Mass, Objective::Margin, Objective::Strain] {
            let o = search(&m, &req, &space, obj, None).unwrap();
            assert!(!o.designs.is_empty(), "{name} / {obj}: no design");
            assert!(o.infeasible.is_none());
            assert!(o.designs.len() <= space.top);
            for d in &o.designs {
                check_design(&m, &req, &space, d);
            }
            for w in o.designs.windows(2) {
                assert!(
                    objective_value(obj, &w[0])
                        <= objective_value(obj, &w[1]) + 1e-12 * objective_value(obj, &w[1]).abs(),
                    "{name} / {obj}: not sorted"
                );
            }
            let s = &o.stats;
            assert_eq!(o.evaluated, s.candidates);
            assert_eq!(
                s.candidates,
                s.rejected_length
                    + s.rejected_strain
                    + s.rejected_pitch
                    + s.rejected_force
                    + s.rejected_rise_time
                    + s.feasible,
                "{name} / {obj}: counts do not add up"
            );
            assert_eq!(s.feasible, s.pruned_by_objective + s.solved);
        }
    }
}

/// Brute force over a fine grid of gaps (and chords, for a continuous angle) with the hand-written
/// closed form: the search's optimum of each discrete choice is at least as good as every grid
/// point, and within grid resolution of the best one.
#[test]
fn search_is_exact_against_brute_force() {
    let m = lgh97();
    // (requirement, disk thickness, least memorized gap: None = 2 d_f per fibre)
    let loose = (Requirement::new(4.0, 0.3e-3, 6e-3, 13e-3), 0.0, Some(0.0));
    let capped = (
        Requirement {
            max_strain: 0.015,
            ..Requirement::new(2.0, 1e-3, 6e-3, 13e-3)
        },
        0.3e-3,
        None,
    );
    for ((req, t, g_min), continuous) in [
        (loose.clone(), false),
        (loose, true),
        (capped.clone(), false),
        (capped, true),
    ] {
        let space = SearchSpace {
            disk_thickness: t,
            min_memorized_gap: g_min,
            fiber_diameters: vec![50e-6, 100e-6],
            notches: Some((2, 6)),
            disks: Some((2, 7)),
            angles: if continuous {
                Angles::Continuous {
                    min: 30f64.to_radians(),
                    max: 150f64.to_radians(),
                }
            } else {
                Angles::degrees(&[45.0, 90.0, 135.0])
            },
            top: 10_000,
            ..SearchSpace::default()
        };
        let chords: Vec<f64> = if continuous {
            let (lo, hi) = (
                6e-3 * 15f64.to_radians().sin(),
                6e-3 * 75f64.to_radians().sin(),
            );
            (0..=240)
                .map(|i| lo + (hi - lo) * i as f64 / 240.0)
                .collect()
        } else {
            vec![]
        };
        for obj in [Objective::Mass, Objective::Margin, Objective::Strain] {
            let o = search(&m, &req, &space, obj, None).unwrap();
            let mut n_brute_feasible = 0;
            for disks in 2..=7u32 {
                let ns = (disks - 1) as f64;
                let delta = req.stroke / ns;
                let d_max = (req.length - disks as f64 * t) / ns;
                let angle_set: Vec<Option<f64>> = if continuous {
                    vec![None]
                } else {
                    [45.0f64, 90.0, 135.0].iter().map(|a| Some(*a)).collect()
                };
                for ang in angle_set {
                    let cs = match ang {
                        Some(a) => vec![6e-3 * (0.5 * a.to_radians()).sin()],
                        None => chords.clone(),
                    };
                    for notches in 2..=6u32 {
                        for fiber in [50e-6, 100e-6] {
                            if PI * 6e-3 / (notches as f64) < req.min_pitch(fiber) {
                                continue;
                            }
                            let g = g_min.unwrap_or(2.0 * fiber).max(kernel::MIN_MEMORIZED_GAP);
                            let d_lo = delta + g;
                            if d_max <= d_lo {
                                continue;
                            }
                            let gaps: Vec<f64> = (0..=1500)
                                .map(|i| d_lo * (d_max / d_lo).powf(i as f64 / 1500.0))
                                .collect();
                            let mut best = f64::INFINITY;
                            for &c in &cs {
                                for &d in &gaps {
                                    let (f, eps) = hand_force(notches, fiber, c, d, delta);
                                    if f < req.force || eps > req.max_strain {
                                        continue;
                                    }
                                    let la = ((d - delta).powi(2) + c * c).sqrt();
                                    let v = match obj {
                                        Objective::Mass => {
                                            6450.0 * area(fiber) * la * 2.0 * notches as f64 * ns
                                        }
                                        Objective::Margin => -(f / req.force - 1.0),
                                        _ => eps,
                                    };
                                    best = best.min(v);
                                }
                            }
                            let found = o.designs.iter().find(|d| {
                                d.disks == disks
                                    && d.notches == notches
                                    && d.fiber_diameter_m == fiber
                                    && ang.is_none_or(|a| (d.offset_angle_deg - a).abs() < 1e-9)
                            });
                            if best.is_finite() {
                                n_brute_feasible += 1;
                                let d = found.unwrap_or_else(|| {
                                    panic!("{obj} {continuous} {req:?}: brute force finds {disks}/{notches}/{fiber}/{ang:?} feasible, the search does not")
                                });
                                // Minimised values, all positive: margin as F_req/F = 1/(1 + margin).
                                let (v, best) = match obj {
                                    Objective::Margin => {
                                        (1.0 / (1.0 - objective_value(obj, d)), 1.0 / (1.0 - best))
                                    }
                                    _ => (objective_value(obj, d), best),
                                };
                                assert!(
                                    v <= best * (1.0 + 1e-12),
                                    "{obj}: search {v} worse than grid {best}"
                                );
                                let slack = if continuous { 0.03 } else { 0.01 };
                                assert!(
                                    v >= best * (1.0 - slack),
                                    "{obj}: search {v} far from grid {best}"
                                );
                            }
                        }
                    }
                }
            }
            assert!(n_brute_feasible > 10, "{n_brute_feasible}");
            // The search lists no more choices than the grid finds, except marginal ones.
            for d in &o.designs {
                check_design(&m, &req, &space, d);
            }
            assert!(o.designs.len() as i64 - n_brute_feasible as i64 <= 2);
        }
    }
}

/// LGH97 §4.3, configuration A: 5 disks, 4 notches, 90°, Ø6 × 13 mm, t = 0, 100 µm. By hand at
/// L = 13 mm: d = 3.25 mm, c = 6 sin 45° = 4.2426 mm, δ = 0.075 mm,
/// l = √(3.25² + 18) = 5.3444 mm, l_A = √(3.175² + 18) = 5.2991 mm, ε = 0.855 %, sin α = 0.6081,
/// F = 8 · 7.854e-9 m² · 17 GPa · 0.6081 · 0.00855 ≈ 5.55 N (> 5 N at < 1 % strain, as the paper says).
#[test]
fn paper_microgripper_configuration_a_is_feasible_and_beaten() {
    let m = lgh97();
    let a = force_at_stroke(&m, &microgripper_a(), 0.3e-3, 13e-3).unwrap();
    let (hand, eps) = hand_force(
        4,
        100e-6,
        6e-3 * 45f64.to_radians().sin(),
        3.25e-3,
        0.075e-3,
    );
    assert!((a.force_N / hand - 1.0).abs() < 1e-12);
    assert!((a.force_N - 5.5496).abs() < 1e-3 && a.force_N > 5.0);
    assert!((a.fiber_strain - eps).abs() < 1e-15 && a.fiber_strain < 0.01);
    let req = Requirement::new(5.0, 0.3e-3, 6e-3, 13e-3);
    let space = SearchSpace {
        fiber_diameters: vec![100e-6],
        angles: Angles::degrees(&[90.0]),
        top: 100_000,
        ..SearchSpace::default()
    };
    let o = search(&m, &req, &space, Objective::Margin, None).unwrap();
    let found = o
        .designs
        .iter()
        .find(|d| d.disks == 5 && d.notches == 4)
        .expect("configuration A is listed");
    // Its strongest feasible point is the envelope length, where it pulls the hand-calculated force.
    assert!((found.length_m - 13e-3).abs() < 1e-12);
    assert!((found.force_N - a.force_N).abs() < 1e-9);
    assert!(found.fiber_strain < 0.01);
    let r = length_roots(&m, &microgripper_a(), 0.3e-3, 5.0).unwrap();
    assert!((found.force_root_short_m.unwrap() - r.shorter_m.unwrap()).abs() < 1e-12);
    assert!((found.feasible_length_min_m - r.shorter_m.unwrap()).abs() < 1e-12);
    assert!(o.designs[0].force_N >= a.force_N);
    let stronger = o.designs.iter().filter(|d| d.force_N >= a.force_N).count();
    assert!(stronger > 1);
    // Configuration B (3 disks, 5 notches, 108°) on the same requirement is stronger still.
    let b = Choice {
        disks: 3,
        notches: 5,
        offset_angle: 108f64.to_radians(),
        ..microgripper_a()
    };
    let fb = force_at_stroke(&m, &b, 0.3e-3, 13e-3).unwrap();
    assert!(fb.force_N > a.force_N);
    // The default (continuous-angle, catalogue) search finds designs at least as strong too.
    let o = search(
        &m,
        &req,
        &SearchSpace {
            fiber_diameters: vec![100e-6],
            ..SearchSpace::default()
        },
        Objective::Margin,
        None,
    )
    .unwrap();
    assert!(o.designs[0].force_N >= a.force_N);
    for d in &o.designs {
        check_design(&m, &req, &SearchSpace::default(), &Design { ..d.clone() });
    }
}

/// LGH97 §4.4, the muscle: Ø15 × 147 mm, 25 mm stroke, 24 notches, 35 disks, 90°, t = 1.03 mm.
/// By hand: d = (147 − 35 · 1.03)/34 = 3.2632 mm, δ = 25/34 = 0.7353 mm, c = 10.6066 mm,
/// l = 11.0973 mm, l_A = 10.9037 mm, ε = 1.775 %, sin α = 0.2941 (gain 3.40, the paper's 3.4),
/// F = 48 · 7.854e-9 m² · 17 GPa · 0.2941 · 0.01775 ≈ 33.45 N for 100 µm (the paper's 38 N uses
/// the linearised 2 %) and four times that, 133.8 N, for 200 µm (paper: 150 N).
#[test]
fn paper_muscle_class_is_found_with_its_force() {
    let m = lgh97();
    let (hand, eps) = hand_force(
        24,
        100e-6,
        15e-3 * 45f64.to_radians().sin(),
        (147e-3 - 35.0 * 1.03e-3) / 34.0,
        25e-3 / 34.0,
    );
    assert!((hand - 33.45).abs() < 0.01, "hand {hand}");
    assert!((eps - 0.01775).abs() < 1e-4);
    let req = Requirement::new(30.0, 25e-3, 15e-3, 147e-3);
    for (fiber, expect) in [(100e-6, hand), (200e-6, 4.0 * hand)] {
        let space = SearchSpace {
            fiber_diameters: vec![fiber],
            angles: Angles::degrees(&[90.0]),
            disk_thickness: 1.03e-3,
            top: 100_000,
            ..SearchSpace::default()
        };
        let o = search(&m, &req, &space, Objective::Margin, None).unwrap();
        let d = o
            .designs
            .iter()
            .find(|d| d.disks == 35 && d.notches == 24)
            .expect("the paper's class is listed");
        assert!((d.length_m - 147e-3).abs() < 1e-12);
        assert!(
            (d.force_N / expect - 1.0).abs() < 1e-9,
            "{} vs {expect}",
            d.force_N
        );
        assert!((d.gain - 3.40).abs() < 0.01);
        assert!((d.fiber_strain - eps).abs() < 1e-9);
        assert!(d.short_lived, "{} MPa", d.fiber_stress_Pa / 1e6);
        check_design(&m, &req, &space, d);
        // Neighbours of the class (more notches) are listed and stronger.
        assert!(o
            .designs
            .iter()
            .any(|e| e.disks == 35 && e.notches > 24 && e.force_N > d.force_N));
    }
    let f = force_at_stroke(&m, &muscle_class(200e-6), 25e-3, 147e-3).unwrap();
    assert!((f.force_N - 4.0 * hand).abs() < 1e-9 * f.force_N);
}

#[test]
fn notch_pitch_rule_excludes_32_notches_of_300um_on_a_6mm_disk() {
    let m = lgh97();
    let req = Requirement::new(1.0, 0.3e-3, 6e-3, 13e-3);
    // π · 6 mm / 32 = 0.589 mm < max(0.5 mm, 4 · 0.3 mm) = 1.2 mm.
    assert!((req.min_pitch(300e-6) - 1.2e-3).abs() < 1e-15);
    let space = SearchSpace {
        fiber_diameters: vec![300e-6],
        notches: Some((32, 32)),
        disks: Some((2, 10)),
        angles: Angles::degrees(&[90.0]),
        ..SearchSpace::default()
    };
    let o = search(&m, &req, &space, Objective::Margin, None).unwrap();
    assert!(o.designs.is_empty());
    assert_eq!(o.stats.rejected_pitch, o.evaluated);
    let s = o.infeasible.expect("a reason");
    assert_eq!(s.requirement, Failing::NotchPitch);
    assert!((s.achieved - PI * 6e-3 / 32.0).abs() < 1e-15);
    assert!((s.required - 1.2e-3).abs() < 1e-15);
    assert!(s.message.contains("notch pitch"), "{}", s.message);
    // Over 2–32 notches, 300 µm designs stop at 15 notches (π · 6/15 = 1.257 mm ≥ 1.2 mm).
    let o = search(
        &m,
        &req,
        &SearchSpace {
            fiber_diameters: vec![100e-6, 300e-6],
            notches: Some((2, 32)),
            top: 100_000,
            ..SearchSpace::default()
        },
        Objective::Margin,
        None,
    )
    .unwrap();
    assert!(o
        .designs
        .iter()
        .any(|d| d.fiber_diameter_m == 300e-6 && d.notches == 15));
    assert!(!o
        .designs
        .iter()
        .any(|d| d.fiber_diameter_m == 300e-6 && d.notches > 15));
    assert!(o
        .designs
        .iter()
        .any(|d| d.fiber_diameter_m == 100e-6 && d.notches == 32));
}

#[test]
fn an_infeasible_requirement_says_which_requirement_fails_and_by_how_much() {
    let m = lgh97();
    let one = |req: &Requirement, space: &SearchSpace| {
        let o = search(&m, req, space, Objective::Mass, None).unwrap();
        assert!(o.designs.is_empty());
        o.infeasible.expect("a shortfall")
    };
    // Force: 500 N from 25 µm fibre in the microgripper envelope.
    let req = Requirement::new(500.0, 0.3e-3, 6e-3, 13e-3);
    let space = SearchSpace {
        fiber_diameters: vec![25e-6],
        angles: Angles::degrees(&[90.0]),
        ..SearchSpace::default()
    };
    let s = one(&req, &space);
    assert_eq!(s.requirement, Failing::Force);
    assert_eq!(s.required, 500.0);
    let d = s.design.as_ref().expect("the closest design");
    assert!((d.force_N - s.achieved).abs() < 1e-9 * s.achieved);
    assert!(s.achieved < 500.0 && s.achieved > 1.0);
    assert!(s.limited_by.is_some());
    assert!(s.message.contains("short of"), "{}", s.message);
    // The closest candidate is the strongest one: no candidate does better.
    let all = search(
        &m,
        &Requirement {
            force: 1e-6,
            ..req.clone()
        },
        &SearchSpace {
            top: 1,
            ..space.clone()
        },
        Objective::Margin,
        None,
    )
    .unwrap();
    assert!((all.designs[0].force_N - s.achieved).abs() < 1e-9 * s.achieved);
    // Length: a 20 mm stroke does not fit 13 mm.
    let s = one(
        &Requirement::new(1.0, 20e-3, 6e-3, 13e-3),
        &SearchSpace::default(),
    );
    assert_eq!(s.requirement, Failing::Length);
    assert!(s.required > 20e-3 && s.achieved == 13e-3, "{s:?}");
    // Strain: 10⁻⁵ is too little for 5 mm of stroke in 13 mm (the least strain, δ²/2c² at d_A → 0
    // with c = 6 mm and δ = 5/26 mm, is 5 · 10⁻⁴).
    let s = one(
        &Requirement {
            max_strain: 1e-5,
            ..Requirement::new(1.0, 5e-3, 6e-3, 13e-3)
        },
        &SearchSpace::default(),
    );
    assert_eq!(s.requirement, Failing::Strain);
    assert!(s.achieved > 1e-5 && s.required == 1e-5, "{s:?}");
    // Stress: the limit is converted to a strain cap, reported as such.
    let s = one(
        &Requirement {
            max_stress: Some(0.1e6),
            ..Requirement::new(1.0, 5e-3, 6e-3, 13e-3)
        },
        &SearchSpace::default(),
    );
    assert_eq!(s.requirement, Failing::Strain);
    assert!((s.required - 0.1e6 / E_A).abs() < 1e-15);
    assert!(s.message.starts_with("stress"), "{}", s.message);
    // Rise time: the adiabatic lower bound already exceeds 1 ms for 510 µm fibre at 1 A.
    let speed = Speed {
        current_per_fiber: 1.0,
        ambient: 293.15,
        cooling: Cooling::Natural(Fluid::Air),
        model: smasim::design::Model::default(),
    };
    let s = one(
        &Requirement {
            max_rise_time: Some(1e-3),
            ..Requirement::new(5.0, 0.3e-3, 6e-3, 13e-3)
        },
        &SearchSpace {
            fiber_diameters: vec![510e-6],
            speed: Some(speed),
            ..SearchSpace::default()
        },
    );
    assert_eq!(s.requirement, Failing::RiseTime);
    assert!(s.achieved > 1e-3);
}

#[test]
fn evaluated_counts_every_candidate_and_progress_adds_up() {
    let m = lgh97();
    let req = Requirement::new(30.0, 25e-3, 15e-3, 147e-3);
    let space = SearchSpace {
        notches: Some((2, 32)),
        disks: Some((2, 60)),
        angles: Angles::range(10f64.to_radians(), 170f64.to_radians(), 1f64.to_radians()).unwrap(),
        disk_thickness: 1.03e-3,
        ..SearchSpace::default()
    };
    let seen = AtomicU64::new(0);
    let cb = |n: u64| {
        seen.fetch_add(n, Ordering::Relaxed);
    };
    let o = search(&m, &req, &space, Objective::Mass, Some(&cb)).unwrap();
    assert_eq!(o.evaluated, 31 * 59 * 161 * 12);
    assert_eq!(candidate_count(&req, &space).unwrap(), o.evaluated);
    assert_eq!(seen.load(Ordering::Relaxed), o.evaluated);
    for d in &o.designs {
        check_design(&m, &req, &space, d);
    }
    // Deterministic whatever the scheduling.
    let again = search(&m, &req, &space, Objective::Mass, None).unwrap();
    assert_eq!(o.designs, again.designs);
}

#[test]
fn rise_time_bound_estimate_and_objective() {
    let m = lgh97();
    let speed = Speed {
        current_per_fiber: 0.3,
        ambient: 293.15,
        cooling: Cooling::Natural(Fluid::Air),
        model: smasim::design::Model::default(),
    };
    for d in [50e-6, 100e-6, 200e-6] {
        let lb = speed::rise_time_lower_bound(&m, d, &speed);
        let hc = speed::heating_constants(&m, d, &speed);
        let est = speed::heating_time_estimate(&m, hc, 100e6, &speed);
        assert!(lb > 0.0 && lb < est, "{d}: {lb} vs {est}");
    }
    // ρ c_p s² (A_s − T∞)/(ρ_max i²) by hand for 100 µm at 0.3 A: s = 7.854e-9 m²,
    // 6450 · 837 · 6.1685e-17 · 48 / (1e-6 · 0.09) = 0.1776 s.
    let lb = speed::rise_time_lower_bound(&m, 100e-6, &speed);
    assert!((lb - 0.1776).abs() < 1e-3, "{lb}");
    let req = Requirement::new(5.0, 0.3e-3, 6e-3, 13e-3);
    let space = SearchSpace {
        fiber_diameters: vec![50e-6, 100e-6, 150e-6],
        speed: Some(speed),
        ..SearchSpace::default()
    };
    let o = search(&m, &req, &space, Objective::RiseTime, None).unwrap();
    assert!(!o.designs.is_empty());
    for w in o.designs.windows(2) {
        assert!(w[0].heating_time_estimate_s.unwrap() <= w[1].heating_time_estimate_s.unwrap());
    }
    // Without a drive the objective is refused.
    let err = search(&m, &req, &SearchSpace::default(), Objective::RiseTime, None).unwrap_err();
    assert!(err.to_string().contains("rise-time"), "{err}");
    // Simulated rise times filled by the caller filter and re-rank.
    let mut o = o;
    let n = o.designs.len();
    let req_t = Requirement {
        max_rise_time: Some(0.5),
        ..req
    };
    o.apply_rise_times(&req_t, |d| Some(if d.notches % 2 == 0 { 0.4 } else { 0.6 }));
    assert!(o.designs.len() < n || o.designs.iter().all(|d| d.notches % 2 == 0));
    assert!(o.designs.iter().all(|d| d.rise_time_s == Some(0.4)));
}

#[test]
fn invalid_inputs_are_errors_not_panics() {
    let m = lgh97();
    let ok = Requirement::new(5.0, 0.3e-3, 6e-3, 13e-3);
    let bad_reqs = [
        Requirement {
            force: f64::NAN,
            ..ok.clone()
        },
        Requirement {
            force: -1.0,
            ..ok.clone()
        },
        Requirement {
            stroke: 0.0,
            ..ok.clone()
        },
        Requirement {
            clearance: 7e-3,
            ..ok.clone()
        },
        Requirement {
            max_strain: 0.0,
            ..ok.clone()
        },
        Requirement {
            max_stress: Some(-1.0),
            ..ok.clone()
        },
        Requirement {
            length: f64::INFINITY,
            ..ok.clone()
        },
    ];
    for r in &bad_reqs {
        assert!(
            search(&m, r, &SearchSpace::default(), Objective::Mass, None).is_err(),
            "{r:?}"
        );
    }
    let bad_spaces = [
        SearchSpace {
            fiber_diameters: vec![],
            ..SearchSpace::default()
        },
        SearchSpace {
            fiber_diameters: vec![0.0],
            ..SearchSpace::default()
        },
        SearchSpace {
            notches: Some((5, 2)),
            ..SearchSpace::default()
        },
        SearchSpace {
            disks: Some((1, 4)),
            ..SearchSpace::default()
        },
        SearchSpace {
            angles: Angles::List(vec![]),
            ..SearchSpace::default()
        },
        SearchSpace {
            angles: Angles::degrees(&[200.0]),
            ..SearchSpace::default()
        },
        SearchSpace {
            notch_diameters: NotchDiameters::List(vec![7e-3]),
            angles: Angles::degrees(&[90.0]),
            ..SearchSpace::default()
        },
        SearchSpace {
            top: 0,
            ..SearchSpace::default()
        },
        SearchSpace {
            disk_thickness: -1.0,
            ..SearchSpace::default()
        },
    ];
    for s in &bad_spaces {
        assert!(search(&m, &ok, s, Objective::Mass, None).is_err(), "{s:?}");
    }
    assert!(length_roots(
        &m,
        &Choice {
            disks: 1,
            ..microgripper_a()
        },
        0.3e-3,
        5.0
    )
    .is_err());
    assert!(force_at_stroke(&m, &microgripper_a(), 0.3e-3, 0.2e-3).is_err());
    assert!("fast".parse::<Objective>().is_err());
    assert_eq!(
        "rise-time".parse::<Objective>().unwrap(),
        Objective::RiseTime
    );
}

/// The kernel's closed forms against direct evaluation (facts 1–3 of `design::kernel`).
#[test]
fn kernel_relations_hold() {
    let hot = Hot::new(Constitutive::new(&lgh97()));
    let delta = 0.7e-3;
    for &(d, c) in &[
        (3.2e-3, 6e-3),
        (1.0e-3, 0.5e-3),
        (20e-3, 2e-3),
        (0.8e-3, 10e-3),
    ] {
        let p = kernel::point(d, c, delta);
        // c² from (d, ε) and sin α from (d, ε)
        let c2 = kernel::chord2_at_strain(d, p.strain, delta);
        assert!((c2.sqrt() / c - 1.0).abs() < 1e-9, "{c2}");
        let sa = kernel::sin_alpha_at_strain(d, p.strain, delta);
        assert!((sa / p.sin_alpha - 1.0).abs() < 1e-9);
        // fact 1: ψ and ε fall as c grows
        let q = kernel::point(d, c * 1.01, delta);
        assert!(q.strain < p.strain);
        assert!(kernel::psi(&hot, d, c * 1.01, delta) < kernel::psi(&hot, d, c, delta));
        // dψ/dd against a central difference
        let h = d * 1e-6;
        let fd =
            (kernel::psi(&hot, d + h, c, delta) - kernel::psi(&hot, d - h, c, delta)) / (2.0 * h);
        let an = kernel::dpsi_dgap(&hot, d, c, delta);
        assert!((fd - an).abs() < 1e-5 * an.abs().max(1e3), "{fd} vs {an}");
    }
    // Strain crossings and the strain peak at chord c.
    let c = 6e-3;
    let (a, b) = kernel::strain_crossings(c, 0.01, delta).unwrap();
    for x in [a, b] {
        assert!((kernel::point(x, c, delta).strain - 0.01).abs() < 1e-12);
    }
    let pk = kernel::strain_peak_gap(c, delta);
    assert!(a < pk && pk < b);
    assert!(kernel::point(pk, c, delta).strain > kernel::point(pk * 1.001, c, delta).strain);
    assert!(kernel::point(pk, c, delta).strain > kernel::point(pk * 0.999, c, delta).strain);
    assert!(
        kernel::strain_crossings(c, 0.5, delta).is_none()
            || kernel::point(pk, c, delta).strain >= 0.5
    );
    // fact 2: ψ(·, c) is unimodal over δ/c from 10⁻³ to 10².
    for i in 0..=25 {
        let v = 10f64.powf(-3.0 + 5.0 * i as f64 / 25.0);
        let (c, delta) = (1e-3, v * 1e-3);
        let mut last = 0.0;
        let mut falling = false;
        for j in 0..4000 {
            let d = delta * (1.0 + 1e-6) * (1e4f64).powf(j as f64 / 4000.0) + 1e-12;
            let f = kernel::psi(&hot, d, c, delta);
            if f < last {
                falling = true;
            } else if falling && f > last * (1.0 + 1e-12) {
                panic!("ψ rises again at δ/c = {v}, d = {d}");
            }
            last = f;
        }
    }
}

/// `design --json` (the README's contract notes): `{"designs": [...], "evaluated": N}` with the contract's fields.
#[test]
fn outcome_serialises_with_the_contract_fields() {
    let m = lgh97();
    let req = Requirement::new(5.0, 0.3e-3, 6e-3, 13e-3);
    let space = SearchSpace {
        fiber_diameters: vec![100e-6],
        top: 3,
        ..SearchSpace::default()
    };
    let o = search(&m, &req, &space, Objective::Margin, None).unwrap();
    let v = serde_json::to_value(&o).unwrap();
    assert_eq!(v["evaluated"].as_u64(), Some(o.evaluated));
    let d = &v["designs"][0];
    for key in [
        "disks",
        "notches",
        "offset_angle_deg",
        "notch_diameter_m",
        "fiber_diameter_m",
        "gap_m",
        "length_m",
        "force_N",
        "fiber_strain",
        "fiber_stress_Pa",
        "gain",
        "fiber_mass_kg",
        "margin",
    ] {
        assert!(d[key].is_number(), "{key}: {}", d[key]);
    }
    assert!(v["infeasible"].is_null());
    // serde_json writes non-finite numbers as null: every number of every design is finite.
    for d in v["designs"].as_array().unwrap() {
        for (k, x) in d.as_object().unwrap() {
            assert!(
                !x.is_null() || k.ends_with("_s") || k.starts_with("force_root"),
                "{k}"
            );
        }
    }
}

/// The material built by hand here is the configuration layer's `lgh97` preset in everything
/// the search uses (the stress–strain law and the density), so the CLI searches the same physics.
#[test]
fn the_hand_built_material_is_the_lgh97_preset_mechanically() {
    let p = smasim::config::preset("lgh97")
        .expect("lgh97 preset")
        .material;
    let m = lgh97();
    assert_eq!(Constitutive::new(&p), Constitutive::new(&m));
    assert_eq!(p.density, m.density);
    let req = Requirement::new(30.0, 25e-3, 15e-3, 147e-3);
    let space = SearchSpace {
        fiber_diameters: vec![100e-6],
        angles: Angles::degrees(&[90.0]),
        disk_thickness: 1.03e-3,
        ..SearchSpace::default()
    };
    let a = search(&p, &req, &space, Objective::Margin, None).unwrap();
    let b = search(&m, &req, &space, Objective::Margin, None).unwrap();
    assert_eq!(a.designs, b.designs);
}

/// Regression: `transient::scenario` takes its drive per fibre and must scale every drive kind by the
/// parallel paths, not only constant and pulse drives (a PWM or table current per fibre was applied as
/// the terminal current, 1/paths of the intended per-fibre current). On microgripper A (8 paths) with
/// 0.5 A per fibre: the trace's terminal current over the paths peaks at the per-fibre 0.5 A for
/// every kind (it was 0.0625 A for PWM and table), and a PWM of one full-duty period and a flat table
/// put in the energy of the equal pulse and constant drives (it was 1/64 of it).
#[test]
fn transient_scenario_scales_every_per_fibre_drive_by_the_paths() {
    use smasim::model::drive::Drive;
    use smasim::sim::simulate;
    let m = lgh97();
    let cfg = smasim::reproduce::example_config("microgripper-a").unwrap();
    let spec = cfg.build().unwrap().scenario.actuator;
    let paths = spec.paths as f64;
    assert_eq!(spec.paths, 8, "a multi-path design");
    let speed = Speed {
        current_per_fiber: 0.5,
        ambient: 293.15,
        cooling: Cooling::Natural(Fluid::Air),
        model: smasim::design::Model::default(),
    };
    let i = 0.5;
    let (w, span) = (0.020, 0.040);
    let run = |drive: Drive| {
        let sc = transient::scenario(
            &m,
            &spec,
            &speed,
            smasim::model::load::Load::Blocked,
            drive,
            span,
        );
        simulate(&sc).unwrap()
    };
    let pulse = Drive::Pulse {
        current: i,
        width: w,
        start: 0.0,
    };
    let pwm = Drive::Pwm {
        current: i,
        period: w,
        duty: 1.0,
        count: Some(1),
        start: 0.0,
    };
    let constant = Drive::Constant { current: i };
    let table = Drive::Table {
        points: vec![(0.0, i), (span, i)],
    };
    let pwm_train = Drive::Pwm {
        current: i,
        period: 0.010,
        duty: 0.4,
        count: Some(3),
        start: 0.002,
    };
    let ramp = Drive::Table {
        points: vec![(0.0, 0.0), (0.010, i), (0.030, i), (0.035, 0.0)],
    };
    let mut energy = Vec::new();
    for (name, drive) in [
        ("pulse", pulse),
        ("pwm", pwm),
        ("constant", constant),
        ("table", table),
        ("pwm train", pwm_train),
        ("ramp table", ramp),
    ] {
        let out = run(drive.clone());
        let peak = out.samples.iter().map(|s| s.current).fold(0.0, f64::max) / paths;
        assert!(
            (peak - i).abs() < 1e-12,
            "{name}: peak per-fibre current {peak} A, given {i} A"
        );
        for s in &out.samples {
            let want = drive.current(s.time) * paths;
            let near_edge = drive
                .breakpoints(span)
                .iter()
                .any(|&b| (s.time - b).abs() < 1e-9);
            assert!(
                near_edge || (s.current - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{name} at {} s: terminal {} A, want {want} A",
                s.time,
                s.current
            );
        }
        energy.push(out.summary.energy_J);
    }
    // A full-duty single PWM period is the pulse, a flat table the constant drive.
    assert!(
        (energy[1] / energy[0] - 1.0).abs() < 1e-9,
        "pwm {} J, pulse {} J",
        energy[1],
        energy[0]
    );
    assert!(
        (energy[3] / energy[2] - 1.0).abs() < 1e-9,
        "table {} J, constant {} J",
        energy[3],
        energy[2]
    );
}

/// `Drive::scaled` multiplies every current and keeps every time; Off stays off.
#[test]
fn drive_scaled_multiplies_currents_only() {
    use smasim::model::drive::Drive;
    assert_eq!(Drive::Off.scaled(7.0), Drive::Off);
    assert_eq!(
        Drive::Constant { current: 0.5 }.scaled(4.0),
        Drive::Constant { current: 2.0 }
    );
    assert_eq!(
        Drive::Pulse {
            current: 0.5,
            width: 0.05,
            start: 0.01
        }
        .scaled(4.0),
        Drive::Pulse {
            current: 2.0,
            width: 0.05,
            start: 0.01
        }
    );
    let pwm = Drive::Pwm {
        current: 0.25,
        period: 0.01,
        duty: 0.3,
        count: Some(5),
        start: 0.002,
    };
    assert_eq!(
        pwm.scaled(8.0),
        Drive::Pwm {
            current: 2.0,
            period: 0.01,
            duty: 0.3,
            count: Some(5),
            start: 0.002,
        }
    );
    let table = Drive::Table {
        points: vec![(0.0, 0.0), (0.01, 0.5), (0.02, -0.25)],
    };
    assert_eq!(
        table.scaled(2.0),
        Drive::Table {
            points: vec![(0.0, 0.0), (0.01, 1.0), (0.02, -0.5)],
        }
    );
    for t in [0.0, 0.003, 0.004, 0.015, 0.05] {
        assert_eq!(pwm.scaled(8.0).current(t), 8.0 * pwm.current(t));
        assert_eq!(table.scaled(2.0).current(t), 2.0 * table.current(t));
    }
}

#[test]
fn wire_infeasibility_message_names_each_limit_the_miss_and_the_value_that_passes() {
    use smasim::design::wire::{infeasible_message, Bias, WireRequirement, WireStats};
    let mut req = WireRequirement::new(2.941995, 5e-3, Bias::Weight);
    req.frequency = Some(0.5);
    req.max_total_strain = Some(0.045);
    let mut s = WireStats {
        candidates: 96,
        bundles: 96,
        rejected_strain: 3,
        rejected_total_strain: 2,
        rejected_stress: 40,
        rejected_speed: 51,
        ..WireStats::default()
    };
    s.closest.working_strain = Some(0.0531);
    s.closest.total_strain = Some(0.04912);
    s.closest.stress_Pa = Some(187.29e6);
    s.closest.cycle_time_s = Some(3.1);
    let m = infeasible_message(&s, &req);
    assert!(
        m.starts_with("none of 96 candidates meets the requirement: "),
        "{m}"
    );
    // each miss at three digits, each passing value rounded the way that passes it:
    // 5.31 % up, 4.912 % up to 4.92 %, 187.29 MPa up to 188 MPa, 1/3.1 s = 0.32258 Hz down
    for want in [
        "3 stroke more working strain than --max-strain 4 % (the nearest needs 5.31 %: --max-strain 5.31 % would pass it",
        "2 strain beyond --max-total-strain 4.5 % cold (the nearest needs 4.91 %: --max-total-strain 4.92 % would pass it",
        "40 above --max-stress 172 MPa (the nearest needs 187 MPa: more or thicker wires (--count, --fiber) lower it; --max-stress 188 MPa would pass it)",
        "51 too slow: the fastest cycle (on-time and return) takes 3.1 s > the 2 s period at --frequency 0.5 Hz (--frequency 0.322 Hz would pass it)",
    ] {
        assert!(m.contains(want), "{want}\nnot in\n{m}");
    }
    // limits that rejected nothing are not mentioned
    assert!(
        !m.contains("--max-length") && !m.contains("do not return"),
        "{m}"
    );
}
